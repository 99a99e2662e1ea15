#pragma once
// What `hrcscan identify-latency` does with the arm, beside what it fits
// (identification/latency_fit.hpp): the plan of small joint steps and ramps, the collection
// that streams it through any RobotInterface while recording every monitor sample, the fits
// of the recording, and the rule of when a fit is believed (accept_latency_fit) — then the
// timing block (core/robot/robot_timing.hpp) made from it. The verb only parses its flags,
// opens the robot and writes the file; the collection's siblings are collect_calibration and
// collect_friction.

#include <functional>
#include <vector>

#include "core/control/types.hpp"
#include "core/robot/interfaces.hpp"
#include "core/robot/robot_timing.hpp"
#include "identification/latency_fit.hpp"

namespace hrcscan::identification {

/// The streamed joint targets, one per control period, and where the ramps are.
struct LatencyPlan {
  std::vector<JointVector> targets;
  struct Ramp {
    int joint;                ///< 0-based
    std::size_t first, last;  ///< target indices: the hold before the ramp .. its end
    std::size_t window_end;   ///< measured samples until this target's send time belong to it
  };
  std::vector<Ramp> ramps;
};

struct LatencyPlanOptions {
  std::vector<int> joints;                                 ///< 0-based
  double step_rad = 3.14159265358979323846 / 180.0;        ///< each step, reached in one period
  double ramp_rad = 3.0 * 3.14159265358979323846 / 180.0;  ///< the ramp's amplitude
  double ramp_speed_rad_s = 3.0 * 3.14159265358979323846 / 180.0;
  double settle_s = 0.3;  ///< holding the start first
  double hold_s = 0.5;    ///< after each move (longer than the lookahead)
  double period_s = 0.02;
};

/// From `q0`, per joint: up a step, back, down, back (each held), then a ramp up and back.
/// Every target is within one step or the ramp's amplitude of q0, and the plan ends at q0.
LatencyPlan plan_latency_moves(const JointVector& q0, const LatencyPlanOptions& o);

/// Calls `poll` once, then every millisecond until the clock reaches `due`: between two commands
/// of a collection, every monitor frame (8 ms apart) is caught.
void poll_until(Clock& clock, double due, const std::function<void()>& poll);

/// Reads `robot`'s state into `s`; true if it is a new monitor sample (its stamp differs from
/// `last_stamp`, which then takes it). Throws std::runtime_error("robot: <its last_error>")
/// when the read fails.
bool read_new_sample(RobotInterface& robot, RobotState& s, double& last_stamp);

/// What the collection recorded.
struct LatencyRecording {
  std::vector<double> sent_t;      ///< each target's send time (s, the clock's)
  std::vector<double> late_s;      ///< each send behind its slot on the period grid
  std::vector<double> measured_t;  ///< each new monitor sample's stamp
  std::vector<JointVector> measured_q;
};

/// Streams `plan` through `robot` (one target per period from the clock's next period, the
/// monitor polled every millisecond between them), then the TT probe: a brake with the arm
/// still and `probe_s` of holding targets at `q_hold` (the driver checks TT's state after the
/// clear and initialises it again if the clear ended it). `tcp_of` maps joints to the TCP pose
/// send_target takes. Throws std::runtime_error("robot: <its last_error>") when the robot fails.
LatencyRecording collect_latency(RobotInterface& robot, Clock& clock, const LatencyPlan& plan, double period_s,
                                 const std::function<Pose(const JointVector&)>& tcp_of, const JointVector& q_hold,
                                 double probe_s);

/// The recording's fits, on the plan's joints only.
struct LatencyFits {
  DelayFit delay;         ///< the TT model's delay (the lookahead the robot plays)
  RampLagFit lag;         ///< the ramps' lag (the delay plus the backlog of late sends)
  double jitter_s = 0.0;  ///< the sends' spread behind their slots (max - min lateness), within 0-0.5 s
  double frame_s = 0.0;   ///< the monitor frames' median interval
};

LatencyFits fit_latency_recording(const LatencyPlan& plan, const LatencyPlanOptions& options,
                                  const JointVector& q_start, const LatencyRecording& recording);

/// The rule before a fit is believed: at least 50 monitor samples, a residual below a quarter
/// of the step, a delay within the timing block's lookahead range. Throws std::runtime_error
/// naming what failed ("...: nothing written").
void accept_latency_fit(const LatencyFits& fits, double step_rad);

/// The timing block of an accepted fit and the TT probe's findings.
RobotTiming latency_timing(const LatencyFits& fits, bool clear_ends, double reinit_s, int state_after_init);

}  // namespace hrcscan::identification
