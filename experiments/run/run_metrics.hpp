#pragma once
// The run summary of DESIGN.md ("Run summary"), computed from a RunTrace.
// Force figures are on the compensated normal force f_ez, angle figures
// between tool Z and the true surface normal.
//
//   first contact   the first tick with any true contact
//   settling        the first tick t_s at or after first contact from which
//                   |f_ez − f_d| <= 1 N holds for 1 s (every tick of [t_s, t_s + 1 s]);
//                   settling_time_s = t_s − t_first_contact; NaN if it never settles
//   steady window   from the settling tick to the end (from first contact if
//                   the run never settles): steady_rms_error_n, within_1n/2n_fraction
//   peak_force_n    max |f_ez| over the whole run
//   first_contact_peak_n  max |f_ez| over the kFirstContactWindow after first contact
//   approach_speed_m_s    the fastest descent of the measured TCP (RB z, the tool
//                   starts pointing down), per tick, before first contact (NaN
//                   without positions in the trace)
//   angles          over the ticks after first contact that are in true contact
//   contact_lost    fraction of the ticks after first contact with no true contact
//   safety_stops    transitions of the safety state from ok to a stop
//   scan window     from first contact + kScanWindowDelay to the first protective
//                   stop or the end (from first contact if that is shorter than 1 s):
//                   scan_force_std_n, the figure the HRC vs teleoperation comparison uses

#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "experiments/run/run_trace.hpp"

namespace hrcscan::experiments {

/// Band and hold time of the settling criterion.
inline constexpr double kSettleBand = 1.0;  ///< N
inline constexpr double kSettleHold = 1.0;  ///< s
/// The scan window starts this long after first contact (s): the approach transient is excluded.
inline constexpr double kScanWindowDelay = 5.0;
/// The first-contact transient: this long after first contact (s).
inline constexpr double kFirstContactWindow = 3.0;

struct RunSummary {
  double settling_time_s = 0.0;  ///< NaN: never settled
  double steady_rms_error_n = 0.0;
  double within_1n_fraction = 0.0;
  double within_2n_fraction = 0.0;
  double peak_force_n = 0.0;
  double mean_normal_angle_deg = 0.0;
  double p95_normal_angle_deg = 0.0;
  double contact_lost_fraction = 0.0;
  long safety_stops = 0;
  double sim_time_s = 0.0;
  double wall_time_s = 0.0;
  double real_time_factor = 0.0;  ///< sim_time / wall_time
  // Extra keys.
  double first_contact_s = 0.0;           ///< NaN: never touched
  double scan_force_mean_n = 0.0;         ///< mean f_ez over the scan window
  double scan_force_std_n = 0.0;          ///< standard deviation of f_ez over the scan window
  double mean_true_normal_force_n = 0.0;  ///< mean true normal force over the steady window
  double first_contact_peak_n = 0.0;      ///< max |f_ez| in the first kFirstContactWindow of contact
  double approach_speed_m_s = 0.0;        ///< fastest descent of the TCP before contact (m/s; NaN: unknown)
  long ticks = 0;
};

/// Computes the summary. Throws std::invalid_argument if the trace's columns differ in length.
RunSummary summarize(const RunTrace& trace);

/// The summary as JSON (NaN becomes null).
nlohmann::ordered_json summary_json(const RunSummary& s);
/// Keys of summary_json in order (the DESIGN.md keys first).
const std::vector<const char*>& summary_keys();
/// The value of `key` (NaN for an unknown key).
double summary_value(const RunSummary& s, const std::string& key);

}  // namespace hrcscan::experiments
