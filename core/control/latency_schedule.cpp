#include "core/control/latency_schedule.hpp"

#include <algorithm>
#include <cmath>

namespace hrcscan {
namespace {

// α = (L + T)/(L_ref + T); 1 when either latency is unknown (not positive).
double time_scale(double reference_latency_s, double command_latency_s, double period_s) noexcept {
  if (!(reference_latency_s > 0.0) || !(command_latency_s > 0.0)) return 1.0;
  return (command_latency_s + period_s) / (reference_latency_s + period_s);
}

}  // namespace

ForceGains latency_set(const ForceGains& gains, double command_latency_s) noexcept {
  // A tolerance of 1 µs: a latency written as 0.06 meets the set tuned at 0.06.
  constexpr double kTolerance = 1e-6;
  ForceGains chosen{static_cast<const GainSet&>(gains)};
  const int n = std::min(gains.by_latency_count, ForceGains::kMaxLatencySets);
  if (!(command_latency_s > 0.0) || command_latency_s <= gains.reference_latency_s + kTolerance) return chosen;
  // The first set tuned for at least the robot's latency, else the last (then slowed).
  for (int i = 0; i < n; ++i) {
    const GainSet& set = gains.by_latency[static_cast<std::size_t>(i)];
    static_cast<GainSet&>(chosen) = set;
    if (set.reference_latency_s >= command_latency_s - kTolerance) break;
  }
  return chosen;
}

double latency_scale(const ForceGains& gains, double command_latency_s, double period_s) noexcept {
  return time_scale(gains.reference_latency_s, command_latency_s, period_s);
}

ForceLatencyPlan force_latency_plan(const ForceGains& schedule, const ForceControlConfig& force,
                                    double command_latency_s, double period_s) noexcept {
  const ForceGains gains = latency_set(schedule, command_latency_s);
  ForceLatencyPlan plan;
  plan.gains_latency_s = command_latency_s;
  const double reference =
      gains.reference_latency_s > 0.0 ? gains.reference_latency_s : force.compensate_latency_beyond_s;
  if (!(force.compensate_latency_beyond_s > 0.0) || !(period_s > 0.0) || !(command_latency_s > reference)) return plan;
  plan.reference_ticks = static_cast<int>(std::lround(reference / period_s)) + 1;
  plan.extra_ticks = static_cast<int>(std::lround((command_latency_s - reference) / period_s));
  if (plan.extra_ticks > 0) plan.gains_latency_s = reference;
  return plan;
}

ForceGains gains_for_latency(const ForceGains& gains, double command_latency_s, double period_s) noexcept {
  ForceGains g = latency_set(gains, command_latency_s);
  const double alpha = latency_scale(g, command_latency_s, period_s);
  g.damping_ns_per_m *= alpha;
  g.ki /= alpha;
  g.kd *= alpha;
  return g;
}

double orientation_latency_scale(const OrientationConfig& config, double command_latency_s, double period_s) noexcept {
  const double alpha = time_scale(config.reference_latency_s, command_latency_s, period_s);
  return alpha > 1.0 ? alpha : 1.0;
}

OrientationConfig orientation_for_latency(const OrientationConfig& config, double command_latency_s,
                                          double period_s) noexcept {
  const double alpha = orientation_latency_scale(config, command_latency_s, period_s);
  OrientationConfig c = config;
  c.gain /= alpha;
  c.max_step_rad /= alpha;
  return c;
}

}  // namespace hrcscan
