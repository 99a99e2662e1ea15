#include "core/control/friction_compensation.hpp"

#include <algorithm>
#include <cmath>

namespace hrcscan {

FrictionCompensator::FrictionCompensator(const FrictionCompensationConfig& config, double mu_k) noexcept
    : config_(config), mu_k_(mu_k) {}

bool FrictionCompensator::sliding(const Vec3& v_RE) const noexcept {
  return std::hypot(v_RE.x(), v_RE.y()) > config_.static_speed_m_per_s;
}

// Eq. (25) as a direction: F'_ex = F_ex + μ̂N cos φ, F'_ey = F_ey + μ̂N sin φ, φ = heading of v, N = max(0, −F_ez)
// (the paper's sgn(F_ex)(|F_ex| − |μ̂ cos φ F_ez|) where sgn(F_ex) = −sgn(v_x), and likewise for y).
Vec3 FrictionCompensator::compensate(const Vec3& F_e_SS, const Vec3& v_RE) const noexcept {
  if (!config_.enabled || !sliding(v_RE)) return F_e_SS;
  const double phi = std::atan2(v_RE.y(), v_RE.x());
  const double friction_n = mu_k_ * std::max(0.0, -F_e_SS.z());  // only a pressing (F_ez < 0) contact rubs
  Vec3 out = F_e_SS;
  out.x() += friction_n * std::cos(phi);
  out.y() += friction_n * std::sin(phi);
  return out;
}

}  // namespace hrcscan
