// The speed steps: the TCP at rest, then +v along one RB axis for hold_s, at rest, −v, at rest
// (repeated), each tick a target one period further at the step's speed, which EliteRobot's
// speed channel turns into moveBySpeedl with exactly that speed; then the fit's rule.

#include "identification/speed_collection.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "identification/latency_collection.hpp"

namespace hrcscan::identification {

std::vector<double> plan_speed_steps(const SpeedStepOptions& o) {
  const auto ticks = [&](double s) { return std::max(1, static_cast<int>(std::ceil(s / o.period_s - 1e-9))); };
  std::vector<double> plan_v;
  for (int i = 0; i < ticks(o.settle_s); ++i) plan_v.push_back(0.0);
  for (int r = 0; r < o.repeats; ++r) {
    for (const double v : {o.speed_m_s, 0.0, -o.speed_m_s, 0.0})
      for (int i = 0; i < ticks(o.hold_s); ++i) plan_v.push_back(v);
  }
  return plan_v;
}

SpeedRecording collect_speed_steps(RobotInterface& r, Clock& clock, const std::vector<double>& plan_v,
                                   const SpeedStepOptions& o, double command_acc_m_s2, double command_t_s) {
  const double T = o.period_s;
  SpeedRecording rec;
  rec.steps.acc_m_s2 = command_acc_m_s2;
  rec.steps.hold_s = command_t_s;
  RobotState s;
  double last_stamp = -1.0;
  const auto poll = [&] {
    if (!read_new_sample(r, s, last_stamp)) return;
    rec.measured.t_s.push_back(s.stamp_s);
    rec.measured.x_m.push_back(s.tcp_RB.p[o.axis]);
  };
  poll();
  Pose target = s.tcp_RB;
  const double t0 = clock.now() + T;
  for (std::size_t k = 0; k < plan_v.size(); ++k) {
    poll_until(clock, t0 + static_cast<double>(k) * T, poll);
    target.p[o.axis] += plan_v[k] * T;
    if (!r.send_target(target)) throw std::runtime_error("robot: " + r.last_error());
    rec.steps.sent_s.push_back(clock.now());
    rec.steps.v_m_s.push_back(plan_v[k]);
  }
  // At rest at the end: the last command's t and then some.
  const double end = clock.now() + command_t_s + 0.3;
  while (clock.now() < end) {
    poll();
    clock.sleep_until(clock.now() + 0.001);
  }
  return rec;
}

void accept_speed_fit(const SpeedFit& fit, const SpeedStepOptions& o) {
  if (fit.samples < 50)
    throw std::runtime_error("only " + std::to_string(fit.samples) + " monitor samples: nothing written");
  // The steps move the arm by speed × hold: a model that misses by a fifth of that explains nothing.
  if (fit.residual_rms_m > 0.2 * o.speed_m_s * o.hold_s)
    throw std::runtime_error("the speed-channel model does not explain the motion (residual " +
                             std::to_string(fit.residual_rms_m * 1e3) + " mm RMS): nothing written");
}

RobotTiming speed_timing(const SpeedFit& fit, double arot_rad_s2, double command_t_s, double lookahead_s) {
  RobotTiming timing;
  timing.command_channel = CommandChannel::kSpeed;
  timing.speed_delay_s = fit.delay_s;
  timing.speed_acc_m_s2 = fit.acc_m_s2;
  timing.speed_arot_rad_s2 = arot_rad_s2;
  timing.speed_t_s = command_t_s;
  timing.lookahead_s = lookahead_s;
  return timing;
}

}  // namespace hrcscan::identification
