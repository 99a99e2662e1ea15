#pragma once
// The conditions a gain set must hold under, as a real setup meets them: the
// robot's command latency (the TT lookahead), the surface stiffness, and where
// the probe starts. A scenario × a condition is one variant run; `hrcscan tune`
// optimises over them and `compare-gains` tabulates them.

#include <optional>
#include <string>
#include <vector>

#include "core/robot/robot_timing.hpp"
#include "experiments/run/scenario.hpp"

namespace hrcscan::experiments {

/// The values each condition takes; an empty list keeps the scenario's own.
struct RunConditions {
  /// The command latencies (s): TT lookaheads in [0.01, 1] or, with the speed channel, its
  /// delays (timing.speed_delay_s) in [0, 1].
  std::vector<double> lookahead_s;
  /// The channel the runs command the arm through: none keeps each scenario's; TT or speed
  /// replaces it (`--channel`), the speed channel taking its other keys from the scenario.
  std::optional<CommandChannel> channel;
  std::vector<double> stiffness_n_per_m;  ///< > 0 replaces the phantom's k_0; 0: the phantom's own
  /// The contact's damping (N·s/m): a value >= 0 replaces the phantom's (0: undamped, a spring as
  /// a real patient's tissue may be); NaN: the phantom's own.
  std::vector<double> contact_damping_ns_per_m;
  std::vector<double> start_height_m;  ///< tip height above the skin at the start
  /// Simulated seconds after the expected first contact (a start height h adds
  /// h / the approach speed, ForceControlConfig::approach_speed_m_s); 0: the scenario's duration.
  double duration_after_contact_s = 0.0;
};

/// One variant: the scenario with one value of each condition.
struct ConditionedScenario {
  Scenario scenario;
  std::string label;  ///< e.g. "tune_belly 3000 N/m h 0.2 m"
  double lookahead_s = 0.0;
  double stiffness_n_per_m = 0.0;         ///< the phantom's k_0 in this variant
  double contact_damping_ns_per_m = 0.0;  ///< the phantom's contact damping in this variant
};

/// Every scenario × stiffness × contact damping × start height × lookahead, in that order of
/// nesting (lookahead innermost). Throws InputError for a value out of range.
std::vector<ConditionedScenario> expand_conditions(const std::vector<Scenario>& scenarios, const RunConditions& c);

/// Sets a variant's command latency: the TT lookahead, or the speed channel's delay when its
/// scenario commands through that channel.
void set_command_latency(ConditionedScenario& v, double latency_s);

/// Parses "a,b,c" of numbers (a CLI list); `what` names it in errors.
std::vector<double> parse_number_list(const std::string& text, const std::string& what);
/// A contact-damping list ("own,0": numbers >= 0 N·s/m, `own` the phantom's own, as NaN).
std::vector<double> parse_damping_list(const std::string& text, const std::string& what);

/// The command latency a gain set is chosen by (RobotTiming::equivalent_latency_s) at the
/// condition `latency_s` of `channel`, without jitter: the lookahead for TT, the delay
/// plus one control period `period_s` for the speed channel.
double equivalent_latency(CommandChannel channel, double latency_s, double period_s);

}  // namespace hrcscan::experiments
