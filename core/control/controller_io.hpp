#pragma once
// One control tick's inputs and outputs: the columns of the tick log (DESIGN.md).

#include <cstdint>
#include <limits>

#include "core/control/types.hpp"

namespace hrcscan {

/// Why the safety supervisor stopped (kOk: it did not).
enum class SafetyReason : std::uint8_t {
  kOk = 0,
  kForceLimit,        ///< |F_e| above safety.max_force_n
  kTiltLimit,         ///< tool Z turned more than safety.max_tilt from its start direction
  kTranslationStep,   ///< target moved more than safety.max_translation_per_tick
  kRotationStep,      ///< target turned more than safety.max_rotation_per_tick
  kWorkspace,         ///< target outside the workspace box
  kFtInvalid,         ///< F/T reading NaN/Inf or beyond the sensor's range
  kFtStale,           ///< F/T reading older than safety.max_input_age_s
  kPoseInvalid,       ///< robot pose NaN/Inf or not a unit quaternion
  kPoseStale,
  kHapticInvalid,
  kHapticStale,
  kTimeNotIncreasing, ///< the tick's time did not advance
  kDriverFault,       ///< a device reported a failure (set by the Session)
};

/// The tick log's name for a reason: "ok", "force_limit", ...
const char* safety_reason_name(SafetyReason reason);
/// Inverse of safety_reason_name; returns false for an unknown name.
bool parse_safety_reason(const char* name, SafetyReason& reason);

struct ControllerInput {
  double t = 0.0;        ///< tick time (s)
  Pose tcp_RB;           ///< measured TCP pose in RB
  Wrench ft_SS;          ///< raw F/T reading in SS (mean over the tick)
  /// Per-axis extremes of the raw force over the tick's records (SS); NaN: not reported.
  Vec3 ft_force_min_SS = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
  Vec3 ft_force_max_SS = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
  HapticSample haptic;   ///< haptic tip pose in TB and clutch button
  /// Time stamps of the three readings; the safety supervisor stops on stale data.
  /// Replay sets them to t.
  double tcp_stamp = 0.0;
  double ft_stamp = 0.0;
  double haptic_stamp = 0.0;
};

struct ControllerOutput {
  Pose cmd_RB;              ///< target TCP pose in RB
  Wrench external_SS;       ///< compensated external wrench F_e (gravity, bias, friction removed, filtered)
  double desired_force_n = 0.0;  ///< f_d
  double stiffness_kv = 0.0;     ///< k_v of Eq. (35) (0 while e = 0)
  /// The estimated surface stiffness along the tool axis (N/m; StiffnessEstimator).
  double stiffness_estimate_n_per_m = 0.0;
  SafetyReason safety = SafetyReason::kOk;
  bool in_contact = false;
  /// The guarded approach touched this tick: the robot should discard its queued
  /// targets (RobotInterface::brake); this target continues from the measured pose.
  bool brake = false;
};

}  // namespace hrcscan
