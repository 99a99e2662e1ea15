#include "experiments/live/live_server.hpp"

#include <arpa/inet.h>
#include <dirent.h>
#include <httplib.h>
#include <netdb.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <climits>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <vector>

#include "core/io/input_error.hpp"
#include "experiments/live/live_connections.hpp"
#include "experiments/live/live_frame.hpp"
#include "experiments/live/live_thread_priority.hpp"
#include "experiments/live/live_token.hpp"

namespace hrcscan::live {
namespace {

struct Asset {
  std::string path, file, mime;
};
const std::vector<Asset>& assets() {
  static const std::vector<Asset> a = {
      {"/live.js", "live.js", "text/javascript; charset=utf-8"},
      {"/live.css", "live.css", "text/css; charset=utf-8"},
      {"/uPlot.iife.min.js", "uPlot.iife.min.js", "text/javascript; charset=utf-8"},
      {"/uPlot.min.css", "uPlot.min.css", "text/css; charset=utf-8"},
  };
  return a;
}

std::string read_whole(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("live view: cannot read " + path.string());
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void replace_all(std::string& s, const std::string& from, const std::string& to) {
  for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
    s.replace(at, from.size(), to);
}

std::string html_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '&':
        out += "&amp;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

/// Why `host:port` cannot be bound, asked of the OS directly (httplib does not say).
std::string bind_error(const std::string& host, int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return std::strerror(errno);
  int one = 1;
  ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  ::inet_pton(AF_INET, host == "localhost" ? "127.0.0.1" : host.c_str(), &a.sin_addr);
  std::string why = "cannot bind";
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0)
    why = std::strerror(errno);
  else if (::listen(fd, 1) != 0)
    why = std::strerror(errno);
  ::close(fd);
  return why;
}

/// Descriptors this process may still open: RLIMIT_NOFILE's soft limit minus those open.
long free_descriptors() {
  rlimit rl{};
  if (::getrlimit(RLIMIT_NOFILE, &rl) != 0 || rl.rlim_cur == RLIM_INFINITY) return LONG_MAX;
  long open = 0;
  if (DIR* dir = ::opendir("/proc/self/fd")) {
    while (const dirent* e = ::readdir(dir))
      if (e->d_name[0] != '.') ++open;
    ::closedir(dir);
    --open;  // the directory's own descriptor
  }
  return static_cast<long>(std::min<rlim_t>(rl.rlim_cur, LONG_MAX)) - open;
}

/// The numeric address of a socket's end (getsockname or getpeername).
void socket_address(int fd, bool peer, std::string& ip, int& port) {
  sockaddr_storage a{};
  socklen_t len = sizeof a;
  const int rc = peer ? ::getpeername(fd, reinterpret_cast<sockaddr*>(&a), &len)
                      : ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  char host[NI_MAXHOST] = "", serv[NI_MAXSERV] = "";
  if (rc != 0 || ::getnameinfo(reinterpret_cast<sockaddr*>(&a), len, host, sizeof host, serv, sizeof serv,
                               NI_NUMERICHOST | NI_NUMERICSERV) != 0) {
    ip.clear();
    port = -1;
    return;
  }
  ip = host;
  port = std::atoi(serv);
}

// Raised by /events' handler on the worker that serves it: that answer is a stream, which
// only max_streams and the write timeout bound, not the response deadline.
thread_local bool t_streaming = false;
// Raised by /log's handler: a long log may take longer than the deadline at a slow but
// honest rate, so its deadline grows by its size at LiveServerOptions::min_rate_bytes_per_s.
thread_local double t_answer_extra_s = 0.0;

/// A connection's socket for httplib, that first hands out the bytes the poller has
/// already read (ConnectionPool): the request head, perhaps more. Every answer but a
/// stream must be taken by its deadline: a client that reads a byte now and then holds
/// its worker that long at most.
class PendingSocketStream final : public httplib::Stream {
 public:
  using Clock = std::chrono::steady_clock;
  PendingSocketStream(int fd, std::string& pending, int read_timeout_ms, int write_timeout_ms)
      : fd_(fd), pending_(pending), read_ms_(read_timeout_ms), write_ms_(write_timeout_ms) {}
  /// A new request: its answer is due `seconds` from now.
  void start_request(double seconds) {
    t_streaming = false;
    t_answer_extra_s = 0.0;
    start_ = Clock::now();
    seconds_ = seconds;
  }
  bool is_readable() const override { return at_ < pending_.size() || wait_for(POLLIN, read_ms_); }
  bool is_writable() const override {
    const int budget = write_budget_ms();
    return budget >= 0 && wait_for(POLLOUT, budget);
  }
  ssize_t read(char* ptr, size_t size) override {
    if (at_ < pending_.size()) {
      const std::size_t n = std::min(size, pending_.size() - at_);
      std::memcpy(ptr, pending_.data() + at_, n);
      at_ += n;
      return static_cast<ssize_t>(n);
    }
    if (!wait_for(POLLIN, read_ms_)) return -1;
    ssize_t n;
    do n = ::recv(fd_, ptr, size, 0);
    while (n < 0 && errno == EINTR);
    return n;
  }
  ssize_t write(const char* ptr, size_t size) override {
    const int budget = write_budget_ms();
    if (budget < 0 || !wait_for(POLLOUT, budget)) return -1;
    ssize_t n;
    do n = ::send(fd_, ptr, size, MSG_NOSIGNAL);
    while (n < 0 && errno == EINTR);
    return n;
  }
  void get_remote_ip_and_port(std::string& ip, int& port) const override { socket_address(fd_, true, ip, port); }
  void get_local_ip_and_port(std::string& ip, int& port) const override { socket_address(fd_, false, ip, port); }
  socket_t socket() const override { return fd_; }

