#include "core/control/stiffness_estimator.hpp"

#include <algorithm>
#include <cmath>

namespace hrcscan {
namespace {
/// Covariance of the prior (N/mm)² per mm²: a prior worth 1e-3 mm² of motion,
/// i.e. overruled by the first millimetre of contact motion.
constexpr double kPriorCovariance = 1e3;
}  // namespace

StiffnessEstimator::StiffnessEstimator(const StiffnessEstimationConfig& config) noexcept : config_(config) {
  reset();
}

void StiffnessEstimator::reset() noexcept {
  primed_ = false;
  f_prev_ = s_prev_ = 0.0;
  estimate_ = std::clamp(config_.initial_n_per_m, config_.min_n_per_m, config_.max_n_per_m);
  theta_mm_ = estimate_ * 1e-3;
  p_ = kPriorCovariance;
  samples_ = 0;
}

double StiffnessEstimator::update(double pressing_n, double s_m, bool in_contact) noexcept {
  if (!std::isfinite(pressing_n) || !std::isfinite(s_m)) return estimate_;
  if (!primed_ || !in_contact) {
    primed_ = true;
    f_prev_ = pressing_n;
    s_prev_ = s_m;
    return estimate_;
  }
  const double ds = s_m - s_prev_;
  if (std::abs(ds) < config_.min_step_m) return estimate_;  // keep the reference point until it moves
  const double x = ds * 1e3;  // mm
  const double y = pressing_n - f_prev_;
  f_prev_ = pressing_n;
  s_prev_ = s_m;
  // An increment whose own ratio is far outside the range is not the spring: the
  // surface moved under the sliding probe, or its damping spoke. It is skipped.
  const double ratio_n_per_m = y / ds;
  if (!(ratio_n_per_m > 0.5 * config_.min_n_per_m && ratio_n_per_m < 2.0 * config_.max_n_per_m)) return estimate_;
  // Scalar RLS with forgetting λ: K = P x / (λ + x P x), θ += K (y − x θ), P = (P − K x P) / λ.
  const double lambda = config_.forgetting;
  const double gain = p_ * x / (lambda + x * p_ * x);
  theta_mm_ += gain * (y - x * theta_mm_);
  p_ = std::min(kPriorCovariance, (p_ - gain * x * p_) / lambda);
  ++samples_;
  estimate_ = std::clamp(theta_mm_ * 1e3, config_.min_n_per_m, config_.max_n_per_m);
  return estimate_;
}

}  // namespace hrcscan
