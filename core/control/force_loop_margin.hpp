#pragma once
// The stability margins of the linearised contact-force loop along tool Z (issue 22, item 5):
// the law of Eqs. (32)–(37) exactly as VariableStiffnessAdmittance runs it at the control
// period T, the robot's TT command path, and a contact spring k + damper c. Offline
// analysis (allocates, may throw): never called from a step().
//
// Why discrete time. The controller is a sampled law (left Riemann ∫Δf, backward-difference
// Δḟ, x_c(t) = x_c(t−1) + ẋ_c·T, the F/T filter stepped once a tick) and the plant between
// two ticks is known exactly: TT plays target k linearly over the period before
// due_k = t_k + L (sim/tt_playback.cpp, DESIGN "Robot timing"), and the tick's reading is
// the mean of the F/T records taken during the tick. So the force a tick reads is a finite
// combination of past targets, P(z) = Σ_m w_m z^−m, for any latency L (a whole number of
// ticks or not) — no Padé or continuous approximation of the delay, and the Nyquist
// frequency (25 Hz at 20 ms), where a derivative term or the contact damping loses its
// margin, is modelled as the controller sees it. The loop
//     L(z) = C(z)·F(z)·[P(z) + k̂·(z^−D_ref − z^−D)]
// (C the law from Δf to x_c, F the F/T filter, the bracket's second term the dead-time
// compensation when it is on) is a ratio of polynomials in z^−1; the closed loop is stable
// iff every root of den + num lies inside the unit circle (checked on the roots, not only on
// the frequency response).
//
// What is not modelled: the speed limits and the guarded approach (a linearisation in
// contact), the arm's own servo lag behind the TT set-point, the monitor pose (it does not
// enter the Z loop with target_base previous_target; current_pose is refused), jitter
// beyond its mean (command latency = lookahead + jitter/2), and a stiffness estimate other
// than the true stiffness (b's schedule and the dead-time compensation use k̂ = k).

#include <complex>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "core/control/controller_config.hpp"
#include "core/control/parameters.hpp"

namespace hrcscan {

/// An open loop L(z) = num(z^−1)/den(z^−1) at sample period `period_s`, negative feedback
/// (the closed loop's characteristic polynomial is den + num). Coefficients of z^0, z^−1, …
struct DiscreteLoop {
  std::vector<double> num;
  std::vector<double> den;
  double period_s = 0.02;

