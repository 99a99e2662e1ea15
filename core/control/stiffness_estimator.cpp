#include "core/control/stiffness_estimator.hpp"

#include <algorithm>
#include <cmath>

namespace hrcscan {

StiffnessEstimator::StiffnessEstimator(const StiffnessEstimationConfig& config) noexcept : config_(config) { reset(); }

void StiffnessEstimator::reset() noexcept {
  restart();
  fitted_samples_ = 0;
  estimate_ = std::clamp(config_.initial_n_per_m, config_.min_n_per_m, config_.max_n_per_m);
}

void StiffnessEstimator::restart() noexcept {
  w_ = sx_ = sy_ = sxx_ = sxy_ = x0_ = 0.0;
  n_ = 0;
}

void StiffnessEstimator::approach_sample(double pressing_n, double commanded_m) noexcept {
  if (!std::isfinite(pressing_n) || !std::isfinite(commanded_m) || pressing_n < config_.fit_from_n) return;
  if (n_ == 0) x0_ = commanded_m;
  const double x = commanded_m - x0_;
  const double lambda = config_.forgetting;
  w_ = lambda * w_ + 1.0;
  sx_ = lambda * sx_ + x;
  sy_ = lambda * sy_ + pressing_n;
  sxx_ = lambda * sxx_ + x * x;
  sxy_ = lambda * sxy_ + x * pressing_n;
  ++n_;
}

double StiffnessEstimator::touch() noexcept {
  // Weighted least squares slope: (W·Σxy − Σx·Σy) / (W·Σxx − (Σx)²).
  const double det = w_ * sxx_ - sx_ * sx_;
  double k = config_.max_n_per_m;  // too stiff to resolve within the approach
  if (n_ >= 2 && det > 0.0) k = (w_ * sxy_ - sx_ * sy_) / det;
  fitted_samples_ = n_;
  if (std::isfinite(k)) estimate_ = std::clamp(k, config_.min_n_per_m, config_.max_n_per_m);
  restart();
  return estimate_;
}

}  // namespace hrcscan
