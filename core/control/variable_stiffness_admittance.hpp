#pragma once
// The variable-stiffness admittance of Sec. 4, Eqs. (32)–(37), along tool Z:
// a PID on the force error Δf = f_e − f_d sets the stiffness k_v online, and
// the commanded velocity follows Eq. (37) (ERRATA):
//   ẋ_c = ((k_p + 1)·Δf + k_i·∫Δf dt + k_d·Δḟ + f_d) / b,   x_c(t) = x_c(t−1) + ẋ_c·Δt.
// Positive ẋ_c moves along +Z of RE, into the surface. Departure (ForceControlConfig):
// out of contact the tool approaches at max_approach_speed (no faster than the touch's bound,
// ForceControlConfig::approach_speed_m_s) with ∫Δf frozen; in
// contact ẋ_c is limited to [−max_retract_speed, +min(max_approach_speed,
// max_press_rate / k̂_e)] with conditional integration while limited; and, with the
// dead-time compensation on (ForceControlConfig::compensate_latency_beyond_s), Δf is taken
// on the force the targets already in flight will give (dead_time_compensation.hpp).

#include <limits>

#include "core/control/controller_config.hpp"
#include "core/control/dead_time_compensation.hpp"
#include "core/control/parameters.hpp"
#include "core/control/stiffness_estimator.hpp"

namespace hrcscan {

class VariableStiffnessAdmittance {
 public:
  /// `reference_ticks`, `extra_ticks`, `filter`: the dead-time compensation in contact
  /// (DeadTimeCompensator; extra_ticks 0: none, the paper's law).
  VariableStiffnessAdmittance(const ForceGains& gains, const ForceControlConfig& config, int reference_ticks = 1,
                              int extra_ticks = 0, const FtFilterConfig& filter = FtFilterConfig{});

  /// One step with the measured force f_e (N, along tool Z). Returns ẋ_c (m/s).
  /// ∫Δf is the left Riemann sum up to this tick (so at t = 0 the integral is 0),
  /// Δḟ the backward difference (0 on the first step).
  /// `contact_f_e` (N, along tool Z; NaN: f_e) is the force the guarded approach
  /// detects contact on — the unfiltered one, so the filter's lag does not add to
  /// the command latency at first touch — and `contact_end_f_e` (NaN: contact_f_e) the
  /// same at the end of the tick (its extreme record along f_d), on which the approach
  /// ends (ForceControlConfig::contact_on_n, touch_force_limit_n).
  double step(double f_e, double dt, double contact_f_e = std::numeric_limits<double>::quiet_NaN(),
              double contact_end_f_e = std::numeric_limits<double>::quiet_NaN()) noexcept;
  /// Whether the last step entered contact from the guarded approach (first touch).
  bool touched() const noexcept { return touched_; }
  /// Whether a step now with `contact_end_f_e` (N, along tool Z: the force at the end of
  /// the tick, see step) would be a touch: the controller asks before filtering
  /// (ForceControlConfig::reseed_filter_at_touch).
  bool touches(double contact_end_f_e) const noexcept {
    return !in_contact_ && approach_ends(pressing(contact_end_f_e)) && config_.max_approach_speed_m_s > 0.0;
  }

  double velocity() const noexcept { return velocity_; }
  /// Whether the last ẋ_c was held at a speed limit.
  bool limited() const noexcept { return limited_; }
  /// Whether the force along f_d says contact (the guarded approach is over).
  bool in_contact() const noexcept { return in_contact_; }
  /// e = x_c − x_r: the displacement commanded since the start (m).
  double displacement() const noexcept { return e_; }
  double integral() const noexcept { return integral_; }
  double force_error() const noexcept { return df_prev_; }
  /// The dead-time compensation's correction of the last step (N along tool Z; 0 when off).
  double latency_correction() const noexcept { return correction_; }
  /// Eq. (35): k_v = −(k_p Δf + k_i ∫Δf + k_d Δḟ) / e (0 while e = 0).
  double stiffness() const noexcept { return kv_; }
  double desired_force() const noexcept { return config_.desired_force_n; }

  /// The b in use (N·s/m): b·k̂_e/reference when the gains name a reference
  /// stiffness — k̂_e measured on the last guarded approach (StiffnessEstimator)
  /// and applied from its touch on, the loop gain k_e·(k_p + 1)/b thus the
  /// reference's on every surface — else the gains' b.
  double damping() const noexcept { return damping_; }
  /// The surface stiffness measured on the last approach (N/m).
  double stiffness_estimate() const noexcept { return stiffness_.estimate(); }

  void reset() noexcept;

 private:
  /// The force along f_d (N): positive pressing whatever f_d's sign.
  double pressing(double f) const noexcept { return config_.desired_force_n < 0.0 ? -f : f; }
  /// Out of contact: whether the force along f_d at this tick's end ends the approach,
  /// itself or with the next tick's rise (ForceControlConfig::touch_force_limit_n).
  bool approach_ends(double end_along_f_d) const noexcept {
    if (end_along_f_d > config_.contact_on_n) return true;
    return config_.touch_force_limit_n > 0.0 && primed_ && end_along_f_d > config_.contact_off_n &&
           end_along_f_d + (1.0 + coast_ticks_) * (end_along_f_d - end_prev_) > config_.touch_force_limit_n;
  }
  void schedule() noexcept;

  ForceGains gains_;
  double damping_;
  ForceControlConfig config_;
  StiffnessEstimator stiffness_;
  DeadTimeCompensator dead_time_;
  double correction_ = 0.0;
  bool primed_ = false;
  double integral_ = 0.0;
  double df_prev_ = 0.0;
  double end_prev_ = 0.0;     ///< the last step's end-of-tick contact force along f_d (N)
  double coast_ticks_ = 0.0;  ///< ForceControlConfig::brake_coast_s in ticks of the last step
  double velocity_ = 0.0;
  double e_ = 0.0;
  double kv_ = 0.0;
  bool limited_ = false;
  bool in_contact_ = false;
  bool touched_ = false;
};

}  // namespace hrcscan