  /// L(e^{jωT}) at ω = 2π·`hz`.
  std::complex<double> at_hz(double hz) const;
};

/// The margins of a loop, read on its frequency response and checked on the closed loop's roots.
struct LoopMargins {
  /// The factor the loop gain may be multiplied by before the closed loop turns unstable
  /// (∞: by none). When the loop is unstable as it is: the factor (< 1) it must be
  /// multiplied by to turn stable (0: no smaller gain is stable).
  double gain_margin = std::numeric_limits<double>::quiet_NaN();
  double phase_crossover_hz = std::numeric_limits<double>::quiet_NaN();  ///< where it is read (NaN: no crossing)
  /// A stable loop that turns unstable when its gain is *reduced* (conditionally stable: the
  /// phase below −180° at low frequency, e.g. an integral zero above the filter's pole): the
  /// factor (< 1) where it does; 0 when every smaller gain is stable.
  double lower_gain_margin = 0.0;
  /// 180° + arg L at the gain crossover |L| = 1 (the smallest over the crossovers; NaN: none).
  double phase_margin_deg = std::numeric_limits<double>::quiet_NaN();
  double gain_crossover_hz = std::numeric_limits<double>::quiet_NaN();
  bool stable = false;           ///< every closed-loop pole inside the unit circle
  double spectral_radius = 0.0;  ///< the largest |pole| of the closed loop
  /// The frequency of that pole, arg z / (2πT) (Hz; 0 for a real pole): what an unstable loop
  /// rings at, the slowest-decaying mode of a stable one.
  double dominant_pole_hz = 0.0;
  /// The delay margin (s): the extra pure delay at the gain crossover that costs the phase
  /// margin, PM / ω_gc (NaN without a crossover; continuous-time reading of a discrete loop).
  double delay_margin_s = std::numeric_limits<double>::quiet_NaN();
};

/// Margins of any discrete loop (sweep of ω over (0, π/T], crossings refined by bisection,
/// each candidate gain confirmed on the closed loop's roots). Throws std::invalid_argument
/// on an empty or non-finite loop, or den(0) + num(0) = 0.
LoopMargins loop_margins(const DiscreteLoop& loop);
/// The spectral radius of the closed loop den + g·num (the largest |root|).
double closed_loop_spectral_radius(const DiscreteLoop& loop, double g = 1.0);

/// The linearised force loop in contact, in the values the controller runs with (after the
/// latency schedule and b's stiffness schedule: see force_loop_model()).
struct ForceLoopModel {
  double period_s = 0.02;  ///< T, the control period (s)
  double kp = 0.08, ki = 0.1, kd = 0.3;
  double damping_ns_per_m = 100.0;  ///< b of Eq. (37), as run (N·s/m)
  FtFilterConfig filter;            ///< the F/T filter Δf is taken through
  /// Dead-time compensation (dead_time_compensation.hpp): D_ref, D − D_ref (0: off), k̂ (N/m).
  int reference_ticks = 1;
  int extra_ticks = 0;
  double compensation_stiffness_n_per_m = 0.0;
  /// The delay from a target leaving the controller to the arm reaching it (s; TT lookahead
  /// + half the jitter). The arm plays each target linearly over the period before it is due.
  double command_latency_s = 0.1;
  double ft_period_s = 0.001;                 ///< F/T record period: the tick's reading is their mean
  double contact_stiffness_n_per_m = 1000.0;  ///< k
  double contact_damping_ns_per_m = 0.0;      ///< c: the contact force is k·x + c·ẋ
  /// The load below the sensor (kg): the reading carries its −m·a (0: none, or compensated).
  double load_mass_kg = 0.0;
};

/// L(z) of the model: law, filter, the tick's reading of the TT-played targets (and the
/// dead-time compensation). Throws std::invalid_argument on a model out of its domain
/// (non-positive period, b, stiffness or latency, negative damping or mass).
DiscreteLoop force_loop(const ForceLoopModel& model);
/// The weights w_m of P(z) = Σ_m w_m z^−m: the force (N, pressing positive) the tick reads per
/// metre of target x_c(k − m). w_0 = 0: a tick never reads its own target.
std::vector<double> reading_weights(const ForceLoopModel& model);

/// The loop HybridController runs for `gains` with `config` (its latency schedule, dead-time
/// plan, F/T filter and period) behind `command_latency_s`, on a contact k, c, the
/// stiffness estimate k̂ = k. Throws std::invalid_argument for target_base current_pose
/// (the measured pose then closes a second loop, not modelled).
ForceLoopModel force_loop_model(const ForceGains& gains, const ControllerConfig& config, double command_latency_s,
                                double ft_period_s, double contact_stiffness_n_per_m, double contact_damping_ns_per_m,
                                double load_mass_kg);

/// The smallest gain margin over a stiffness range and a few contact dampings.
struct WorstMargin {
  LoopMargins margins;             ///< at the worst point
  double stiffness_n_per_m = 0.0;  ///< where
  double contact_damping_ns_per_m = 0.0;
  double min_phase_margin_deg = std::numeric_limits<double>::quiet_NaN();  ///< over all points
  int points = 0;                                                          ///< conditions evaluated
};
/// Evaluates force_loop_model() at `samples` stiffnesses log-spaced over [k_min, k_max]
/// (both ends included) × each of `contact_dampings`, behind `command_latency_s`.
WorstMargin worst_force_loop_margin(const ForceGains& gains, const ControllerConfig& config, double command_latency_s,
                                    double ft_period_s, const ValidatedRange& stiffness_n_per_m,
                                    std::span<const double> contact_dampings, double load_mass_kg, int samples = 17);

/// One line for a gains file's header or a preflight note: the worst gain margin (and the
/// phase margin, the point, the oscillation frequency) of `gains` behind `command_latency_s`
/// over `stiffness_n_per_m` × `contact_dampings`, with the model's caveat. E.g.
/// "gain margin 1.62 (phase margin 24°) behind 0.12 s over 300-3000 N/m, contact damping 0 and
///  40 N·s/m: the worst at 300 N/m, 0 N·s/m (the loop rings at 6.1 Hz beyond it)".
std::string force_loop_margin_text(const ForceGains& gains, const ControllerConfig& config, double command_latency_s,
                                   double ft_period_s, const ValidatedRange& stiffness_n_per_m,
                                   std::span<const double> contact_dampings, WorstMargin* worst = nullptr);

}  // namespace hrcscan
