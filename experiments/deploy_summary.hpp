#pragma once
// The deploy summary: what a deploy run ended with — ticks, how it ended, the
// stop reason, the reflex that fired and its measured figure, the retract —
// written atomically beside the tick log at the end of `hrcscan deploy`.

#include <filesystem>
#include <string>

#include "core/robot/session.hpp"

namespace hrcscan {

/// The JSON document (one object, pretty-printed). Keys: ticks, duration_s, ended
/// ("done" | "interrupted" | "stopped"), stop_reason ("ok" or the safety reason),
/// stop_reflex (e.g. "force_limit_raw 41.2 N"), stop_value and stop_unit (the figure;
/// null without one), stop_t_s, stop_detail (the human-readable reason), stop_action
/// ("none" | "retract" | "hold"), retract_m, retract_end_t_s, peak_force_bound_n, log.
std::string deploy_summary_json(const SessionResult& result, double period_s, const std::filesystem::path& log);

/// `log`'s directory / "<log stem>.summary.json".
std::filesystem::path deploy_summary_path(const std::filesystem::path& log);

/// Writes the document to `path` atomically (temp file, rename). Throws on an I/O error.
void write_deploy_summary(const std::filesystem::path& path, const SessionResult& result, double period_s,
                          const std::filesystem::path& log);

}  // namespace hrcscan
