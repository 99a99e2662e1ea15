#include "core/control/variable_stiffness_admittance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hrcscan {
namespace {
constexpr double kUnlimited = std::numeric_limits<double>::infinity();
}  // namespace

VariableStiffnessAdmittance::VariableStiffnessAdmittance(const ForceGains& gains, const ForceControlConfig& config,
                                                         int reference_ticks, int extra_ticks,
                                                         const FtFilterConfig& filter)
    : gains_(gains),
      damping_(gains.damping_ns_per_m),
      config_(config),
      stiffness_(config.stiffness_estimation),
      dead_time_(reference_ticks, extra_ticks, filter) {
  schedule();
}

void VariableStiffnessAdmittance::schedule() noexcept {
  if (gains_.reference_stiffness_n_per_m > 0.0)
    damping_ = gains_.damping_ns_per_m * stiffness_.estimate() / gains_.reference_stiffness_n_per_m;
}

void VariableStiffnessAdmittance::reset() noexcept {
  stiffness_.reset();
  schedule();
  primed_ = false;
  integral_ = df_prev_ = end_prev_ = velocity_ = e_ = kv_ = correction_ = 0.0;
  dead_time_.restart(0.0);
  limited_ = in_contact_ = touched_ = false;
}

double VariableStiffnessAdmittance::step(double f_e, double dt, double contact_f_e, double contact_end_f_e) noexcept {
  const double f_d = config_.desired_force_n;
  // The guarded approach and the speed limits (departures from Eq. 37, see
  // ForceControlConfig): contact by the force along f_d, with hysteresis.
  const double f_contact = std::isnan(contact_f_e) ? f_e : contact_f_e;
  const double f_end = std::isnan(contact_end_f_e) ? f_contact : contact_end_f_e;
  const double along_f_d = pressing(f_contact), end_along_f_d = pressing(f_end);
  const bool was_in_contact = in_contact_;
  touched_ = touches(f_end);
  // The approach's force against the displacement commanded so far measures k_e (its end
  // only where it was reported: the mean is no end for the estimator's partial tick).
  if (!was_in_contact)
    stiffness_.approach_sample(along_f_d, e_,
                               std::isnan(contact_end_f_e) ? std::numeric_limits<double>::quiet_NaN() : end_along_f_d);
  in_contact_ = was_in_contact ? along_f_d > config_.contact_off_n : approach_ends(end_along_f_d);
  if (was_in_contact && !in_contact_) stiffness_.restart();
  // b follows the surface from the touch on (ForceGains::reference_stiffness_n_per_m).
  if (touched_) {
    stiffness_.touch();
    schedule();
  }
  // The force the targets in flight will add (dead_time_compensation.hpp): in contact, on
  // a stiffness measured at a touch; a touch (the brake drops the queue) or a change of
  // contact state leaves nothing in flight.
  if (in_contact_ != was_in_contact) dead_time_.restart(e_);
  correction_ =
      in_contact_ && was_in_contact && stiffness_.samples() > 0 ? dead_time_.step(e_, stiffness_.estimate(), dt) : 0.0;
  // Eq. (33): Δf = f_e − f_d, on the predicted force
  const double df = f_e + correction_ - f_d;
  const double ddf = primed_ ? (df - df_prev_) / dt : 0.0;
  // At the end of the guarded approach ∫Δf takes its rest value: k_i∫Δf = −f_d.
  if (touched_ && gains_.ki != 0.0) integral_ = -f_d / gains_.ki;
  const double pid = gains_.kp * df + gains_.ki * integral_ + gains_.kd * ddf;
  // Eq. (37): ẋ_c = ((k_p + 1)Δf + k_i∫Δf + k_dΔḟ + f_d) / b
  const double law = (df + pid + f_d) / damping_;
  double up = config_.max_approach_speed_m_s > 0.0 ? config_.max_approach_speed_m_s : kUnlimited;
  const double down = config_.max_retract_speed_m_s > 0.0 ? config_.max_retract_speed_m_s : kUnlimited;
  bool charge = true;
  if (!in_contact_ && up < kUnlimited) {
    velocity_ = config_.approach_speed_m_s(dt);  // out of contact: towards the surface
    charge = false;
  } else {
    // In contact no faster into the surface than a force rate the force stop can catch
    // within a tick: max_press_rate / k̂_e (ForceControlConfig::max_press_rate_n_per_s).
    if (up < kUnlimited && config_.max_press_rate_n_per_s > 0.0)
      up = std::min(up, config_.max_press_rate_n_per_s / stiffness_.estimate());
    velocity_ = std::clamp(law, -down, up);
    // Conditional integration: Δf > 0 drives ẋ_c up, so it is not integrated while
    // ẋ_c is held at the upper limit (nor Δf < 0 at the lower one).
    charge = !((law > up && df > 0.0) || (law < -down && df < 0.0));
  }
  limited_ = velocity_ != law;
  // Eq. (37): x_c(t) = x_c(t − 1) + ẋ_c Δt  (e = x_c − x_r, x_r fixed)
  e_ += velocity_ * dt;
  // Eq. (35): k_v = −(k_p Δf + k_i ∫Δf + k_d Δḟ) / e
  kv_ = std::abs(e_) > 1e-12 ? -pid / e_ : 0.0;
  if (charge) integral_ += df * dt;
  if (config_.integral_limit_ns > 0.0)
    integral_ = std::clamp(integral_, -config_.integral_limit_ns, config_.integral_limit_ns);
  df_prev_ = df;
  end_prev_ = end_along_f_d;
  coast_ticks_ = dt > 0.0 ? config_.brake_coast_s / dt : 0.0;
  primed_ = true;
  return velocity_;
}

}  // namespace hrcscan
