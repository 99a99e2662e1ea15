#include "core/deploy/deploy_summary.hpp"

#include <cmath>

#include <nlohmann/json.hpp>

#include "core/io/atomic_file.hpp"

namespace hrcscan::deploy {
namespace {

nlohmann::ordered_json number_or_null(double v) {
  return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
}

}  // namespace

std::string deploy_summary_json(const SessionResult& r, double period_s, const std::filesystem::path& log,
                                const DeployRunExtras& extras) {
  nlohmann::ordered_json doc;
  doc["ticks"] = r.ticks;
  doc["duration_s"] = static_cast<double>(r.ticks) * period_s;
  doc["ended"] = r.stop != SafetyReason::kOk ? "stopped" : r.interrupted ? "interrupted" : "done";
  doc["stop_reason"] = safety_reason_name(r.stop);
  doc["stop_reflex"] = r.stop_figure;
  doc["stop_value"] = number_or_null(r.stop_value);
  doc["stop_unit"] =
      std::isfinite(r.stop_value) ? nlohmann::ordered_json(safety_value_unit(r.stop)) : nlohmann::ordered_json(nullptr);
  doc["stop_t_s"] = number_or_null(r.stop_t);
  doc["stop_detail"] = r.reason;
  doc["stop_action"] = stop_action_name(r.stop_action);
  doc["retract_m"] = r.retract_m;
  doc["retract_end_t_s"] = number_or_null(r.retract_end_t);
  doc["peak_force_bound_n"] = number_or_null(r.peak_force_bound_n);
  doc["log"] = log.string();
  doc["interrupted_by"] =
      extras.interrupted_by.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(extras.interrupted_by);
  doc["realtime"] = extras.realtime;
  doc["gains"] = extras.gains.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(extras.gains);
  doc["approach"] = extras.approach.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(extras.approach);
  doc["ticks_skipped"] = r.skipped_ticks;
  doc["tick_overruns"] = r.overrun_ticks;
  const double nan = std::nan("");
  doc["tick_lateness_p50_s"] = number_or_null(extras.log ? extras.log->lateness_p50_s : nan);
  doc["tick_lateness_p99_s"] = number_or_null(extras.log ? extras.log->lateness_p99_s : nan);
  doc["tick_lateness_max_s"] = number_or_null(extras.log ? extras.log->lateness_max_s : nan);
  doc["tick_duration_max_s"] = r.max_duration_s;
  doc["watchdog_fired"] = r.watchdog_fired;
  doc["log_rows"] = extras.log ? nlohmann::ordered_json(extras.log->rows_written) : nlohmann::ordered_json(nullptr);
  doc["log_rows_dropped"] =
      extras.log ? nlohmann::ordered_json(extras.log->rows_dropped) : nlohmann::ordered_json(nullptr);
  doc["log_error"] = extras.log && !extras.log->error.empty() ? nlohmann::ordered_json(extras.log->error)
                                                              : nlohmann::ordered_json(nullptr);
  if (extras.ft) {
    const drivers::NetFtStats& f = *extras.ft;
    doc["ft"] = {
        {"records", f.records}, {"dropped", f.dropped}, {"out_of_order", f.out_of_order}, {"malformed", f.malformed}};
  } else {
    doc["ft"] = nullptr;
  }
  if (extras.haptic) {
    const drivers::HapticUdpStats& h = *extras.haptic;
    doc["haptic"] = {{"packets", h.packets},
                     {"lost", h.lost},
                     {"rejected", h.rejected()},
                     {"bad_mac", h.bad_mac},
                     {"replayed", h.replayed},
                     {"out_of_order", h.out_of_order},
                     {"truncated", h.truncated},
                     {"unsigned", h.unauthenticated},
                     {"session_refused", h.session_refused},
                     {"malformed", h.malformed},
                     {"restarts", h.restarts}};
  } else {
    doc["haptic"] = nullptr;
  }
  return doc.dump(2) + "\n";
}

std::filesystem::path deploy_summary_path(const std::filesystem::path& log) {
  return log.parent_path() / (log.stem().string() + ".summary.json");
}

void write_deploy_summary(const std::filesystem::path& path, const SessionResult& result, double period_s,
                          const std::filesystem::path& log, const DeployRunExtras& extras) {
  write_file_atomically(path, deploy_summary_json(result, period_s, log, extras));
}

}  // namespace hrcscan::deploy
