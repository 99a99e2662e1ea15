#pragma once
// The live view's connections, bounded so that no client can starve the others or the
// process (issue 23, item 5). A connection waits for its request in one poller thread
// (epoll), never in a worker: the poller reads what arrives and hands the socket to a
// worker only once a whole request head is there. So
//   - an idle client (connected, sends nothing) or a slow one (its request a byte at a
//     time) holds no worker, and is closed when its head is not complete idle_timeout_s
//     after it connected (or after its last response);
//   - at most max_connections sockets are open: a new connection closes the one that
//     has waited longest for its request, so the newest client (a page being loaded)
//     is served, and the process's file descriptors are never all the view's.
// A worker is held only while it serves a complete request, or for a stream
// (LiveServer's /events, fewer than the workers). No HTTP here: `Serve` is given the
// socket and the bytes read so far.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <mutex>
#include <string>
#include <string_view>
#include <thread>
#include <unordered_map>
#include <vector>

namespace hrcscan::live {

struct ConnectionLimits {
  int workers = 8;                     ///< threads that serve complete requests (>= 1)
  int max_connections = 256;           ///< sockets open at most (>= 1); a new one closes the longest-waiting
  double idle_timeout_s = 5.0;         ///< a request head must be complete this long after connect or the last response
  std::size_t max_head_bytes = 16384;  ///< a longer request head closes the connection
};

/// True once `bytes` holds a whole HTTP request head (its empty line).
bool has_request_head(std::string_view bytes);

class ConnectionPool {
 public:
  /// Serves the request(s) whose heads are in `pending` (bytes read from `fd`; at least one
  /// whole head), reading more from `fd` itself if it must (a body); leaves in `pending`
  /// what it did not consume. Returns true to keep the connection for another request.
  /// Runs on a worker; may throw nothing.
  using Serve = std::function<bool(int fd, std::string& pending)>;

  /// Starts the poller and the workers; they inherit the calling thread's name and
  /// scheduling (live_thread_priority.hpp). Throws std::system_error if epoll fails.
  ConnectionPool(ConnectionLimits limits, Serve serve);
  ~ConnectionPool();  ///< shutdown()
  ConnectionPool(const ConnectionPool&) = delete;
  ConnectionPool& operator=(const ConnectionPool&) = delete;

  /// Takes over `fd` (an accepted socket): it waits for its request in the poller.
  /// Closes it at once after shutdown().
  void add(int fd);
  /// Closes every waiting socket, waits for the workers' current requests and joins
  /// every thread. A Serve that streams must end on its own (LiveServer's stop flag). Idempotent.
  void shutdown();

  int open() const { return open_.load(); }             ///< sockets open now (waiting, queued or served)
  long evicted() const { return evicted_.load(); }      ///< closed to make room for a newer one
  long timed_out() const { return timed_out_.load(); }  ///< closed with no complete request after idle_timeout_s

 private:
  using Clock = std::chrono::steady_clock;
  struct Waiting {
    std::string bytes;           ///< read so far
    Clock::time_point since;     ///< connected or last served: the oldest is evicted first
    Clock::time_point deadline;  ///< its head must be complete by then
  };
  struct Ready {
    int fd = -1;
    std::string bytes;
  };

  void poll_loop();
  void work_loop();
  /// With mutex_ held: reads what `fd` has; true if it is still open (waiting or ready).
  bool read_waiting(int fd, Waiting& w);
  void wait_locked(int fd, std::string bytes);  ///< with mutex_ held: back to the poller
  void close_locked(int fd);                    ///< with mutex_ held: a waiting socket, gone
  void close_socket(int fd);

  const ConnectionLimits limits_;
  const Serve serve_;
  int epoll_fd_ = -1;
  int wake_fd_ = -1;  ///< an eventfd: ends the poller's wait on shutdown

  std::mutex mutex_;
  std::condition_variable ready_cv_;
  std::unordered_map<int, Waiting> waiting_;
  std::deque<Ready> ready_;
  bool stopping_ = false;
  std::atomic<int> open_{0};
  std::atomic<long> evicted_{0};
  std::atomic<long> timed_out_{0};

  std::thread poller_;
  std::vector<std::thread> workers_;
  std::once_flag shutdown_once_;
};

}  // namespace hrcscan::live
