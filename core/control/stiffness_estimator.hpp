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
// A touch with fewer than two fitted samples (over contact_on_n, or braked ahead
// of it, within one tick of fit_from_n) is resolved from its last two tick means
// m0 < m1 when m0 > touch_tick_from_n: with f = k_e·max(0, x − x_s) and x rising
// by D = v·T per tick, a tick partly in contact (depth u at its end, u <= D) has
// the mean k_e·u²/(2D) and the next, wholly in contact, k_e·(u + D/2); their ratio
// r = m0/m1 <= 1/3 gives u = D·(r + √(r² + r)) and k_e = m1/(u + D/2), and above
// 1/3 both ticks were in contact and k_e = (m1 − m0)/D (the two agree at 1/3).
// Contact damping c adds c·v to a contact tick (c·v·u/D to the partial one): the
// estimate then errs high, towards the stiff and stable end (+10 % at 5000 N/m,
// 40 N·s/m, 20 mm/s). A touch braked in its first partial tick (m0 at or below
// touch_tick_from_n) is resolved from that tick alone when its force at the end,
// F = k_e·u, is known besides its mean m = k_e·u²/(2D): k_e = F²/(2·m·D), exact for
// a partial tick and high for a whole one ((u + D)²/(2u + D) >= D) or a noisy F.
// Otherwise a touch too stiff to resolve reads as max_n_per_m;
// before any touch (a scan that starts in contact) the estimate is
// initial_n_per_m. Both are the stiff, slow and stable end of the schedule. The
// estimate is held to [min, max] and kept while in contact: in contact the
// operator's motion over a curved surface moves the tool along its axis with no
// change of force, so force against motion there is not the spring.
//
// Real-time safe: no allocation, no exceptions.

#include <limits>

#include "core/control/controller_config.hpp"

namespace hrcscan {

class StiffnessEstimator {
 public:
  explicit StiffnessEstimator(const StiffnessEstimationConfig& config) noexcept;

  /// One tick of the guarded approach: the (unfiltered) force along f_d (N,
  /// pressing positive; the tick's mean, and at its end: NaN when not known) and the
  /// commanded displacement along tool Z (m).
  void approach_sample(double pressing_n, double commanded_m,
                       double end_pressing_n = std::numeric_limits<double>::quiet_NaN()) noexcept;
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
  // The last two approach samples, fitted or not (force along f_d N, commanded m).
  double last_p_ = 0.0, last_x_ = 0.0, earlier_p_ = 0.0, earlier_x_ = 0.0;
  double last_end_p_ = 0.0;  ///< the last sample's force at its end (NaN: not known)
  int raw_n_ = 0;
  /// k_e from the last two tick means, or from the last tick's mean and end (NaN: not
  /// resolvable), see above.
  double two_tick_estimate() const noexcept;
  double partial_tick_estimate() const noexcept;
  int fitted_samples_ = 0;
  double estimate_ = 0.0;
};

}  // namespace hrcscan
