#include "core/control/ft_filter.hpp"

#include <cmath>

namespace hrcscan {

FtFilter::FtFilter(const FtFilterConfig& config) : config_(config) {
  window_.assign(static_cast<std::size_t>(config.window > 0 ? config.window : 1), Vec6::Zero());
}

void FtFilter::reset() noexcept {
  primed_ = false;
  state_.setZero();
  window_sum_.setZero();
  window_count_ = 0;
  window_next_ = 0;
}

Wrench FtFilter::step(const Wrench& sample, double dt) noexcept {
  Vec6 x;
  x << sample.force, sample.torque;
  switch (config_.type) {
    case FtFilterType::kNone:
      state_ = x;
      break;
    case FtFilterType::kLowPass: {
      if (!primed_) {
        state_ = x;
        break;
      }
      // y_k = y_{k-1} + α (x_k − y_{k-1}),  α = dt / (τ + dt),  τ = 1 / (2π f_c)
      if (dt != alpha_dt_) {  // recomputed only when the period changes
        const double tau = 1.0 / (2.0 * M_PI * config_.cutoff_hz);
        alpha_ = dt / (tau + dt);
        alpha_dt_ = dt;
      }
      state_ += alpha_ * (x - state_);
      break;
    }
    case FtFilterType::kMovingMean: {
      const int n = static_cast<int>(window_.size());
      if (window_count_ == n)
        window_sum_ -= window_[static_cast<std::size_t>(window_next_)];
      else
        ++window_count_;
      window_[static_cast<std::size_t>(window_next_)] = x;
      window_sum_ += x;
      window_next_ = (window_next_ + 1) % n;
      state_ = window_sum_ / window_count_;
      break;
    }
  }
  primed_ = true;
  Wrench out;
  out.force = state_.head<3>();
  out.torque = state_.tail<3>();
  return out;
}

}  // namespace hrcscan