  std::string_view unread() const { return std::string_view(pending_).substr(at_); }
  /// Drops what was consumed: `pending` keeps only what a next request may start with.
  void keep_unread() {
    pending_.erase(0, at_);
    at_ = 0;
  }

 private:
  /// The write timeout, or what is left of the answer's deadline if less (-1: past it).
  int write_budget_ms() const {
    if (t_streaming) return write_ms_;
    const double left_s = seconds_ + t_answer_extra_s - std::chrono::duration<double>(Clock::now() - start_).count();
    const auto left = static_cast<long long>(left_s * 1e3);
    return left <= 0 ? -1 : static_cast<int>(std::min<long long>(left, write_ms_));
  }
  bool wait_for(short events, int timeout_ms) const {
    pollfd p{fd_, events, 0};
    int n;
    do n = ::poll(&p, 1, timeout_ms);
    while (n < 0 && errno == EINTR);
    return n > 0 && (p.revents & (events | POLLHUP | POLLERR)) != 0;
  }
  int fd_;
  std::string& pending_;
  std::size_t at_ = 0;
  int read_ms_, write_ms_;
  Clock::time_point start_ = Clock::now();
  double seconds_ = 1e9;  ///< until start_request(): no deadline
};

/// httplib's server with its connections handed to a ConnectionPool instead of a worker
/// each: httplib accepts, `accepted` takes the socket, `serve` answers its requests.
class PooledServer final : public httplib::Server {
 public:
  std::function<void(int)> accepted;

  /// The requests whose heads are in `pending` (ConnectionPool::Serve).
  bool serve(int fd, std::string& pending, int read_timeout_ms, int write_timeout_ms, double response_timeout_s,
             const std::atomic<bool>& stopping) {
    PendingSocketStream stream(fd, pending, read_timeout_ms, write_timeout_ms);
    for (;;) {
      bool closed = false;
      stream.start_request(response_timeout_s);
      if (!process_request(stream, false, closed, nullptr) || closed || stopping.load()) return false;
      if (!has_request_head(stream.unread())) break;  // a pipelined request: answer it now
    }
    stream.keep_unread();
    return true;
  }

 private:
  bool process_and_close_socket(socket_t sock) override {
    accepted(sock);
    return true;
  }
};

/// httplib's task queue, made a hand-over: each accepted socket goes to the pool at
/// once (in the accepting thread); shutting the queue down shuts the pool down.
class HandOverQueue final : public httplib::TaskQueue {
 public:
  explicit HandOverQueue(std::function<void()> on_shutdown) : on_shutdown_(std::move(on_shutdown)) {}
  void enqueue(std::function<void()> fn) override { fn(); }
  void shutdown() override { on_shutdown_(); }

 private:
  std::function<void()> on_shutdown_;
};

}  // namespace

struct LiveServer::Impl {
  LiveServerOptions options;
  std::string index_html;  // with {{Q}} and {{TITLE}}
  std::vector<std::pair<Asset, std::string>> files;
  std::string log_json;
  bool log_mode = false;

  std::mutex source_mutex;  // server threads and attach/detach only: never the control thread
  const TickRing* ring = nullptr;
  CountersFn counters;

