#pragma once
// The deploy summary: what a deploy run ended with — ticks, how it ended, the
// stop reason, the reflex that fired and its measured figure, the retract —
// written atomically beside the tick log at the end of `hrcscan deploy`.

#include <filesystem>
#include <string>

#include "core/drivers/haptic_udp.hpp"
#include "core/drivers/netft_sensor.hpp"
#include "core/log/tick_log_thread.hpp"
#include "core/robot/session.hpp"

namespace hrcscan::deploy {

/// What deploy adds to the session's result: the signal that ended it, the log
/// writer's figures, whether --realtime was in force.
struct DeployRunExtras {
  std::string interrupted_by;                       ///< "SIGINT", "SIGTERM", "SIGHUP" or ""
  bool realtime = false;                            ///< SCHED_FIFO etc. in force for the run
  std::string gains;                                ///< the gains the controller ran (gains_in_use), "" if not known
  std::string approach;                             ///< its guarded approach (approach_in_use), "" if off
  const TickLogStats* log = nullptr;                ///< null: no log figures
  const drivers::NetFtStats* ft = nullptr;          ///< null: no F/T stream figures
  const drivers::HapticUdpStats* haptic = nullptr;  ///< null: no haptic stream figures
};

/// The JSON document (one object, pretty-printed). Keys: ticks, duration_s, ended
/// ("done" | "interrupted" | "stopped"), stop_reason ("ok" or the safety reason),
/// stop_reflex (e.g. "force_limit_raw 41.2 N"), stop_value and stop_unit (the figure;
/// null without one), stop_t_s, stop_detail (the human-readable reason), stop_action
/// ("none" | "retract" | "hold"), retract_m, retract_end_t_s, peak_force_bound_n, log; then the
/// real-time figures: interrupted_by (the signal, or null), realtime (bool), gains (the set the
/// controller ran and its values at the deploy's latency, or null), approach (its guarded
/// approach's speed and what slowed it, or null: approach_in_use), ticks_skipped,
/// tick_overruns, tick_lateness_p50_s / _p99_s / _max_s (over the rows written; null without),
/// tick_duration_max_s, watchdog_fired, log_rows, log_rows_dropped, log_error (null if none);
/// then the streams: ft {records, dropped, out_of_order, malformed} and haptic {packets, lost,
/// rejected, bad_mac, replayed, out_of_order, truncated, unsigned, session_refused, malformed,
/// restarts} (each null without its figures).
std::string deploy_summary_json(const SessionResult& result, double period_s, const std::filesystem::path& log,
                                const DeployRunExtras& extras = {});

/// `log`'s directory / "<log stem>.summary.json".
std::filesystem::path deploy_summary_path(const std::filesystem::path& log);

/// Writes the document to `path` atomically (temp file, rename). Throws on an I/O error.
void write_deploy_summary(const std::filesystem::path& path, const SessionResult& result, double period_s,
                          const std::filesystem::path& log, const DeployRunExtras& extras = {});

}  // namespace hrcscan::deploy
