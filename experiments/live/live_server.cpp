#include "experiments/live/live_server.hpp"

#include <arpa/inet.h>
#include <httplib.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <vector>

#include "core/io/input_error.hpp"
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
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '&': out += "&amp;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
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

  httplib::Server server;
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
        const auto history =
            static_cast<std::uint64_t>(std::max(1.0, options.history_s / options.tick_period_s));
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
    server.set_default_headers({{"Cache-Control", "no-store"},
                                {"X-Content-Type-Options", "nosniff"},
                                {"Content-Security-Policy",
                                 "default-src 'self'; style-src 'self' 'unsafe-inline'; connect-src 'self'"}});
    server.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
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
      auto st = std::make_shared<Stream>(options.lateness_window);
      bool first = true;
      res.set_header("X-Accel-Buffering", "no");
      res.set_chunked_content_provider(
          "text/event-stream",
          [this, st, first](std::size_t, httplib::DataSink& sink) mutable {
            if (!first) {
              // Sleep one frame period in short steps, so stop() is quick.
              const auto until = std::chrono::steady_clock::now() +
                                 std::chrono::duration<double>(options.frame_period_s);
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

LiveServer::LiveServer(LiveServerOptions options) : impl_(std::make_unique<Impl>()) {
  impl_->options = std::move(options);
  impl_->index_html = read_whole(impl_->options.page_dir / "index.html");
  for (const auto& a : assets()) impl_->files.emplace_back(a, read_whole(impl_->options.page_dir / a.file));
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
  m.server.set_socket_options([](int sock) {
    int one = 1;
    ::setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  });
  m.server.set_tcp_nodelay(true);  // headers and body go in two writes: no 40 ms delayed-ACK stall
  m.server.set_write_timeout(m.options.write_timeout_s, 0);
  m.server.set_read_timeout(5, 0);
  m.server.set_keep_alive_max_count(100);
  const std::string host = m.options.endpoint.host == "localhost" ? "127.0.0.1" : m.options.endpoint.host;
  if (m.options.endpoint.port == 0) {
    m.port = m.server.bind_to_any_port(host);
    if (m.port < 0) throw InputError(m.options.endpoint.text(), "cannot listen: " + bind_error(host, 0));
  } else {
    if (!m.server.bind_to_port(host, m.options.endpoint.port))
      throw InputError(m.options.endpoint.text(), "cannot listen: " + bind_error(host, m.options.endpoint.port));
    m.port = m.options.endpoint.port;
  }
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
