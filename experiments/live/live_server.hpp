#pragma once
// The live view's HTTP server, on threads of its own (cpp-httplib; this is the one
// file that includes it). Read-only: GET only, and no endpoint changes anything.
//   /                       the page (page/index.html)
//   /live.js, /live.css     the page's script and style
//   /uPlot.iife.min.js, /uPlot.min.css   the plotting library (npm's uplot, from the build tree)
//   /events                 Server-Sent Events: every frame_period_s a frame with the records
//                           read from the ring since the last one (lossy: TickRing::read) and the counters
//   /log                    a finished run's records (`hrcscan view`), one JSON document
//   /mode                   {"mode":"live"|"log","title":...}
// The control thread never waits for it: the server only reads the ring (seqlock
// copies) and counters that are lock-free to read, its threads run at SCHED_IDLE
// (live_thread_priority.hpp), and a slow client stalls only its own connection, which
// a write timeout ends.
// Bounded (live_connections.hpp): a connection waits for its request in a poller, not
// in a worker, so idle or slow clients hold no worker; at most max_connections sockets,
// fewer than the descriptors the process has free minus fd_reserve (the robot's drivers
// must still be able to reconnect); an answer must be taken within response_timeout_s
// (a client reading a byte now and then cannot keep a worker); /events streams fewer
// than the workers, so a page is always served.
// A request whose Host header is not the bound address, the address the client
// connected to or localhost, with the port, gets 403: a page of another site whose name
// an attacker resolves to this address (DNS rebinding) cannot read the view.
// With a token every request needs `?token=` or `Authorization: Bearer` (else 401).

#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "core/log/tick_ring.hpp"
#include "experiments/live/live_counters.hpp"
#include "experiments/live/live_endpoint.hpp"
#include "experiments/live/live_thread_priority.hpp"

namespace hrcscan::live {

struct LiveServerOptions {
  LiveEndpoint endpoint;                ///< where to listen (port 0: any free port)
  std::optional<std::string> token;     ///< required on every request when set
  std::filesystem::path page_dir;       ///< the page and uPlot's files (live_page_dir())
  std::string title = "hrcscan";        ///< shown in the page's header
  double frame_period_s = 0.05;         ///< SSE frame period (20 Hz)
  double history_s = 30.0;              ///< a new client first gets up to this much of the ring's past
  double tick_period_s = 0.02;          ///< the control period (to turn history_s into records)
  std::size_t lateness_window = 500;    ///< records the lateness p99 is taken over
  int max_streams = 6;                  ///< concurrent /events clients (more: 503); below `workers`
  int workers = 8;                      ///< threads serving complete requests; a stream holds one
  int max_connections = 256;            ///< sockets open at most (a new one closes the longest-waiting)
  int fd_reserve = 64;                  ///< descriptors left free for the rest of the process (drivers, logs)
  double idle_timeout_s = 5.0;          ///< a request must be complete this long after connect / the last response
  int write_timeout_s = 2;              ///< a client that takes no data for this long is dropped
  double response_timeout_s = 10.0;     ///< an answer (not /events) must be taken within this ...
  double min_rate_bytes_per_s = 100e3;  ///< ... plus, for /log, its size at this rate (an honest slow link)

  /// Throws InputError naming the field of a value out of range (e.g. max_streams >= workers).
  void validate() const;
};

/// Fills the counters the ring does not know (F/T dropped, haptic lost); runs on a
/// server thread, once per frame and per client: it must not take a lock the control
/// thread takes (read lock-free copies, e.g. NetFtSensor::stats, HapticUdpDevice::counts).
using CountersFn = std::function<void(LiveCounters&)>;

class LiveServer {
 public:
  /// Checks the options (validate()), reads the page's files (std::runtime_error naming a
  /// missing one). Does not bind yet.
  explicit LiveServer(LiveServerOptions options);
  ~LiveServer();
  LiveServer(const LiveServer&) = delete;
  LiveServer& operator=(const LiveServer&) = delete;

  /// The records to stream (live mode). `ring` must outlive the server or the next
  /// detach(); `counters` may be empty. Any thread; before or after start().
  void attach(const TickRing& ring, CountersFn counters = {});
  /// Stops reading the ring (e.g. before it is destroyed); /events then sends counters only.
  void detach();
  /// Log mode: /log serves `records_json` ({"records":[...],"counters":{...}}). Before start().
  void set_log(std::string records_json);

  /// Binds and starts serving. Throws InputError "ADDR:PORT: cannot listen: why" if the
  /// address cannot be bound or too few file descriptors are free (fd_reserve + a few).
  void start();
  /// Sockets the server keeps open at most: max_connections, or fewer when the process
  /// has fewer descriptors free than that plus fd_reserve. After start().
  int connection_limit() const;
  /// Client sockets open now. After start().
  int open_connections() const;
  /// The port bound (the chosen one for port 0). After start().
  int port() const;
  /// What the server's threads got (SCHED_IDLE, or the fallback and why). After start().
  const ThreadPriority& thread_priority() const;
  /// http://HOST:PORT/ (with ?token=... when a token is set).
  std::string url() const;
  /// Ends every stream and joins the threads. Idempotent.
  void stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hrcscan::live