  PooledServer server;
  std::mutex pool_mutex;  // `pool`: made and shut down in the listening thread, read by the getters
  std::unique_ptr<ConnectionPool> pool;
  int connection_limit = 0;
  int listen_fd = -1;  // httplib's listening socket (set_socket_options sees it)
  std::thread thread;
  std::atomic<bool> stopping{false};
  std::atomic<bool> listen_done{false};
  std::atomic<bool> lowered{false};  // `priority` is set
  ThreadPriority priority;
  std::atomic<int> streams{0};
  int port = -1;
  bool started = false;

  /// One /events client's position in the ring.
  struct Stream {
    bool positioned = false;
    std::uint64_t next = 0;
    long missed = 0;
    LatenessWindow window;
    explicit Stream(std::size_t window_size) : window(window_size) {}
  };

  /// The next SSE frame of `st` (records since its last frame that are still in the ring).
  std::string next_frame(Stream& st) {
    std::vector<LiveSample> samples;
    LiveCounters c;
    std::lock_guard<std::mutex> lock(source_mutex);
    if (ring) {
      const std::uint64_t head = ring->pushed();
      const std::uint64_t cap = ring->capacity();
      if (!st.positioned) {
        const auto history = static_cast<std::uint64_t>(std::max(1.0, options.history_s / options.tick_period_s));
        const std::uint64_t back = std::min({history, cap, head});
        st.next = head - back;
        st.positioned = true;
      }
      if (head > st.next + cap) {  // lapped: what is older than the ring is gone
        st.missed += static_cast<long>(head - cap - st.next);
        st.next = head - cap;
      }
      samples.reserve(static_cast<std::size_t>(head - st.next));
      TickRecord rec;
      for (; st.next < head; ++st.next) {
        if (ring->read(st.next, rec)) {
          samples.push_back(sample_from_record(rec));
          st.window.push(rec.timing.lateness_s);
        } else {
          ++st.missed;  // overwritten while we read
        }
      }
      c.ticks = static_cast<long>(head);
      if (counters) counters(c);
    }
    c.lateness_p99_s = st.window.p99();
    c.view_missed = st.missed;
    return sse_event(samples, c);
  }

  bool authorized(const httplib::Request& req) const {
    if (!options.token) return true;
    if (req.has_param("token") && token_equal(*options.token, req.get_param_value("token"))) return true;
    if (req.has_header("Authorization") &&
        token_equal(*options.token, bearer_token(req.get_header_value("Authorization"))))
      return true;
    return false;
  }

  std::string query() const { return options.token ? "?token=" + *options.token : std::string(); }

  void routes() {
    server.set_default_headers(
        {{"Cache-Control", "no-store"},
         {"X-Content-Type-Options", "nosniff"},
         {"Content-Security-Policy", "default-src 'self'; style-src 'self' 'unsafe-inline'; connect-src 'self'"}});
    server.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
      if (req.get_header_value_count("Host") != 1 ||
          !host_header_names_us(req.get_header_value("Host"), options.endpoint.host, port, req.local_addr)) {
        res.status = 403;
        res.set_content("403: the Host header is not this live view's address (open it as http://" +
                            options.endpoint.host + ":" + std::to_string(port) + "/)\n",
                        "text/plain");
        return httplib::Server::HandlerResponse::Handled;
      }
      if (authorized(req)) return httplib::Server::HandlerResponse::Unhandled;
      res.status = 401;
      res.set_header("WWW-Authenticate", "Bearer");
      res.set_content("401: this live view needs its token (?token= or Authorization: Bearer)\n", "text/plain");
      return httplib::Server::HandlerResponse::Handled;
    });
    server.Get("/", [this](const httplib::Request&, httplib::Response& res) {
      std::string page = index_html;
      replace_all(page, "{{Q}}", query());
      replace_all(page, "{{TITLE}}", html_escape(options.title));
      res.set_content(page, "text/html; charset=utf-8");
    });
    for (const auto& [asset, body] : files) {
      const std::string* content = &body;
      const std::string mime = asset.mime;
      server.Get(asset.path, [content, mime](const httplib::Request&, httplib::Response& res) {
        res.set_content(*content, mime.c_str());
      });
    }
    server.Get("/mode", [this](const httplib::Request&, httplib::Response& res) {
      std::string t = options.title;
      replace_all(t, "\\", "\\\\");
      replace_all(t, "\"", "\\\"");
      char period[32];
      std::snprintf(period, sizeof period, "%.9g", options.frame_period_s);
      res.set_content(std::string("{\"mode\":\"") + (log_mode ? "log" : "live") + "\",\"title\":\"" + t +
                          "\",\"frame_period_s\":" + period + "}",
                      "application/json");
    });
    server.Get("/log", [this](const httplib::Request&, httplib::Response& res) {
      if (!log_mode) {
        res.status = 404;
        res.set_content("404: no log (this is a live view: /events)\n", "text/plain");
        return;
      }
      t_answer_extra_s = static_cast<double>(log_json.size()) / options.min_rate_bytes_per_s;
      res.set_content(log_json, "application/json");
    });
    server.Get("/events", [this](const httplib::Request&, httplib::Response& res) {
      if (log_mode) {
        res.status = 404;
        res.set_content("404: no live events (this view shows a finished log: /log)\n", "text/plain");
        return;
      }
      if (streams.fetch_add(1) >= options.max_streams) {
        streams.fetch_sub(1);
        res.status = 503;
        res.set_content("503: too many live clients\n", "text/plain");
        return;
      }
      t_streaming = true;  // this worker's answer is the stream: no response deadline
      auto st = std::make_shared<Stream>(options.lateness_window);
      bool first = true;
      res.set_header("X-Accel-Buffering", "no");
      res.set_chunked_content_provider(
          "text/event-stream",
          [this, st, first](std::size_t, httplib::DataSink& sink) mutable {
            if (!first) {
              // Sleep one frame period in short steps, so stop() is quick.
              const auto until =
                  std::chrono::steady_clock::now() + std::chrono::duration<double>(options.frame_period_s);
              while (!stopping.load() && std::chrono::steady_clock::now() < until)
                std::this_thread::sleep_for(std::chrono::milliseconds(5));
            }
            first = false;
            if (stopping.load()) {
              sink.done();
              return false;
            }
            const std::string frame = next_frame(*st);
            return sink.write(frame.data(), frame.size());
          },
          [this](bool) { streams.fetch_sub(1); });
    });
  }
};

