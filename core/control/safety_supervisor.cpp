#include "core/control/safety_supervisor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hrcscan {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool finite(const Vec3& v) { return v.allFinite(); }
bool unit_quaternion(const Quat& q) { return q.coeffs().allFinite() && std::abs(q.norm() - 1.0) < 1e-3; }
// An extreme is NaN (not reported) or finite; ±Inf is a broken reading.
bool extremes_valid(const Vec3& v) {
  for (int i = 0; i < 3; ++i)
    if (std::isinf(v[i])) return false;
  return true;
}
SafetyVerdict fail(SafetyReason r, double value = kNaN) { return SafetyVerdict{r, value}; }

}  // namespace

SafetySupervisor::SafetySupervisor(const SafetyConfig& config) noexcept : config_(config) {}

void SafetySupervisor::start(const Pose& start_RB) noexcept { start_z_RB_ = start_RB.q.normalized() * Vec3::UnitZ(); }

bool SafetySupervisor::pose_usable(const ControllerInput& in) const noexcept {
  return finite(in.tcp_RB.p) && unit_quaternion(in.tcp_RB.q) && in.t - in.tcp_stamp <= config_.max_input_age_s;
}

bool SafetySupervisor::ft_usable(const ControllerInput& in) const noexcept {
  return finite(in.ft_SS.force) && finite(in.ft_SS.torque) && in.ft_SS.force.norm() <= config_.max_raw_force_n &&
         extremes_valid(in.ft_force_min_SS) && extremes_valid(in.ft_force_max_SS) &&
         in.t - in.ft_stamp <= config_.max_input_age_s;
}

SafetyVerdict SafetySupervisor::check_inputs(const ControllerInput& in, double previous_t, bool first) const noexcept {
  if (!std::isfinite(in.t) || (!first && !(in.t > previous_t)))
    return fail(SafetyReason::kTimeNotIncreasing, in.t - previous_t);
  if (!finite(in.tcp_RB.p) || !unit_quaternion(in.tcp_RB.q)) return fail(SafetyReason::kPoseInvalid);
  if (!finite(in.ft_SS.force) || !finite(in.ft_SS.torque) || !extremes_valid(in.ft_force_min_SS) ||
      !extremes_valid(in.ft_force_max_SS))
    return fail(SafetyReason::kFtInvalid);
  if (in.ft_SS.force.norm() > config_.max_raw_force_n) return fail(SafetyReason::kFtInvalid, in.ft_SS.force.norm());
  if (!finite(in.haptic.p_TB) || !unit_quaternion(in.haptic.q_TB_TT)) return fail(SafetyReason::kHapticInvalid);
  const double max_age = config_.max_input_age_s;
  if (!(in.t - in.tcp_stamp <= max_age)) return fail(SafetyReason::kPoseStale, in.t - in.tcp_stamp);
  if (!(in.t - in.ft_stamp <= max_age)) return fail(SafetyReason::kFtStale, in.t - in.ft_stamp);
  if (!(in.t - in.haptic_stamp <= max_age)) return fail(SafetyReason::kHapticStale, in.t - in.haptic_stamp);
  return SafetyVerdict{};
}

double SafetySupervisor::raw_force_bound(const ControllerInput& in, const Vec3& offset_SS) noexcept {
  Vec3 b;
  for (int i = 0; i < 3; ++i) {
    const double c = offset_SS[i];
    const double mean = std::abs(in.ft_SS.force[i] - c);
    const double lo = in.ft_force_min_SS[i], hi = in.ft_force_max_SS[i];
    // The mean lies within [min, max] for a consistent tick; max() keeps the bound sound if not.
    b[i] = std::isnan(lo) || std::isnan(hi) ? mean : std::max({std::abs(hi - c), std::abs(lo - c), mean});
  }
  return b.norm();
}

SafetyVerdict SafetySupervisor::check_raw_force(double bound_n) const noexcept {
  return bound_n > config_.max_force_n ? fail(SafetyReason::kForceLimitRaw, bound_n) : SafetyVerdict{};
}

SafetyVerdict SafetySupervisor::check_force(const Vec3& F_e) const noexcept {
  const double f = F_e.norm();
  return f > config_.max_force_n ? fail(SafetyReason::kForceLimit, f) : SafetyVerdict{};
}

double SafetySupervisor::tilt(const Quat& q_RB_RE) const noexcept {
  const Vec3 z = q_RB_RE.normalized() * Vec3::UnitZ();
  return std::acos(std::clamp(z.dot(start_z_RB_), -1.0, 1.0));
}

SafetyVerdict SafetySupervisor::check_target(const Pose& target, const Pose& previous) const noexcept {
  if (!finite(target.p) || !unit_quaternion(target.q)) return fail(SafetyReason::kPoseInvalid);
  const double step = (target.p - previous.p).norm();
  if (step > config_.max_translation_per_tick_m) return fail(SafetyReason::kTranslationStep, step);
  const double turn = target.q.angularDistance(previous.q);
  if (turn > config_.max_rotation_per_tick_rad) return fail(SafetyReason::kRotationStep, turn);
  const Vec3 below = (config_.workspace_min_RB - target.p).cwiseMax(0.0);
  const Vec3 above = (target.p - config_.workspace_max_RB).cwiseMax(0.0);
  if ((below.array() > 0.0).any() || (above.array() > 0.0).any())
    return fail(SafetyReason::kWorkspace, (below + above).norm());  // distance outside the box
  const double tilt_rad = tilt(target.q);
  if (tilt_rad > config_.max_tilt_rad) return fail(SafetyReason::kTiltLimit, tilt_rad);
  return SafetyVerdict{};
}

void SafetySupervisor::latch(const SafetyVerdict& verdict) noexcept {
  if (stopped() || verdict.ok()) return;
  verdict_ = verdict;
}

void SafetySupervisor::reset() noexcept { verdict_ = SafetyVerdict{}; }

}  // namespace hrcscan
