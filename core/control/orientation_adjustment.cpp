#include "core/control/orientation_adjustment.hpp"

#include <algorithm>
#include <cmath>

namespace hrcscan {

// Eqs. (46)–(47): R = I + sin θ M_v + (1 − cos θ) M_v², M_v the cross-product matrix of the unit axis
Mat3 rodrigues(const Vec3& axis, double angle) noexcept {
  Mat3 M;
  M << 0, -axis.z(), axis.y(), axis.z(), 0, -axis.x(), -axis.y(), axis.x(), 0;
  return Mat3::Identity() + std::sin(angle) * M + (1.0 - std::cos(angle)) * M * M;
}

OrientationAdjuster::OrientationAdjuster(const OrientationConfig& config) noexcept : config_(config) {}

void OrientationAdjuster::reset() noexcept {
  in_contact_ = false;
  misalignment_ = last_step_ = 0.0;
}

Mat3 OrientationAdjuster::step(const Vec3& F_e_SS) noexcept {
  const double magnitude = F_e_SS.norm();
  if (in_contact_ && magnitude < config_.contact_off_n)
    in_contact_ = false;
  else if (!in_contact_ && magnitude > config_.contact_on_n)
    in_contact_ = true;
  last_step_ = 0.0;
  // Eq. (42): V_cur = [0, 0, 1]ᵀ;  Eq. (43): V_tar = −F_e
  const Vec3 v_cur = Vec3::UnitZ();
  const Vec3 v_tar = -F_e_SS;
  misalignment_ = magnitude > 0.0 ? std::acos(std::clamp(v_cur.dot(v_tar) / magnitude, -1.0, 1.0)) : 0.0;
  if (!config_.enabled || !in_contact_ || misalignment_ <= config_.deadband_rad) return Mat3::Identity();
  // Eq. (44): V_rot = V_cur × V_tar (normalised for Rodrigues' formula)
  const Vec3 v_rot = v_cur.cross(v_tar);
  const double n = v_rot.norm();
  if (n < 1e-12 * magnitude) return Mat3::Identity();  // aligned, or pulling straight back: no defined axis
  // Eq. (45): θ = min(arccos(V_cur·V_tar / |V_cur||V_tar|), θ_thresh), the angle
  // scaled by the loop gain first (1: the paper's law)
  last_step_ = std::min(config_.gain * misalignment_, config_.max_step_rad);
  return rodrigues(v_rot / n, last_step_);
}

}  // namespace hrcscan