void LiveServerOptions::validate() const {
  const auto need = [](bool ok, const std::string& field, const std::string& what) {
    if (!ok) throw InputError("live view: " + field, what);
  };
  need(workers >= 2, "workers", "expected >= 2, got " + std::to_string(workers));
  need(max_streams >= 1 && max_streams < workers, "max_streams",
       "expected 1 .. workers - 1 (" + std::to_string(workers - 1) +
           "): a stream holds a worker and a page needs one; got " + std::to_string(max_streams));
  need(max_connections > workers, "max_connections",
       "expected > workers (" + std::to_string(workers) + "), got " + std::to_string(max_connections));
  need(fd_reserve >= 0, "fd_reserve", "expected >= 0, got " + std::to_string(fd_reserve));
  need(idle_timeout_s > 0.0 && idle_timeout_s <= 3600.0, "idle_timeout_s", "expected 0 .. 3600 s");
  need(write_timeout_s >= 1, "write_timeout_s", "expected >= 1 s");
  need(response_timeout_s > 0.0 && response_timeout_s <= 3600.0, "response_timeout_s", "expected 0 .. 3600 s");
  need(min_rate_bytes_per_s >= 1.0, "min_rate_bytes_per_s", "expected >= 1 byte/s");
  need(frame_period_s > 0.0, "frame_period_s", "expected > 0 s");
}

LiveServer::LiveServer(LiveServerOptions options) : impl_(std::make_unique<Impl>()) {
  options.validate();
  impl_->options = std::move(options);
  impl_->index_html = read_whole(impl_->options.page_dir / "index.html");
  for (const auto& a : assets()) {
    const std::filesystem::path file = impl_->options.page_dir / a.file;
    if (a.file.rfind("uPlot", 0) == 0 && !std::filesystem::exists(file))
      throw std::runtime_error(
          "live view: " + file.string() +
          " is missing (uPlot, the page's plots, comes from npm: run scripts/setup, then scripts/build)");
    impl_->files.emplace_back(a, read_whole(file));
  }
}

LiveServer::~LiveServer() { stop(); }

void LiveServer::attach(const TickRing& ring, CountersFn counters) {
  std::lock_guard<std::mutex> lock(impl_->source_mutex);
  impl_->ring = &ring;
  impl_->counters = std::move(counters);
}

void LiveServer::detach() {
  std::lock_guard<std::mutex> lock(impl_->source_mutex);
  impl_->ring = nullptr;
  impl_->counters = {};
}

void LiveServer::set_log(std::string records_json) {
  impl_->log_json = std::move(records_json);
  impl_->log_mode = true;
}

