#pragma once
// An online estimate of the surface stiffness k_e along the tool axis (not in
// the paper): a scalar recursive least squares with forgetting on the tick
// increments  Δf = k_e·Δs,  f the compensated force along f_d (pressing
// positive, N), s the measured tool position along its own Z (m). Increments
// take out the unknown surface position; the measured pose (not the command)
// takes out the robot's command latency. Ticks with |Δs| below min_step_m
// carry no information and are skipped. The estimate is held to [min, max].
//
// Real-time safe: no allocation, no exceptions.

#include "core/control/controller_config.hpp"

namespace hrcscan {

class StiffnessEstimator {
 public:
  explicit StiffnessEstimator(const StiffnessEstimationConfig& config) noexcept;

  /// One tick. `in_contact`: the samples count only in contact (in free space Δf
  /// is 0 whatever Δs). Returns the estimate (N/m).
  double update(double pressing_n, double s_m, bool in_contact) noexcept;
  double estimate() const noexcept { return estimate_; }
  /// Accepted samples since the start (or the last reset).
  long samples() const noexcept { return samples_; }
  void reset() noexcept;

 private:
  StiffnessEstimationConfig config_;
  bool primed_ = false;
  double f_prev_ = 0.0, s_prev_ = 0.0;
  double theta_mm_ = 0.0;  ///< the estimate in N/mm (well-scaled RLS)
  double p_ = 0.0;         ///< its covariance
  double estimate_ = 0.0;
  long samples_ = 0;
};

}  // namespace hrcscan
