#include "core/control/stiffness_estimator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hrcscan {

StiffnessEstimator::StiffnessEstimator(const StiffnessEstimationConfig& config) noexcept : config_(config) { reset(); }

void StiffnessEstimator::reset() noexcept {
  restart();
  fitted_samples_ = 0;
  estimate_ = std::clamp(config_.initial_n_per_m, config_.min_n_per_m, config_.max_n_per_m);
}

void StiffnessEstimator::restart() noexcept {
  w_ = sx_ = sy_ = sxx_ = sxy_ = x0_ = 0.0;
  last_p_ = last_x_ = earlier_p_ = earlier_x_ = last_end_p_ = 0.0;
  n_ = raw_n_ = 0;
}

void StiffnessEstimator::approach_sample(double pressing_n, double commanded_m, double end_pressing_n) noexcept {
  if (!std::isfinite(pressing_n) || !std::isfinite(commanded_m)) return;
  earlier_p_ = last_p_;
  earlier_x_ = last_x_;
  last_p_ = pressing_n;
  last_end_p_ = end_pressing_n;
  last_x_ = commanded_m;
  ++raw_n_;
  if (pressing_n < config_.fit_from_n) return;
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

double StiffnessEstimator::two_tick_estimate() const noexcept {
  const double D = std::abs(last_x_ - earlier_x_);
  const double m0 = earlier_p_, m1 = last_p_;
  if (raw_n_ < 2 || !(D > 0.0) || !(m0 > config_.touch_tick_from_n) || !(m1 > m0))
    return std::numeric_limits<double>::quiet_NaN();
  const double r = m0 / m1;
  if (r > 1.0 / 3.0) return (m1 - m0) / D;          // both ticks in contact: the line's slope
  const double u = D * (r + std::sqrt(r * r + r));  // depth at the end of the partial tick
  return m1 / (u + 0.5 * D);
}

double StiffnessEstimator::partial_tick_estimate() const noexcept {
  const double D = std::abs(last_x_ - earlier_x_);
  const double m = last_p_, F = last_end_p_;
  if (raw_n_ < 2 || !(D > 0.0) || !(m > config_.touch_tick_from_n) || !(F >= m))
    return std::numeric_limits<double>::quiet_NaN();
  return F * F / (2.0 * m * D);
}

double StiffnessEstimator::touch() noexcept {
  // Weighted least squares slope: (W·Σxy − Σx·Σy) / (W·Σxx − (Σx)²).
  const double det = w_ * sxx_ - sx_ * sx_;
  double k = config_.max_n_per_m;  // too stiff to resolve within the approach
  int used = n_;
  if (n_ >= 2 && det > 0.0) {
    k = (w_ * sxy_ - sx_ * sy_) / det;
  } else if (const double k2 = two_tick_estimate(); std::isfinite(k2)) {
    k = k2;
    used = 2;
  } else if (const double k1 = partial_tick_estimate(); std::isfinite(k1)) {
    k = k1;
    used = 1;
  }
  fitted_samples_ = used;
  if (std::isfinite(k)) estimate_ = std::clamp(k, config_.min_n_per_m, config_.max_n_per_m);
  restart();
  return estimate_;
}

}  // namespace hrcscan