void LiveServer::start() {
  Impl& m = *impl_;
  if (m.started) return;
  m.routes();
  // SO_REUSEADDR only: httplib's default adds SO_REUSEPORT, which would let a second
  // view share (and split) a port in use instead of failing to bind it.
  m.server.set_socket_options([&m](int sock) {
    int one = 1;
    ::setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    m.listen_fd = sock;
  });
  m.server.set_tcp_nodelay(true);  // headers and body go in two writes: no 40 ms delayed-ACK stall
  m.server.set_write_timeout(m.options.write_timeout_s, 0);
  m.server.set_read_timeout(2, 0);
  // Every connection is a poller's until its request is whole (live_connections.hpp); the
  // descriptors it may hold leave fd_reserve free for the rest of the process.
  const long free = free_descriptors();
  m.connection_limit = static_cast<int>(std::min<long>(m.options.max_connections, free - m.options.fd_reserve));
  if (m.connection_limit < m.options.workers + 1)
    throw InputError(m.options.endpoint.text(), "cannot listen: only " + std::to_string(free) +
                                                    " file descriptors free (ulimit -n), " +
                                                    std::to_string(m.options.fd_reserve) +
                                                    " of them kept for the robot's drivers and logs: raise ulimit -n");
  m.server.accepted = [&m](int fd) {
    std::lock_guard<std::mutex> lock(m.pool_mutex);
    if (m.pool) {
      m.pool->add(fd);
    } else {
      ::shutdown(fd, SHUT_RDWR);
      ::close(fd);
    }
  };
  m.server.new_task_queue = [&m]() -> httplib::TaskQueue* {
    ConnectionLimits limits;
    limits.workers = m.options.workers;
    limits.max_connections = m.connection_limit;
    limits.idle_timeout_s = m.options.idle_timeout_s;
    const int write_ms = m.options.write_timeout_s * 1000;
    {
      // In the listening thread, which has lowered itself: the pool's threads inherit it.
      std::lock_guard<std::mutex> lock(m.pool_mutex);
      m.pool = std::make_unique<ConnectionPool>(limits, [&m, write_ms](int fd, std::string& pending) {
        try {
          return m.server.serve(fd, pending, 2000, write_ms, m.options.response_timeout_s, m.stopping);
        } catch (...) {  // std::bad_alloc: this connection ends, the server goes on
          return false;
        }
      });
    }
    return new HandOverQueue([&m] {
      std::lock_guard<std::mutex> lock(m.pool_mutex);
      if (m.pool) m.pool->shutdown();
    });
  };
  const std::string host = m.options.endpoint.host == "localhost" ? "127.0.0.1" : m.options.endpoint.host;
  if (m.options.endpoint.port == 0) {
    m.port = m.server.bind_to_any_port(host);
    if (m.port < 0) throw InputError(m.options.endpoint.text(), "cannot listen: " + bind_error(host, 0));
  } else {
    if (!m.server.bind_to_port(host, m.options.endpoint.port))
      throw InputError(m.options.endpoint.text(), "cannot listen: " + bind_error(host, m.options.endpoint.port));
    m.port = m.options.endpoint.port;
  }
  // httplib listens with a backlog of 5: a burst of connections (a flood, or many tabs)
  // would make the next one wait for a SYN retransmit (1 s). The accept loop hands each
  // over at once, so a longer queue costs nothing.
  if (m.listen_fd >= 0) ::listen(m.listen_fd, 512);
  m.thread = std::thread([&m] {
    // Before httplib makes its worker pool in this thread: the workers inherit it.
    m.priority = lower_this_thread();
    m.lowered.store(true);
    m.server.listen_after_bind();
    m.listen_done.store(true);
  });
  m.started = true;
  // httplib's stop() does nothing until the accept loop runs: wait for it, so that a
  // stop() right after start() cannot leave the loop running (and join() waiting).
  while (!m.lowered.load() || (!m.server.is_running() && !m.listen_done.load()))
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
}

int LiveServer::port() const { return impl_->port; }

int LiveServer::connection_limit() const { return impl_->connection_limit; }

int LiveServer::open_connections() const {
  std::lock_guard<std::mutex> lock(impl_->pool_mutex);
  return impl_->pool ? impl_->pool->open() : 0;
}

const ThreadPriority& LiveServer::thread_priority() const { return impl_->priority; }

std::string LiveServer::url() const {
  return "http://" + impl_->options.endpoint.host + ":" + std::to_string(impl_->port) + "/" + impl_->query();
}

void LiveServer::stop() {
  Impl& m = *impl_;
  if (!m.started) return;
  m.stopping.store(true);
  m.server.stop();
  if (m.thread.joinable()) m.thread.join();
  m.started = false;
}

}  // namespace hrcscan::live
