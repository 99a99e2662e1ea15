#include "core/control/teleoperation.hpp"

namespace hrcscan {

TeleoperationMapping::TeleoperationMapping(const TeleoperationConfig& config) noexcept : config_(config) {}

void TeleoperationMapping::update(const HapticSample& haptic, const Quat& R_RB_RE_now) noexcept {
  delta_TB_.setZero();
  R_TB_TT_now_ = haptic.q_TB_TT.normalized();
  if (!haptic.button) {
    engaged_ = false;  // released: the target is frozen
    return;
  }
  if (!engaged_) {
    // Pressed: latch the stylus and the tool; this tick moves nothing (no jump).
    engaged_ = true;
    last_p_TB_ = haptic.p_TB;
    R_TB_TT_latched_ = R_TB_TT_now_;
    R_RB_RE_latched_ = R_RB_RE_now.normalized();
    return;
  }
  delta_TB_ = haptic.p_TB - last_p_TB_;
  last_p_TB_ = haptic.p_TB;
}

// Eq. (1): ΔX_RE = R_RE_TB · S · ΔX_TB
Vec3 TeleoperationMapping::delta_RE() const noexcept { return config_.R_RE_TB * config_.scale.cwiseProduct(delta_TB_); }

// Eq. (2): ΔX_RB = R_RB_TB · S · ΔX_TB
Vec3 TeleoperationMapping::delta_RB() const noexcept { return config_.R_RB_TB * config_.scale.cwiseProduct(delta_TB_); }

// Eq. (4) (ERRATA): R_RB_RE(t) = R_RB_TB · R_TB_TT(t) · R_TB_TT(0)ᵀ · R_RB_TBᵀ · R_RB_RE(0)
Quat TeleoperationMapping::orientation_RB() const noexcept {
  const Mat3 R = config_.R_RB_TB * R_TB_TT_now_.toRotationMatrix() * R_TB_TT_latched_.toRotationMatrix().transpose() *
                 config_.R_RB_TB.transpose() * R_RB_RE_latched_.toRotationMatrix();
  return Quat(R).normalized();
}

void TeleoperationMapping::reset() noexcept {
  engaged_ = false;
  delta_TB_.setZero();
}

}  // namespace hrcscan
