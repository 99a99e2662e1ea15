#pragma once
// The conditions a gain set must hold under, as a real setup meets them: the
// robot's command latency (the TT lookahead), the surface stiffness, and where
// the probe starts. A scenario × a condition is one variant run; `hrcscan tune`
// optimises over them and `compare-gains` tabulates them.

#include <string>
#include <vector>

#include "experiments/run/scenario.hpp"

namespace hrcscan::experiments {

/// The values each condition takes; an empty list keeps the scenario's own.
struct RunConditions {
  std::vector<double> lookahead_s;        ///< TT lookaheads (s), each in [0.01, 1]
  std::vector<double> stiffness_n_per_m;  ///< > 0 replaces the phantom's k_0; 0: the phantom's own
  std::vector<double> start_height_m;     ///< tip height above the skin at the start
  /// Simulated seconds after the expected first contact (a start height h adds
  /// h / max_approach_speed of approach); 0: the scenario's duration.
  double duration_after_contact_s = 0.0;
};

/// One variant: the scenario with one value of each condition.
struct ConditionedScenario {
  Scenario scenario;
  std::string label;  ///< e.g. "tune_belly 3000 N/m h 0.2 m"
  double lookahead_s = 0.0;
  double stiffness_n_per_m = 0.0;  ///< the phantom's k_0 in this variant
};

/// Every scenario × stiffness × start height × lookahead, in that order of nesting
/// (lookahead innermost). Throws InputError for a value out of range.
std::vector<ConditionedScenario> expand_conditions(const std::vector<Scenario>& scenarios, const RunConditions& c);

/// Parses "a,b,c" of numbers (a CLI list); `what` names it in errors.
std::vector<double> parse_number_list(const std::string& text, const std::string& what);

}  // namespace hrcscan::experiments
