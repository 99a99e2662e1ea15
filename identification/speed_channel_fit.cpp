#include "identification/speed_channel_fit.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/robot/speed_channel.hpp"

namespace hrcscan::identification {

std::vector<double> speed_model_positions(const SpeedSteps& steps, double delay_s, double acc_m_s2, double x0,
                                          const std::vector<double>& at) {
  std::vector<double> x(at.size(), x0);
  if (at.empty()) return x;
  SpeedChannel ch(SpeedChannelLimits{delay_s, acc_m_s2, 1e300});
  const double t0 = std::min(at.front(), steps.sent_s.empty() ? at.front() : steps.sent_s.front());
  ch.reset(t0);
  std::size_t k = 0;
  double pos = 0.0, pos_at0 = 0.0;
  Vec3 dp, dth;
  for (std::size_t i = 0; i < at.size(); ++i) {
    // Commands sent by this sample go in first (each advance stops at its send time).
    while (k < steps.sent_s.size() && steps.sent_s[k] <= at[i]) {
      ch.advance(std::max(steps.sent_s[k], ch.time_s()), dp, dth);
      pos += dp.x();
      Twist v = Twist::Zero();
      v[0] = steps.v_m_s[k];
      ch.command(steps.sent_s[k], v, steps.acc_m_s2, 1e300, steps.hold_s);
      ++k;
    }
    ch.advance(std::max(at[i], ch.time_s()), dp, dth);
    pos += dp.x();
    if (i == 0) pos_at0 = pos;
    x[i] = x0 + pos - pos_at0;
  }
  return x;
}

namespace {

double cost(const SpeedSteps& steps, const PositionSeries& m, double d, double a) {
  const std::vector<double> x = speed_model_positions(steps, d, a, m.x_m.front(), m.t_s);
  double s = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) s += (x[i] - m.x_m[i]) * (x[i] - m.x_m[i]);
  return s;
}

/// Golden-section minimum of f over [lo, hi].
template <typename F>
double golden(F f, double lo, double hi, double tol) {
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double a = lo, b = hi, c = b - g * (b - a), d = a + g * (b - a);
  double fc = f(c), fd = f(d);
  while (b - a > tol) {
    if (fc < fd) {
      b = d, d = c, fd = fc;
      c = b - g * (b - a), fc = f(c);
    } else {
      a = c, c = d, fc = fd;
      d = a + g * (b - a), fd = f(d);
    }
  }
  return 0.5 * (a + b);
}

}  // namespace

SpeedFit fit_speed_channel(const SpeedSteps& steps, const PositionSeries& m, const SpeedFitOptions& o) {
  if (steps.sent_s.empty() || steps.sent_s.size() != steps.v_m_s.size())
    throw std::invalid_argument("fit_speed_channel: commands empty or sizes differ");
  if (m.t_s.size() < 10 || m.t_s.size() != m.x_m.size())
    throw std::invalid_argument("fit_speed_channel: fewer than 10 measured samples or sizes differ");
  if (!(steps.acc_m_s2 > o.min_acc_m_s2)) throw std::invalid_argument("fit_speed_channel: acc must exceed min_acc");
  const double la = std::log(o.min_acc_m_s2), lb = std::log(steps.acc_m_s2);
  // For a delay, the best acceleration (golden section on log a).
  const auto best_acc = [&](double d) {
    return std::exp(golden([&](double l) { return cost(steps, m, d, std::exp(l)); }, la, lb, 1e-4));
  };
  // Coarse grid over d, each with its best a; then d and a refined in turn.
  double best_d = o.min_delay_s, best_a = steps.acc_m_s2, best = 1e300;
  for (double d = o.min_delay_s; d <= o.max_delay_s + 1e-12; d += std::max(o.delay_grid_s * 5.0, 1e-4)) {
    const double a = best_acc(d);
    const double c = cost(steps, m, d, a);
    if (c < best) best = c, best_d = d, best_a = a;
  }
  for (int round = 0; round < 3; ++round) {
    const double span = 5.0 * o.delay_grid_s;
    best_d = golden([&](double d) { return cost(steps, m, d, best_a); }, std::max(o.min_delay_s, best_d - span),
                    std::min(o.max_delay_s, best_d + span), 1e-6);
    best_a = best_acc(best_d);
  }
  SpeedFit fit;
  fit.delay_s = best_d;
  fit.acc_m_s2 = best_a;
  fit.acc_at_command = best_a >= 0.98 * steps.acc_m_s2;
  fit.samples = m.t_s.size();
  fit.residual_rms_m = std::sqrt(cost(steps, m, best_d, best_a) / static_cast<double>(fit.samples));
  return fit;
}

}  // namespace hrcscan::identification
