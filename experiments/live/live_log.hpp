#pragma once
// A finished run's log.csv as the live view's records (`hrcscan view DIR`): the
// same samples the live stream sends, so the page shows a log as it showed the run.

#include <filesystem>
#include <string>
#include <vector>

#include "experiments/live/live_counters.hpp"
#include "experiments/live/live_sample.hpp"

namespace hrcscan::live {

/// The samples of a tick log: needs t, px, py, qw..qz, cmd_px, cmd_py, cmd_qw..cmd_qz,
/// fez, fd, safety, button; uses safety_value, normal_angle_deg (the truth of a
/// simulated log), true_contact and tick_late_s when present. Throws InputError naming
/// the file (and line, column) otherwise.
std::vector<LiveSample> read_log_samples(const std::filesystem::path& log_csv);

/// The counters of a whole log: ticks, the lateness p99 over every row (NaN without tick_late_s).
LiveCounters log_counters(const std::vector<LiveSample>& samples);

}  // namespace hrcscan::live
