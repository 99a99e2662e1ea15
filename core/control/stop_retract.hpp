#pragma once
// Relieve, then hold: after a protective stop in contact the tool backs off
// along −tool Z (the stop pose's) at a bounded speed until the contact force
// is gone or a maximum distance is commanded and reached, then holds. Holding
// where the stop happened would leave the probe pressing with the force that
// caused the stop. Not in the paper.
//
// Targets are computed from the stop pose and the distance commanded so far,
// never from later measured poses: every step is speed·dt, the total at most
// SafetyConfig::retract_max_m. Real-time safe.

#include "core/control/controller_config.hpp"
#include "core/control/types.hpp"

namespace hrcscan {

class StopRetract {
 public:
  explicit StopRetract(const SafetyConfig& config) noexcept;

  /// Starts a retract from `stop_RB` (the measured pose at the stop). `blind`: no force
  /// reading to end it on; it runs to the full distance.
  void begin(const Pose& stop_RB, bool blind) noexcept;
  /// The force reading became untrustworthy: run to the full distance.
  void make_blind() noexcept { blind_ = true; }
  /// Ends the retract now (e.g. the robot itself failed).
  void cancel() noexcept { active_ = false; }
  void reset() noexcept;

  /// One tick while active().
  /// \param[in] force_n      compensated |F| of this tick (N, unfiltered); ignored when blind
  /// \param[in] measured_RB  this tick's measured pose, or nullptr if it cannot be trusted
  /// \param[in] dt           control period (s)
  /// \return the target to send; once active() turns false, the last one sent
  const Pose& step(double force_n, const Pose* measured_RB, double dt) noexcept;

  bool active() const noexcept { return active_; }
  bool blind() const noexcept { return blind_; }
  /// The distance commanded back from the stop pose so far (m).
  double commanded_m() const noexcept { return commanded_m_; }
  /// True once it ended because |F| fell below the release force.
  bool released() const noexcept { return released_; }
  const Pose& target() const noexcept { return target_RB_; }
  /// The farthest target: the stop pose moved retract_max_m along −tool Z (valid once begun).
  Pose end() const noexcept;
  double speed_m_s() const noexcept { return config_.retract_speed_m_per_s; }

 private:
  SafetyConfig config_;
  bool active_ = false;
  bool blind_ = false;
  bool released_ = false;
  Pose stop_RB_;
  Pose target_RB_;
  Vec3 back_RB_ = Vec3::Zero();  ///< −tool Z of the stop pose, in RB
  double commanded_m_ = 0.0;
  double settle_s_ = 0.0;
};

}  // namespace hrcscan
