#pragma once
// What `hrcscan deploy` checks before it touches the robot: no silent defaults.
//  - the load (gravity + F/T bias compensation) must come from a parameters
//    file (`hrcscan calibrate`), or be switched off by --no-load-compensation;
//  - the friction coefficient must come from a file (`hrcscan identify-friction`),
//    or friction compensation be off (--no-friction-compensation, or the
//    controller configuration's friction.enabled: false);
//  - the gains must state a validated command-latency range that covers the
//    deploy's (RobotTiming::command_latency_s of its timing), or the user passes
//    --allow-unvalidated-gains.
// Provenance is Parameters::from_file, never a comparison with default values.

#include <string>
#include <vector>

#include "core/robot/robot_timing.hpp"
#include "core/deploy/deploy_config.hpp"

namespace hrcscan::deploy {

/// The user's explicit choices on the command line.
struct DeployChoices {
  bool no_load_compensation = false;      ///< run with zero load and bias
  bool no_friction_compensation = false;  ///< switch friction compensation (Eq. 25) off
  bool allow_unvalidated_gains = false;   ///< run gains whose validated latency range does not cover the deploy's
};

/// Applies `choices` to `config` (zero load; friction compensation off) and checks
/// the rest against `timing` (load_deploy_timing of the deploy file). Throws InputError with one line naming what is missing or out of
/// range and how to fix it (`deploy_file` names the deploy YAML). Returns one
/// note per choice taken, to be logged (stderr, the run's summary).
std::vector<std::string> apply_deploy_preflight(DeployConfig& config, const RobotTiming& timing,
                                                const DeployChoices& choices, const std::string& deploy_file);

/// One line: the gain set the controller runs at the deploy's command latency (after
/// apply_deploy_preflight) — which set of a latency schedule, and how it is scaled.
std::string gains_in_use(const DeployConfig& config);

/// One line: the guarded approach the controller runs (after apply_deploy_preflight): its speed
/// and, when the touch's bound slows it (ForceControlConfig::approach_speed_m_s), why; "" when the
/// approach is off (the paper's law).
std::string approach_in_use(const DeployConfig& config);

/// One line: the computed gain margin of the force loop the controller runs (after
/// apply_deploy_preflight) behind the deploy's command latency, over the gains' validated
/// stiffness range, on undamped contact (core/control/force_loop_margin.hpp), and the `hrcscan
/// tune` command that makes a set for this latency; "" when the gains state no stiffness range.
std::string stability_margin_in_use(const DeployConfig& config, const RobotTiming& timing);

}  // namespace hrcscan::deploy
