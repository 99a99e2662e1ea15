#pragma once
// One control tick's inputs and outputs: the columns of the tick log (DESIGN.md).

#include <cstdint>
#include <limits>

#include "core/control/types.hpp"

namespace hrcscan {

/// Why the safety supervisor stopped (kOk: it did not).
enum class SafetyReason : std::uint8_t {
  kOk = 0,
  kForceLimit,       ///< |F_e| above safety.max_force_n
  kTiltLimit,        ///< tool Z turned more than safety.max_tilt from its start direction
  kTranslationStep,  ///< target moved more than safety.max_translation_per_tick
  kRotationStep,     ///< target turned more than safety.max_rotation_per_tick
  kWorkspace,        ///< target outside the workspace box
  kFtInvalid,        ///< F/T reading NaN/Inf or beyond the sensor's range
  kFtStale,          ///< F/T reading older than safety.max_input_age_s
  kPoseInvalid,      ///< robot pose NaN/Inf or not a unit quaternion
  kPoseStale,
  kHapticInvalid,
  kHapticStale,
  kTimeNotIncreasing,  ///< the tick's time did not advance
  kDriverFault,        ///< a device reported a failure (set by the Session)
  kForceLimitRaw,      ///< the tick's raw compensated force could have exceeded safety.max_force_n (unfiltered)
  kTickOverrun,        ///< N consecutive ticks ended past their next deadline (set by the Session; wall clock only)
  kWatchdog,           ///< the control thread did not tick for watchdog_periods; the watchdog held the robot
  kLogFailure,         ///< the tick log could not keep up (its ring was full) or could not be written
};

/// What the controller does after a stop (the tick log's `stop_action`).
enum class StopAction : std::uint8_t {
  kNone = 0,  ///< no stop: cmd_RB is the control target
  kRetract,   ///< relieving: cmd_RB is a retract target along −tool Z, to be sent
  kHold,      ///< holding: the Session calls hold(); cmd_RB is the pose held (NaN if none is known)
};

/// The tick log's name for a reason: "ok", "force_limit", ...
const char* safety_reason_name(SafetyReason reason);
/// Inverse of safety_reason_name; returns false for an unknown name.
bool parse_safety_reason(const char* name, SafetyReason& reason);
/// The unit of a reason's measured figure (ControllerOutput::safety_value): "N", "rad", "m", "s" or "".
const char* safety_value_unit(SafetyReason reason);
/// The tick log's name for an action: "none", "retract", "hold".
const char* stop_action_name(StopAction action);

struct ControllerInput {
  double t = 0.0;  ///< tick time (s)
  Pose tcp_RB;     ///< measured TCP pose in RB
  Wrench ft_SS;    ///< raw F/T reading in SS (mean over the tick)
  /// Per-axis extremes of the raw force over the tick's records (SS); NaN: not reported.
  Vec3 ft_force_min_SS = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
  Vec3 ft_force_max_SS = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
  HapticSample haptic;  ///< haptic tip pose in TB and clutch button
  /// Time stamps of the three readings; the safety supervisor stops on stale data.
  /// Replay sets them to t.
  double tcp_stamp = 0.0;
  double ft_stamp = 0.0;
  double haptic_stamp = 0.0;
};

struct ControllerOutput {
  Pose cmd_RB;                   ///< target TCP pose in RB
  Wrench external_SS;            ///< compensated external wrench F_e (gravity, bias, friction removed, filtered)
  double desired_force_n = 0.0;  ///< f_d
  double stiffness_kv = 0.0;     ///< k_v of Eq. (35) (0 while e = 0)
  /// The estimated surface stiffness along the tool axis (N/m; StiffnessEstimator).
  double stiffness_estimate_n_per_m = 0.0;
  SafetyReason safety = SafetyReason::kOk;
  bool in_contact = false;
  /// The guarded approach touched this tick: the robot should discard its queued
  /// targets (RobotInterface::brake); this target continues from the measured pose.
  bool brake = false;
  /// The figure that fired the stop, in safety_value_unit(safety): the force for a force
  /// limit (N), the tilt or turn (rad), the step or distance outside the box (m), the data's
  /// age or the time step (s); NaN without a stop or without a figure (invalid data, driver fault).
  double safety_value = std::numeric_limits<double>::quiet_NaN();
  StopAction stop_action = StopAction::kNone;
  /// Upper bound of the compensated contact force magnitude within the tick (N, unfiltered):
  /// what the raw force limit checks (SafetySupervisor::raw_force_bound). NaN before a good tick.
  double force_bound_n = std::numeric_limits<double>::quiet_NaN();
  /// How far the retract has commanded the tool back along −tool Z from the stop pose (m).
  double retract_m = 0.0;
  /// While retracting: the farthest the retract goes (the stop pose, retract_max_m back along
  /// −tool Z) and its speed (m/s), for a robot that relieves by one point-to-point move
  /// (RobotInterface::relieve) instead of streaming cmd_RB.
  Pose retract_end_RB;
  double retract_speed_m_s = 0.0;
};

}  // namespace hrcscan
