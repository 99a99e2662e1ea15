#pragma once
// What `hrcscan identify-latency --channel speed` does with the arm, beside what it fits
// (identification/speed_channel_fit.hpp): the plan of small TCP speed steps, the collection
// that streams it through any RobotInterface while recording every monitor sample, the rule
// of when a fit is believed (accept_speed_fit) and the timing block made from it. The TT
// channel's siblings are in identification/latency_collection.hpp; the verb
// (experiments/cli/identify_speed_channel.cpp) only opens the robot and writes the file.

#include <vector>

#include "core/robot/interfaces.hpp"
#include "core/robot/robot_timing.hpp"
#include "identification/speed_channel_fit.hpp"

namespace hrcscan::identification {

struct SpeedStepOptions {
  double speed_m_s = 0.02;  ///< the step's speed along the axis
  double hold_s = 0.4;      ///< each speed and each rest lasts this long
  int axis = 2;             ///< 0 x, 1 y, 2 z of RB
  int repeats = 2;
  double settle_s = 0.3;  ///< at rest first
  double period_s = 0.02;
};

/// The commanded speed along the axis, one per control period: at rest for settle_s, then per
/// repeat +v, rest, −v, rest, each for hold_s. Equal steps up and down: the arm ends where it
/// started.
std::vector<double> plan_speed_steps(const SpeedStepOptions& o);

/// What the collection recorded: the commands as the fit takes them and the positions along
/// the axis at every new monitor sample.
struct SpeedRecording {
  SpeedSteps steps;
  PositionSeries measured;
};

/// Streams `plan_v` through `robot`: from the TCP where it stands, each period a target one
/// period further at that step's speed (which a speed-channel driver sends as that twist),
/// the monitor polled every millisecond between them; then `command_t_s` + 0.3 s at rest.
/// `command_acc_m_s2`, `command_t_s`: the commands' acc and t (the driver's). Throws
/// std::runtime_error("robot: <its last_error>") when the robot fails.
SpeedRecording collect_speed_steps(RobotInterface& robot, Clock& clock, const std::vector<double>& plan_v,
                                   const SpeedStepOptions& o, double command_acc_m_s2, double command_t_s);

/// The rule before a fit is believed: at least 50 monitor samples and a residual below a fifth
/// of the distance one step moves (speed × hold). Throws std::runtime_error naming what failed
/// ("...: nothing written").
void accept_speed_fit(const SpeedFit& fit, const SpeedStepOptions& o);

/// The timing block of an accepted fit: the speed channel with the fitted delay and
/// acceleration; `arot_rad_s2`, `command_t_s` and `lookahead_s` as configured (not measured).
RobotTiming speed_timing(const SpeedFit& fit, double arot_rad_s2, double command_t_s, double lookahead_s);

}  // namespace hrcscan::identification
