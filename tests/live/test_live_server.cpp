// The live server against a plain HTTP client (cpp-httplib's): SSE frames carry the
// ticks pushed into the ring, in order; the token is required when set; a port in
// use is refused naming ADDR:PORT; a stalled client never holds the producer back.

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <dirent.h>
#include <sched.h>
#include <sys/resource.h>

#include <atomic>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "core/io/input_error.hpp"
#include "experiments/live/live_server.hpp"
#include "tests/live/live_test_options.hpp"
// After Eigen: httplib.h brings <resolv.h>, whose `_res` macro breaks Eigen's parameter names.
#include <httplib.h>

namespace hrcscan::live {
namespace {

const char* kToken = "0123456789abcdef-token";

LiveServerOptions options() { return live_test_options(); }

void push(TickRing& ring, std::uint64_t i) {
  ControllerInput in;
  ControllerOutput out;
  in.t = 0.02 * static_cast<double>(i);
  out.external_SS.force.z() = -0.01 * static_cast<double>(i);
  out.desired_force_n = -5.0;
  if (i >= 150) {
    out.safety = SafetyReason::kForceLimit;
    out.safety_value = 8.5;
  }
  TickTiming timing;
  timing.lateness_s = 1e-5 * static_cast<double>(i % 7);
  TickRecord discarded;
  if (ring.backlog() >= ring.capacity()) ring.try_pop(discarded);
  ASSERT_TRUE(ring.try_push(in, out, timing));
}

/// Reads /events until `done` says so (or 10 s), handing each frame's JSON to `on_frame`.
void read_events(int port, const std::function<bool(const nlohmann::json&)>& on_frame) {
  httplib::Client client("127.0.0.1", port);
  client.set_read_timeout(10, 0);
  std::string buffer;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  client.Get("/events", [&](const char* data, std::size_t n) {
    buffer.append(data, n);
    for (auto end = buffer.find("\n\n"); end != std::string::npos; end = buffer.find("\n\n")) {
      const std::string event = buffer.substr(0, end);
      buffer.erase(0, end + 2);
      EXPECT_EQ(event.rfind("data: ", 0), 0u);
      if (!on_frame(nlohmann::json::parse(event.substr(6)))) return false;
    }
    return std::chrono::steady_clock::now() < deadline;
  });
}

TEST(LiveServer, SseFramesCarryEveryTickOfTheRingInOrder) {
  TickRing ring(1024);
  for (std::uint64_t i = 0; i < 100; ++i) push(ring, i);
  LiveServer server(options());
  server.attach(ring, [](LiveCounters& c) { c.ft_records_dropped = 7; });
  server.start();
  std::vector<nlohmann::json> records;
  int frames = 0;
  std::thread producer;
  read_events(server.port(), [&](const nlohmann::json& f) {
    ++frames;
    for (const auto& r : f["records"]) records.push_back(r);
    EXPECT_EQ(f["counters"]["ft_records_dropped"], 7);
    EXPECT_TRUE(f["counters"]["haptic_packets_lost"].is_null());
    if (frames == 2)
      producer = std::thread([&] {
        for (std::uint64_t i = 100; i < 200; ++i) push(ring, i);
      });
    return records.size() < 200;
  });
  producer.join();
  ASSERT_EQ(records.size(), 200u);
  for (std::size_t i = 0; i < records.size(); ++i) {
    EXPECT_EQ(records[i]["i"].get<std::uint64_t>(), i);
    EXPECT_DOUBLE_EQ(records[i]["t"].get<double>(), 0.02 * static_cast<double>(i));
    EXPECT_DOUBLE_EQ(records[i]["f_ez"].get<double>(), -0.01 * static_cast<double>(i));
    EXPECT_EQ(records[i]["safety"], i >= 150 ? "force_limit" : "ok");
  }
  EXPECT_DOUBLE_EQ(records[199]["safety_value"].get<double>(), 8.5);
  EXPECT_GE(frames, 3);
  server.stop();
}

/// The TIDs of this process's threads named `name`.
std::vector<pid_t> threads_named(const std::string& name) {
  std::vector<pid_t> tids;
  DIR* dir = ::opendir("/proc/self/task");
  if (!dir) return tids;
  while (const dirent* e = ::readdir(dir)) {
    if (e->d_name[0] == '.') continue;
    std::ifstream comm(std::string("/proc/self/task/") + e->d_name + "/comm");
    std::string line;
    if (std::getline(comm, line) && line == name) tids.push_back(static_cast<pid_t>(std::stoi(e->d_name)));
  }
  ::closedir(dir);
  return tids;
}

// Every thread of the server (the listening one and httplib's workers, which inherit
// it) runs at SCHED_IDLE, the lowest priority there is, so serving never delays the
// control thread; the thread that started it keeps its own.
TEST(LiveServer, ItsThreadsRunAtTheLowestPriority) {
  const int policy_before = sched_getscheduler(0);
  TickRing ring(64);
  push(ring, 0);
  LiveServer server(options());
  server.attach(ring);
  server.start();
  read_events(server.port(), [](const nlohmann::json&) { return false; });  // a worker served a stream
  const ThreadPriority& p = server.thread_priority();
  const auto tids = threads_named(kLiveThreadName);
  ASSERT_GE(tids.size(), 2u) << "the listening thread and at least one worker";
  if (p.idle) {
    EXPECT_EQ(p.how, "SCHED_IDLE");
    for (pid_t tid : tids) EXPECT_EQ(sched_getscheduler(tid), SCHED_IDLE) << "thread " << tid;
  } else {  // refused here (e.g. a seccomp filter): nice 19, said in `how`
    ASSERT_EQ(p.how.rfind("nice 19", 0), 0u) << p.how;
    for (pid_t tid : tids) EXPECT_EQ(getpriority(PRIO_PROCESS, static_cast<id_t>(tid)), 19) << "thread " << tid;
  }
  EXPECT_EQ(sched_getscheduler(0), policy_before);  // the caller's thread is left alone
  server.stop();
  EXPECT_TRUE(threads_named(kLiveThreadName).empty());
}

TEST(LiveServer, ServesThePageAndAssetsReadOnly) {
  LiveServer server(options());
  server.start();
  httplib::Client client("127.0.0.1", server.port());
  const auto page = client.Get("/");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  EXPECT_NE(page->body.find("live.js"), std::string::npos);
  EXPECT_EQ(page->body.find("{{Q}}"), std::string::npos);
  for (const char* asset : {"/live.js", "/live.css", "/uPlot.iife.min.js", "/uPlot.min.css", "/mode"}) {
    const auto res = client.Get(asset);
    ASSERT_TRUE(res) << asset;
    EXPECT_EQ(res->status, 200) << asset;
  }
  const auto post = client.Post("/", "x", "text/plain");
  ASSERT_TRUE(post);
  EXPECT_NE(post->status, 200);  // nothing but GET
  const auto log = client.Get("/log");
  ASSERT_TRUE(log);
  EXPECT_EQ(log->status, 404);  // a live view has no log
}

TEST(LiveServer, TokenIsRequiredAsQueryOrBearerHeader) {
  LiveServerOptions o = options();
  o.token = kToken;
  LiveServer server(o);
  server.start();
  httplib::Client client("127.0.0.1", server.port());
  EXPECT_EQ(client.Get("/")->status, 401);
  EXPECT_EQ(client.Get("/events")->status, 401);
  EXPECT_EQ(client.Get("/?token=0123456789abcdef-tokem")->status, 401);
  EXPECT_EQ(client.Get("/live.js?token=0123456789abcdef-token")->status, 200);
  const auto page = client.Get("/?token=0123456789abcdef-token");
  EXPECT_EQ(page->status, 200);
  EXPECT_NE(page->body.find("live.js?token=0123456789abcdef-token"), std::string::npos);
  EXPECT_EQ(client.Get("/mode", {{"Authorization", "Bearer 0123456789abcdef-token"}})->status, 200);
  EXPECT_EQ(client.Get("/mode", {{"Authorization", "Bearer wrong"}})->status, 401);
}

TEST(LiveServer, LogModeServesTheLogAndNoEvents) {
  LiveServer server(options());
  server.set_log("{\"records\":[],\"counters\":{}}");
  server.start();
  httplib::Client client("127.0.0.1", server.port());
  EXPECT_EQ(client.Get("/log")->body, "{\"records\":[],\"counters\":{}}");
  EXPECT_EQ(client.Get("/events")->status, 404);
  EXPECT_NE(client.Get("/mode")->body.find("\"log\""), std::string::npos);
}

TEST(LiveServer, APortInUseIsRefusedNamingIt) {
  LiveServer first(options());
  first.start();
  LiveServerOptions o = options();
  o.endpoint.port = first.port();
  LiveServer second(o);
  try {
    second.start();
    FAIL() << "bound a port in use";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("127.0.0.1:" + std::to_string(first.port())), std::string::npos) << e.what();
  }
}

TEST(LiveServer, AStalledClientNeverHoldsTheProducerBack) {
  TickRing ring(512);
  LiveServerOptions o = options();
  o.write_timeout_s = 1;
  LiveServer server(o);
  server.attach(ring);
  server.start();
  // A client that asks for the events and never reads: its receive buffer, then the
  // server's send buffer fill up, and the server's write for it blocks.
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  ASSERT_GE(fd, 0);
  int small = 1024;
  ::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &small, sizeof small);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(server.port()));
  ::inet_pton(AF_INET, "127.0.0.1", &a.sin_addr);
  ASSERT_EQ(::connect(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a), 0);
  const std::string request = "GET /events HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(server.port()) + "\r\n\r\n";
  ASSERT_EQ(::send(fd, request.data(), request.size(), 0), static_cast<ssize_t>(request.size()));
  // The producer pushes for a while, as a control thread would; every push succeeds.
  const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(1500);
  std::uint64_t pushed = 0;
  while (std::chrono::steady_clock::now() < until) {
    push(ring, pushed++);
    if (pushed % 64 == 0) std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  EXPECT_EQ(ring.pushed(), pushed);
  // A second client is served meanwhile: the server is not wedged by the first.
  bool got = false;
  read_events(server.port(), [&](const nlohmann::json& f) {
    got = f["counters"]["ticks"].get<std::uint64_t>() == pushed;
    return false;
  });
  EXPECT_TRUE(got);
  ::close(fd);
  server.stop();
}

}  // namespace
}  // namespace hrcscan::live
