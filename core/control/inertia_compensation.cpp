#include "core/control/inertia_compensation.hpp"

#include <algorithm>

namespace hrcscan {

InertiaCompensator::InertiaCompensator(const InertiaCompensationConfig& config, const LoadParameters& load,
                                       double period_s) noexcept
    : config_(config),
      mass_kg_(config.gravity_m_s2 > 0.0 ? load.gravity_n / config.gravity_m_s2 : 0.0),
      cog_RE_(load.com_SS - config.tcp_in_SS_m),
      period_s_(period_s) {
  config_.delay_ticks = std::clamp(config_.delay_ticks, 1, kCapacity - 2);
}

void InertiaCompensator::push_target(const Pose& target_RB) noexcept {
  if (!config_.enabled) return;
  for (int i = kCapacity - 1; i > 0; --i) targets_[i] = targets_[i - 1];
  targets_[0] = target_RB;
  count_ = std::min(count_ + 1, kCapacity);
}

Vec3 InertiaCompensator::cog_RB(int i) const noexcept { return targets_[i].p + targets_[i].q * cog_RE_; }

Vec3 InertiaCompensator::cog_acceleration_RB() const noexcept {
  // targets_[0] is target k−1 (the newest sent); with delay d the robot crossed
  // from target k−d−1 to k−d during the tick that ends now, after k−d−2 to k−d−1:
  // the mean acceleration over it is the second difference of those three.
  const int d = config_.delay_ticks;
  if (!config_.enabled || count_ < d + 2) return Vec3::Zero();
  const double T = period_s_;
  return (cog_RB(d - 1) - 2.0 * cog_RB(d) + cog_RB(d + 1)) / (T * T);
}

Vec3 InertiaCompensator::force_SS(const Mat3& R_RB_SS) const noexcept {
  return mass_kg_ * (R_RB_SS.transpose() * cog_acceleration_RB());  // the reading had −m·a
}

}  // namespace hrcscan
