#pragma once
// The force gains for the robot's command latency (not in the paper). Behind a
// delay the admittance loop of Eq. (37) — an integrator k_e(k_p + 1)/b with the
// PI zero k_i/(k_p + 1) — keeps its phase margin when it is slowed in proportion
// to the delay it sees: with α = (L + T)/(L_ref + T), L the command latency, T one
// control period (the controller's own sample delay),
//   b' = α·b,   k_i' = k_i/α,   k_d' = α·k_d,   k_p' = k_p,
// which is Eq. (37)'s loop with time scaled by α (L'(s) = L(α s)): the gains tuned
// at L_ref behave at L as they did at L_ref, α times slower. Gains without a
// reference latency are returned as they are.
// The orientation loop (Eqs. 42–48 with a gain per tick) is slowed the same way:
// gain' = gain/α, θ_thresh' = θ_thresh/α, α against OrientationConfig::reference_latency_s
// — only slowed, never sped up (its gain is also bounded by the probe's inertia in
// the reading, which does not shrink with the latency).

#include "core/control/controller_config.hpp"
#include "core/control/parameters.hpp"

namespace hrcscan {

/// How the force loop meets the robot's latency: the part beyond the reference latency
/// compensated (dead_time_compensation.hpp), the rest through the gains' schedule.
struct ForceLatencyPlan {
  double gains_latency_s = 0.0;  ///< the latency the gains are scheduled for (the loop's own)
  int reference_ticks = 1;       ///< D_ref = round(L_ref / T) + 1
  int extra_ticks = 0;           ///< D − D_ref = round((L − L_ref) / T); 0: nothing compensated
};
/// Planned on latency_set(gains, command_latency_s). The reference latency is the gains' own (ForceGains::reference_latency_s) when they name
/// one, else ForceControlConfig::compensate_latency_beyond_s; compensation off (that key 0),
/// an unknown latency (0) or one at or below the reference: nothing compensated.
ForceLatencyPlan force_latency_plan(const ForceGains& gains, const ForceControlConfig& force, double command_latency_s,
                                    double period_s) noexcept;

/// The set of `gains` a robot with this command latency runs: of the first set and its
/// by_latency sets, the one with the smallest reference latency at or above the robot's — a
/// set tuned for a longer latency, sped up by α < 1 to the robot's, keeps the margin it was
/// tuned with, where one slowed from a shorter latency rings on a stiff surface (measured:
/// README, "Robust tuning"); above the last set's latency, the last (slowed). The first set
/// when the latency is unknown (0). The result has no by_latency sets.
ForceGains latency_set(const ForceGains& gains, double command_latency_s) noexcept;

/// α of the header for `gains`' own reference latency (not the set latency_set() picks);
/// 1 when the gains name no reference latency.
double latency_scale(const ForceGains& gains, double command_latency_s, double period_s) noexcept;

/// The gains for a robot whose command latency is `command_latency_s`: latency_set(), then
/// scaled by its α.
ForceGains gains_for_latency(const ForceGains& gains, double command_latency_s, double period_s) noexcept;

/// α for the orientation loop: max(1, (L + T)/(L_ref + T)); 1 without a reference or latency.
double orientation_latency_scale(const OrientationConfig& config, double command_latency_s, double period_s) noexcept;

/// The orientation loop for a robot whose command latency is `command_latency_s`.
OrientationConfig orientation_for_latency(const OrientationConfig& config, double command_latency_s,
                                          double period_s) noexcept;

}  // namespace hrcscan
