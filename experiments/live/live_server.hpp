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
// With a token every request needs `?token=` or `Authorization: Bearer` (else 401).

#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "core/io/tick_ring.hpp"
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
  int max_streams = 8;                  ///< concurrent /events clients (more: 503)
  int write_timeout_s = 2;              ///< a client that takes no data for this long is dropped
};

/// Fills the counters the ring does not know (F/T dropped, haptic lost); runs on a
/// server thread, once per frame and per client: it must not take a lock the control
/// thread takes (read lock-free copies, e.g. NetFtSensor::stats, HapticUdpDevice::counts).
using CountersFn = std::function<void(LiveCounters&)>;

class LiveServer {
 public:
  /// Reads the page's files (std::runtime_error naming a missing one). Does not bind yet.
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
  /// address cannot be bound.
  void start();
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
