#pragma once
// The safety supervisor: checks every input and every target before it can
// reach the robot. Any violation latches a protective stop that names its
// reason and the figure that fired it; only reset() clears it. What the robot
// does after the stop (retract, then hold) is StopRetract's.

#include "core/control/controller_config.hpp"
#include "core/control/controller_io.hpp"
#include "core/control/types.hpp"

namespace hrcscan {

/// A check's verdict: kOk, or the reason and its measured figure (in safety_value_unit(reason)).
struct SafetyVerdict {
  SafetyReason reason = SafetyReason::kOk;
  double value = 0.0;
  bool ok() const noexcept { return reason == SafetyReason::kOk; }
};

class SafetySupervisor {
 public:
  explicit SafetySupervisor(const SafetyConfig& config) noexcept;

  /// Latches the start orientation (reference of the tilt limit).
  void start(const Pose& start_RB) noexcept;

  /// NaN/Inf/out-of-range and stale data; time must advance. Returns kOk or the reason.
  SafetyVerdict check_inputs(const ControllerInput& in, double previous_t, bool first) const noexcept;
  /// The measured pose is finite, a unit quaternion and not stale.
  bool pose_usable(const ControllerInput& in) const noexcept;
  /// The F/T reading (mean and extremes) is finite, within the sensor's range and not stale.
  bool ft_usable(const ControllerInput& in) const noexcept;

  /// Upper bound of |F − c| over the tick's raw records (N), c = `offset_SS` (bias + load
  /// gravity in SS, Eqs. 17–20; constant within a tick since the orientation is). Each
  /// record's component lies in [min_i, max_i], so |f_i − c_i| ≤ max(|max_i − c_i|,
  /// |min_i − c_i|) =: b_i and |f − c| ≤ |b| for every record. Where an axis's extremes are
  /// NaN (not reported) the tick mean stands in: then it bounds only the mean.
  static double raw_force_bound(const ControllerInput& in, const Vec3& offset_SS) noexcept;
  /// The raw bound against max_force_n (force_limit_raw): checked unfiltered, before anything else.
  SafetyVerdict check_raw_force(double bound_n) const noexcept;
  /// |F_e| (filtered) against the contact force limit.
  SafetyVerdict check_force(const Vec3& F_e) const noexcept;
  /// Per-tick translation and rotation, workspace box and tilt.
  SafetyVerdict check_target(const Pose& target_RB, const Pose& previous_target_RB) const noexcept;

  /// Latches a stop. The first reason (and its figure) is kept.
  void latch(const SafetyVerdict& verdict) noexcept;
  void reset() noexcept;

  bool stopped() const noexcept { return verdict_.reason != SafetyReason::kOk; }
  SafetyReason reason() const noexcept { return verdict_.reason; }
  /// The figure that fired the stop (NaN where the reason has none).
  double value() const noexcept { return verdict_.value; }
  /// Angle between tool Z of `q_RB_RE` and the start tool Z (rad).
  double tilt(const Quat& q_RB_RE) const noexcept;
  const SafetyConfig& config() const noexcept { return config_; }

 private:
  SafetyConfig config_;
  Vec3 start_z_RB_ = Vec3::UnitZ();
  SafetyVerdict verdict_;
};

}  // namespace hrcscan
