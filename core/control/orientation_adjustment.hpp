#pragma once
// Autonomous orientation adjustment, Eqs. (42)–(48): the tool Z (V_cur) turns
// towards the direction of the resultant external force reversed (V_tar = −F_e)
// about V_cur × V_tar, by at most θ_thresh per tick (Eq. 45), and only while in
// contact (|F_e| above a threshold, with hysteresis). An optional loop gain < 1
// turns a fraction of the angle per tick (OrientationConfig::gain).

#include "core/control/controller_config.hpp"
#include "core/control/types.hpp"

namespace hrcscan {

/// Eqs. (46)–(47): Rodrigues' rotation of `angle` (rad) about the unit `axis`.
Mat3 rodrigues(const Vec3& axis, double angle) noexcept;

class OrientationAdjuster {
 public:
  explicit OrientationAdjuster(const OrientationConfig& config) noexcept;

  /// Updates the contact state from |F_e| and returns R_RE_RE', the rotation to
  /// apply in RE this tick (identity when out of contact or aligned).
  /// \param[in] F_e_SS  compensated external force in SS (= RE axes)
  Mat3 step(const Vec3& F_e_SS) noexcept;

  bool in_contact() const noexcept { return in_contact_; }
  /// Angle between tool Z and −F_e at the last step (rad).
  double misalignment() const noexcept { return misalignment_; }
  /// The angle turned at the last step (rad).
  double last_step() const noexcept { return last_step_; }
  void reset() noexcept;

 private:
  OrientationConfig config_;
  bool in_contact_ = false;
  double misalignment_ = 0.0;
  double last_step_ = 0.0;
};

}  // namespace hrcscan
