// The live view against a hostile network (issue 23, item 5): a Host header other than
// the bound address or localhost:PORT is refused (DNS rebinding); idle and slow clients
// hold no worker, so a page is served while 200 of them are connected; the sockets the
// view keeps are bounded, below the descriptors the process has free, so the rest of
// the process (the robot's drivers reconnecting) can still open its own; streams are
// fewer than the workers, so a page is served while every stream is taken.

#include <arpa/inet.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "core/io/input_error.hpp"
#include "experiments/live/live_endpoint.hpp"
#include "experiments/live/live_server.hpp"
#include "tests/live/live_test_options.hpp"

namespace hrcscan::live {
namespace {

using Clock = std::chrono::steady_clock;

LiveServerOptions options() { return live_test_options(); }

/// A TCP connection to 127.0.0.1:port (-1 if it fails), with a 10 s receive timeout.
int connect_to(int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return -1;
  timeval tv{10, 0};
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  ::inet_pton(AF_INET, "127.0.0.1", &a.sin_addr);
  if (::connect(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) {
    ::close(fd);
    return -1;
  }
  return fd;
}

/// Sends `request` on a new connection and reads the answer until the server closes it.
std::string http_exchange(int port, const std::string& request) {
  const int fd = connect_to(port);
  if (fd < 0) return "(no connection)";
  ::send(fd, request.data(), request.size(), MSG_NOSIGNAL);
  std::string answer;
  char buf[4096];
  for (ssize_t n; (n = ::recv(fd, buf, sizeof buf, 0)) > 0;) answer.append(buf, static_cast<std::size_t>(n));
  ::close(fd);
  return answer;
}

/// The status code of the answer to GET `path` with these header lines.
int status_of(int port, const std::string& path, const std::string& headers) {
  const std::string answer =
      http_exchange(port, "GET " + path + " HTTP/1.1\r\n" + headers + "Connection: close\r\n\r\n");
  if (answer.rfind("HTTP/1.1 ", 0) != 0) return -1;
  return std::stoi(answer.substr(9, 3));
}

int get_page(int port) { return status_of(port, "/", "Host: 127.0.0.1:" + std::to_string(port) + "\r\n"); }

/// Seconds `f()` takes.
template <class F>
double timed(F&& f) {
  const auto t0 = Clock::now();
  f();
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// True once the server has closed `fd` (recv gives 0) within `seconds`.
bool closed_by_server(int fd, double seconds) {
  timeval tv{0, 100000};
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  const auto until = Clock::now() + std::chrono::duration<double>(seconds);
  char c;
  while (Clock::now() < until) {
    const ssize_t n = ::recv(fd, &c, 1, 0);
    if (n == 0 || (n < 0 && errno == ECONNRESET)) return true;
  }
  return false;
}

TEST(LiveHostHeader, OnlyTheBoundAddressTheDialledOneOrLocalhostWithThePort) {
  EXPECT_TRUE(host_header_names_us("127.0.0.1:8088", "127.0.0.1", 8088, "127.0.0.1"));
  EXPECT_TRUE(host_header_names_us("localhost:8088", "127.0.0.1", 8088, "127.0.0.1"));
  EXPECT_TRUE(host_header_names_us("LocalHost:8088", "127.0.0.1", 8088, "127.0.0.1"));
  EXPECT_TRUE(host_header_names_us("127.0.0.1:8088", "localhost", 8088, "127.0.0.1"));
  EXPECT_TRUE(host_header_names_us("192.168.1.20:8088", "0.0.0.0", 8088, "192.168.1.20"));  // the address dialled
  EXPECT_TRUE(host_header_names_us("localhost", "127.0.0.1", 80, "127.0.0.1"));             // no port: 80
  // A name an attacker's DNS answers with this address: DNS rebinding.
  EXPECT_FALSE(host_header_names_us("evil.example:8088", "127.0.0.1", 8088, "127.0.0.1"));
  EXPECT_FALSE(host_header_names_us("evil.example:8088", "0.0.0.0", 8088, "192.168.1.20"));
  EXPECT_FALSE(host_header_names_us("localhost.evil.example:8088", "127.0.0.1", 8088, "127.0.0.1"));
  EXPECT_FALSE(host_header_names_us("127.0.0.1", "127.0.0.1", 8088, "127.0.0.1"));  // port 80 is not ours
  EXPECT_FALSE(host_header_names_us("127.0.0.1:8089", "127.0.0.1", 8088, "127.0.0.1"));
  EXPECT_FALSE(host_header_names_us("127.0.0.1:08088x", "127.0.0.1", 8088, "127.0.0.1"));
  EXPECT_FALSE(host_header_names_us("0.0.0.0:8088", "0.0.0.0", 8088, "192.168.1.20"));
  EXPECT_FALSE(host_header_names_us("10.0.0.9:8088", "0.0.0.0", 8088, "192.168.1.20"));  // not the address dialled
  EXPECT_FALSE(host_header_names_us("[::1]:8088", "127.0.0.1", 8088, "127.0.0.1"));
  EXPECT_FALSE(host_header_names_us("", "127.0.0.1", 8088, "127.0.0.1"));
  EXPECT_FALSE(host_header_names_us(":8088", "127.0.0.1", 8088, "127.0.0.1"));
}

TEST(LiveServer, AForeignHostHeaderIsRefusedBeforeTheToken) {
  LiveServerOptions o = options();
  o.token = "0123456789abcdef-token";
  LiveServer server(o);
  server.start();
  const int port = server.port();
  const std::string p = ":" + std::to_string(port);
  const std::string q = "/?token=0123456789abcdef-token";
  EXPECT_EQ(status_of(port, q, "Host: 127.0.0.1" + p + "\r\n"), 200);
  EXPECT_EQ(status_of(port, q, "Host: localhost" + p + "\r\n"), 200);
  EXPECT_EQ(status_of(port, "/", "Host: localhost" + p + "\r\n"), 401);  // the token still counts
  for (const std::string& path : {q, std::string("/"), std::string("/events"), std::string("/live.js")}) {
    EXPECT_EQ(status_of(port, path, "Host: rebind.evil.example" + p + "\r\n"), 403) << path;
    EXPECT_EQ(status_of(port, path, "Host: 127.0.0.1\r\n"), 403) << path;
    EXPECT_EQ(status_of(port, path, "Host: 127.0.0.1:1\r\n"), 403) << path;
    EXPECT_EQ(status_of(port, path, ""), 403) << path;  // no Host at all
    EXPECT_EQ(status_of(port, path, "Host: 127.0.0.1" + p + "\r\nHost: evil.example" + p + "\r\n"), 403) << path;
  }
  const std::string answer =
      http_exchange(port, "GET " + q + " HTTP/1.1\r\nHost: rebind.evil.example" + p + "\r\nConnection: close\r\n\r\n");
  EXPECT_EQ(answer.find("lang="), std::string::npos) << "the page must not be in a refusal";
}

TEST(LiveServerOptions, StreamsBelowTheWorkersAndEveryBoundChecked) {
  EXPECT_NO_THROW(LiveServerOptions().validate());
  LiveServerOptions o;
  o.max_streams = o.workers;
  try {
    o.validate();
    FAIL() << "max_streams == workers accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("max_streams"), std::string::npos) << e.what();
  }
  o = LiveServerOptions();
  o.max_connections = o.workers;
  EXPECT_THROW(o.validate(), InputError);
  o = LiveServerOptions();
  o.idle_timeout_s = 0.0;
  EXPECT_THROW(o.validate(), InputError);
  o = LiveServerOptions();
  o.response_timeout_s = -1.0;
  EXPECT_THROW(o.validate(), InputError);
  o = LiveServerOptions();
  o.min_rate_bytes_per_s = 0.0;
  EXPECT_THROW(o.validate(), InputError);
  o = options();
  o.max_streams = 8;
  o.workers = 8;
  EXPECT_THROW(LiveServer{o}, InputError);
}

// The figure: "a page in < 1 s with 200 idle connections open" (before: > 5 s
// with 40). Asserted with a generous bound (a loaded VM), the figure printed.
TEST(LiveServer, APageIsServedWhile200IdleAndSlowClientsAreConnected) {
  LiveServer server(options());
  server.start();
  const int port = server.port();
  std::vector<int> idle;
  for (int i = 0; i < 200; ++i) {
    const int fd = connect_to(port);
    ASSERT_GE(fd, 0) << "connection " << i;
    idle.push_back(fd);
  }
  // 20 more send their request a part at a time and never finish it (slowloris).
  for (int i = 0; i < 20; ++i) {
    const int fd = connect_to(port);
    ASSERT_GE(fd, 0);
    const std::string part = "GET / HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(port) + "\r\nX-Slow: ";
    ::send(fd, part.data(), part.size(), MSG_NOSIGNAL);
    idle.push_back(fd);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // all accepted and waiting
  EXPECT_GE(server.open_connections(), 220) << "the idle clients are held open, not turned away";
  int status = 0;
  const double first = timed([&] { status = get_page(port); });
  EXPECT_EQ(status, 200);
  std::vector<double> more;
  for (int i = 0; i < 5; ++i) more.push_back(timed([&] { EXPECT_EQ(get_page(port), 200); }));
  const double worst = std::max(first, *std::max_element(more.begin(), more.end()));
  std::printf("figure: GET / with %zu idle/slow connections open: first %.1f ms, worst of 6 %.1f ms\n", idle.size(),
              first * 1e3, worst * 1e3);
  EXPECT_LT(worst, 5.0) << "a page took " << worst << " s";
  for (const int fd : idle) ::close(fd);
}

TEST(LiveServer, IdleAndSlowClientsAreClosedAfterTheIdleTimeout) {
  LiveServerOptions o = options();
  o.idle_timeout_s = 0.5;
  LiveServer server(o);
  server.start();
  const int port = server.port();
  const int idle = connect_to(port), slow = connect_to(port), served = connect_to(port);
  ASSERT_TRUE(idle >= 0 && slow >= 0 && served >= 0);
  const std::string host = "Host: 127.0.0.1:" + std::to_string(port) + "\r\n";
  const std::string part = "GET / HTTP/1.1\r\n";
  ::send(slow, part.data(), part.size(), MSG_NOSIGNAL);
  // A kept-alive connection after its answer waits under the same rule.
  const std::string whole = "GET /mode HTTP/1.1\r\n" + host + "\r\n";
  ::send(served, whole.data(), whole.size(), MSG_NOSIGNAL);
  char buf[4096];
  ASSERT_GT(::recv(served, buf, sizeof buf, 0), 0);
  const auto t0 = Clock::now();
  std::thread dribble([&] {  // a byte every 100 ms: each read succeeds, the head never completes in time
    for (int i = 0; i < 30 && Clock::now() - t0 < std::chrono::seconds(3); ++i) {
      if (::send(slow, "X", 1, MSG_NOSIGNAL) != 1) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  });
  EXPECT_TRUE(closed_by_server(idle, 10.0));
  EXPECT_TRUE(closed_by_server(slow, 10.0));
  EXPECT_TRUE(closed_by_server(served, 10.0));
  dribble.join();
  EXPECT_EQ(server.open_connections(), 0);
  EXPECT_EQ(get_page(port), 200);
  for (const int fd : {idle, slow, served}) ::close(fd);
}

// A client that asks for a large answer and reads it a little at a time (its window
// kept small) is dropped at its deadline: it cannot keep a worker.
TEST(LiveServer, AClientThatReadsAnAnswerSlowlyIsDroppedAtTheResponseDeadline) {
  LiveServerOptions o = options();
  o.response_timeout_s = 1.0;
  o.min_rate_bytes_per_s = 16e6;  // /log's deadline: 1 s more for its 16 MB
  o.idle_timeout_s = 120.0;       // a connection closed in time was closed by the deadline
  LiveServer server(o);
  server.set_log("{\"records\":[" + std::string(16000000, ' ') +
                 "],\"counters\":{}}");  // more than socket buffers hold
  server.start();
  const int port = server.port();
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  ASSERT_GE(fd, 0);
  int small = 2048;
  ::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &small, sizeof small);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  ::inet_pton(AF_INET, "127.0.0.1", &a.sin_addr);
  ASSERT_EQ(::connect(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a), 0);
  const std::string request = "GET /log HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(port) + "\r\n\r\n";
  ::send(fd, request.data(), request.size(), MSG_NOSIGNAL);
  timeval tv{0, 100000};
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  std::size_t got = 0;
  char buf[256];
  const auto until = Clock::now() + std::chrono::seconds(30);
  bool dropped = false;
  while (Clock::now() < until && !dropped) {
    const ssize_t n = ::recv(fd, buf, sizeof buf, 0);  // 256 bytes every 100 ms: 2.5 kB/s
    if (n > 0) got += static_cast<std::size_t>(n);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    dropped = server.open_connections() == 0;
  }
  EXPECT_TRUE(dropped) << "the slow reader still holds its connection after 30 s";
  EXPECT_GT(got, 0u);
  EXPECT_LT(got, std::size_t{16000000});
  EXPECT_EQ(get_page(port), 200);
  ::close(fd);
}

TEST(LiveServer, AtMostMaxConnectionsAreKeptAndTheNewestIsServed) {
  LiveServerOptions o = options();
  o.max_connections = 24;
  LiveServer server(o);
  server.start();
  EXPECT_EQ(server.connection_limit(), 24);
  const int port = server.port();
  std::vector<int> idle;
  for (int i = 0; i < 100; ++i) idle.push_back(connect_to(port));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  EXPECT_LE(server.open_connections(), 24);
  int closed = 0;
  for (const int fd : idle) closed += closed_by_server(fd, 0.05) ? 1 : 0;
  EXPECT_GE(closed, 100 - 24) << "the oldest idle connections make room";
  EXPECT_EQ(get_page(port), 200);
  for (const int fd : idle) ::close(fd);
}

TEST(LiveServer, APageIsServedWhileEveryStreamIsTaken) {
  LiveServerOptions o = options();
  LiveServer server(o);
  TickRing ring(64);
  server.attach(ring);
  server.start();
  const int port = server.port();
  const std::string request = "GET /events HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(port) + "\r\n\r\n";
  std::vector<int> streams;
  for (int i = 0; i < o.max_streams; ++i) {
    const int fd = connect_to(port);
    ::send(fd, request.data(), request.size(), MSG_NOSIGNAL);
    char buf[256];
    ASSERT_GT(::recv(fd, buf, sizeof buf, 0), 0) << "stream " << i;  // its headers: it holds a worker now
    streams.push_back(fd);
  }
  EXPECT_EQ(status_of(port, "/events", "Host: 127.0.0.1:" + std::to_string(port) + "\r\n"), 503);
  double took = 0.0;
  int status = 0;
  took = timed([&] { status = get_page(port); });
  EXPECT_EQ(status, 200);
  EXPECT_LT(took, 5.0);
  for (const int fd : streams) ::close(fd);
  server.stop();
}

// The view never takes the descriptors the rest of the process needs: in a child with a
// low RLIMIT_NOFILE the limit is what is free minus fd_reserve; with 300 clients knocking,
// the child can still open fd_reserve sockets of its own (a driver's reconnect) and the
// view still serves a page.
TEST(LiveServer, TheRestOfTheProcessKeepsItsDescriptorsUnderAFlood) {
  int to_child[2], to_parent[2];
  ASSERT_EQ(::pipe(to_child), 0);
  ASSERT_EQ(::pipe(to_parent), 0);
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {  // the child: a deploy with few descriptors
    ::close(to_child[1]);
    ::close(to_parent[0]);
    rlimit rl{};
    ::getrlimit(RLIMIT_NOFILE, &rl);
    long open = 0;
    for (int fd = 0; fd < 4096; ++fd) open += ::fcntl(fd, F_GETFD) != -1 ? 1 : 0;
    rl.rlim_cur = static_cast<rlim_t>(open + 120);
    ::setrlimit(RLIMIT_NOFILE, &rl);
    int report[3] = {-1, -1, -1};
    try {
      LiveServerOptions o = options();
      o.fd_reserve = 40;
      LiveServer server(o);
      server.start();
      report[0] = server.port();
      report[1] = server.connection_limit();
      [[maybe_unused]] ssize_t w = ::write(to_parent[1], report, sizeof report);
      char go;
      if (::read(to_child[0], &go, 1) != 1) ::_exit(3);
      // The flood is on: open the reserve's worth less a few (the pipes, the accept in flight).
      std::vector<int> own;
      for (int i = 0; i < o.fd_reserve - 8; ++i) {
        const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
        if (fd < 0) break;
        own.push_back(fd);
      }
      report[0] = static_cast<int>(own.size());
      report[1] = server.open_connections();
      report[2] = o.fd_reserve - 8;
      for (const int fd : own) ::close(fd);
      w = ::write(to_parent[1], report, sizeof report);
      if (::read(to_child[0], &go, 1) != 1) ::_exit(3);
      server.stop();
    } catch (...) {
      [[maybe_unused]] ssize_t w = ::write(to_parent[1], report, sizeof report);
      ::_exit(4);
    }
    ::_exit(0);
  }
  ::close(to_child[0]);
  ::close(to_parent[1]);
  int report[3];
  ASSERT_EQ(::read(to_parent[0], report, sizeof report), static_cast<ssize_t>(sizeof report));
  const int port = report[0], limit = report[1];
  ASSERT_GT(port, 0) << "the child's server did not start";
  EXPECT_LE(limit, 120 - 40) << "the limit leaves fd_reserve free";
  EXPECT_GT(limit, 8);
  std::vector<int> flood;
  for (int i = 0; i < 300; ++i) {
    const int fd = connect_to(port);
    if (fd >= 0) flood.push_back(fd);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ASSERT_EQ(::write(to_child[1], "g", 1), 1);
  ASSERT_EQ(::read(to_parent[0], report, sizeof report), static_cast<ssize_t>(sizeof report));
  EXPECT_EQ(report[0], report[2]) << "the child could open only " << report[0] << " sockets of its own";
  EXPECT_LE(report[1], limit) << "the view held more sockets than its limit";
  EXPECT_EQ(get_page(port), 200);
  for (const int fd : flood) ::close(fd);
  ASSERT_EQ(::write(to_child[1], "g", 1), 1);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "child status " << status;
}

}  // namespace
}  // namespace hrcscan::live
