#pragma once
// One simulated session of a scenario: sim::World + HybridController + the core
// Session, the tick log (DESIGN.md columns plus the simulator's ground truth)
// and the per-tick trace the metrics use.

#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "core/control/parameters.hpp"
#include "core/robot/session.hpp"
#include "experiments/run/run_metrics.hpp"
#include "experiments/run/run_trace.hpp"
#include "experiments/run/scenario.hpp"
#include "sim/robot_model.hpp"

namespace hrcscan::experiments {

/// The ground-truth columns that follow the standard tick-log columns:
/// true_fn (N, true normal contact force, mean over the tick), true_contact
/// (fraction of the tick in contact), true_nx, true_ny, true_nz (outward skin
/// normal under the tool, RB), normal_angle_deg (tool Z to the inward normal).
const std::vector<std::string>& truth_columns();

/// Sees every simulated tick, on the simulation thread, after the tick log (e.g. the
/// live view's feed: experiments/run/sim_live_feed.hpp). It may pace the simulation.
class TickTap {
 public:
  virtual ~TickTap() = default;
  /// `normal_angle_rad`: tool Z to the inward surface normal under the tool (the truth).
  virtual void tick(const ControllerInput& in, const ControllerOutput& out, double normal_angle_rad) = 0;
};

struct RunOutcome {
  RunTrace trace;
  RunSummary summary;
  SessionResult session;
  Parameters params;  ///< what the controller ran with (the true load if the scenario asks for it)
};

/// Runs `scenario` for its duration. `log` (may be null) receives the tick log
/// CSV with the truth columns. `gains` (may be null) replaces the scenario's gains.
/// `tap` (may be null) sees every tick. `robot` (may be null: the World reads it) is the
/// scenario's robot already read, shared with other runs (sim::RobotModelCache).
/// A protective stop does not end the run: the controller holds, and the
/// summary counts it. Throws InputError if the world cannot be built (start pose).
RunOutcome run_scenario(const Scenario& scenario, std::ostream* log = nullptr, const ForceGains* gains = nullptr,
                        TickTap* tap = nullptr, std::shared_ptr<const sim::RobotModel> robot = nullptr);

}  // namespace hrcscan::experiments
