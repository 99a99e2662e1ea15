#pragma once
// The surface stiffness k_e along the tool axis, measured on the guarded
// approach (not in the paper). Out of contact the tool moves towards the surface
// at a constant commanded speed, so from the first touch until the approach ends
// the force along f_d rises as  f = k_e·x_c + c  in the commanded displacement x_c
// (c takes in the unknown surface position, the contact damping's c·v and the
// robot's command latency: a constant delay of a constant-speed ramp shifts the
// line but does not change its slope). A least squares fit of that line,
// recursive with forgetting λ per sample (the later samples, nearest the force
// the scan will hold, weigh most on a surface that stiffens as it is pressed), is
// the estimate from the touch on. Only samples above `fit_from_n` enter: the
// first tick of a touch is part free space (its mean lies below the line).
//
// A touch too stiff to resolve (fewer than two samples before the approach
// ended: over contact_on_n within one tick of fit_from_n) reads as max_n_per_m;
// before any touch (a scan that starts in contact) the estimate is
// initial_n_per_m. Both are the stiff, slow and stable end of the schedule. The
// estimate is held to [min, max] and kept while in contact: in contact the
// operator's motion over a curved surface moves the tool along its axis with no
// change of force, so force against motion there is not the spring.
//
// Real-time safe: no allocation, no exceptions.

#include "core/control/controller_config.hpp"

namespace hrcscan {

class StiffnessEstimator {
 public:
  explicit StiffnessEstimator(const StiffnessEstimationConfig& config) noexcept;

  /// One tick of the guarded approach: the (unfiltered) force along f_d (N,
  /// pressing positive) and the commanded displacement along tool Z (m).
  void approach_sample(double pressing_n, double commanded_m) noexcept;
  /// The approach has ended (first touch): fits the samples since the last
  /// restart, returns the estimate (N/m) and starts the next fit afresh.
  double touch() noexcept;
  /// Drops the samples gathered so far (contact lost: the next approach measures anew).
  void restart() noexcept;

  double estimate() const noexcept { return estimate_; }
  /// Samples in the last fit (0: the estimate is not a measurement).
  int samples() const noexcept { return fitted_samples_; }
  void reset() noexcept;

 private:
  StiffnessEstimationConfig config_;
  // Exponentially weighted sums of the fit; x relative to the first sample (m).
  double w_ = 0.0, sx_ = 0.0, sy_ = 0.0, sxx_ = 0.0, sxy_ = 0.0;
  double x0_ = 0.0;
  int n_ = 0;
  int fitted_samples_ = 0;
  double estimate_ = 0.0;
};

}  // namespace hrcscan
