#include "identification/latency_collection.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <stdexcept>
#include <string>

namespace hrcscan::identification {
namespace {

/// The p-quantile (0–1) of `v` (copied).
double quantile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  const auto k = static_cast<long>(std::floor(p * static_cast<double>(v.size() - 1)));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[static_cast<std::size_t>(k)];
}

/// Median spacing of increasing stamps (s).
double median_interval(const std::vector<double>& t) {
  std::vector<double> d;
  for (std::size_t i = 1; i < t.size(); ++i) d.push_back(t[i] - t[i - 1]);
  if (d.empty()) return 0.0;
  std::nth_element(d.begin(), d.begin() + static_cast<long>(d.size() / 2), d.end());
  return d[d.size() / 2];
}

}  // namespace

LatencyPlan plan_latency_moves(const JointVector& q0, const LatencyPlanOptions& o) {
  LatencyPlan plan;
  const auto ticks = [&](double s) { return std::max(1, static_cast<int>(std::ceil(s / o.period_s - 1e-9))); };
  const auto hold = [&](JointVector q, int n) {  // by value: q may be an element of plan.targets
    for (int i = 0; i < n; ++i) plan.targets.push_back(q);
  };
  hold(q0, ticks(o.settle_s));
  for (const int j : o.joints) {
    JointVector up = q0, down = q0;
    up[j] += o.step_rad;
    down[j] -= o.step_rad;
    for (const JointVector* q : std::initializer_list<const JointVector*>{&up, &q0, &down, &q0})
      hold(*q, ticks(o.hold_s));
    const int n = ticks(o.ramp_rad / o.ramp_speed_rad_s);
    for (const double sign : {1.0, -1.0}) {
      LatencyPlan::Ramp ramp{j, plan.targets.size() - 1, 0, 0};
      for (int k = 1; k <= n; ++k) {
        JointVector q = q0;
        const double f = static_cast<double>(k) / n;
        q[j] += o.ramp_rad * (sign > 0 ? f : 1.0 - f);
        plan.targets.push_back(q);
      }
      ramp.last = plan.targets.size() - 1;
      hold(plan.targets.back(), ticks(o.hold_s));
      ramp.window_end = plan.targets.size() - 1;
      plan.ramps.push_back(ramp);
    }
  }
  return plan;
}

void poll_until(Clock& clock, double due, const std::function<void()>& poll) {
  for (;;) {
    poll();
    const double now = clock.now();
    if (now >= due) break;
    clock.sleep_until(std::min(due, now + 0.001));
  }
}

bool read_new_sample(RobotInterface& robot, RobotState& s, double& last_stamp) {
  if (!robot.read_state(s)) throw std::runtime_error("robot: " + robot.last_error());
  if (s.stamp_s == last_stamp) return false;
  last_stamp = s.stamp_s;
  return true;
}

LatencyRecording collect_latency(RobotInterface& r, Clock& clock, const LatencyPlan& plan, double period_s,
                                 const std::function<Pose(const JointVector&)>& tcp_of, const JointVector& q_hold,
                                 double probe_s) {
  LatencyRecording rec;
  RobotState s;
  double last_stamp = -1.0;
  const auto poll = [&] {
    if (!read_new_sample(r, s, last_stamp)) return;
    rec.measured_t.push_back(s.stamp_s);
    rec.measured_q.push_back(s.q);
  };
  const double t0 = clock.now() + period_s;
  for (std::size_t k = 0; k < plan.targets.size(); ++k) {
    const double due = t0 + static_cast<double>(k) * period_s;
    poll_until(clock, due, poll);
    if (!r.send_target(tcp_of(plan.targets[k]))) throw std::runtime_error("robot: " + r.last_error());
    rec.sent_t.push_back(clock.now());
    rec.late_s.push_back(rec.sent_t.back() - due);
  }
  // The plan ends holding the start for hold_s (> the lookahead): the return has played by now.
  // Then the TT probe, harmless in free space with the arm still: a brake (the clear deploy
  // sends at the touch) and holding targets for a while; the driver reads TT's state after the
  // clear and, if it ended TT, initialises it again (what deploy will meet).
  if (!r.brake()) throw std::runtime_error("robot: the TT probe's clear: " + r.last_error());
  const double probe_end = clock.now() + probe_s;
  for (double due = clock.now() + period_s; due < probe_end; due += period_s) {
    poll();
    clock.sleep_until(due);
    if (!r.send_target(tcp_of(q_hold))) throw std::runtime_error("robot: " + r.last_error());
  }
  poll();
  return rec;
}

LatencyFits fit_latency_recording(const LatencyPlan& plan, const LatencyPlanOptions& o, const JointVector& q_start,
                                  const LatencyRecording& rec) {
  const auto cols = static_cast<Eigen::Index>(o.joints.size());
  const auto joint = [&](Eigen::Index c) { return o.joints[static_cast<std::size_t>(c)]; };
  JointSeries cmd, meas;
  cmd.t_s = rec.sent_t;
  cmd.q.resize(static_cast<Eigen::Index>(rec.sent_t.size()), cols);
  for (std::size_t k = 0; k < rec.sent_t.size(); ++k)
    for (Eigen::Index c = 0; c < cols; ++c) cmd.q(static_cast<Eigen::Index>(k), c) = plan.targets[k][joint(c)];
  meas.t_s = rec.measured_t;
  meas.q.resize(static_cast<Eigen::Index>(rec.measured_t.size()), cols);
  for (std::size_t i = 0; i < rec.measured_t.size(); ++i)
    for (Eigen::Index c = 0; c < cols; ++c) meas.q(static_cast<Eigen::Index>(i), c) = rec.measured_q[i][joint(c)];
  Eigen::RowVectorXd q0(cols);
  for (Eigen::Index c = 0; c < cols; ++c) q0[c] = q_start[joint(c)];
  LatencyFits fits;
  fits.delay = fit_tt_delay(cmd, q0, meas, o.period_s);

  std::vector<RampSegment> segments;
  for (const auto& ramp : plan.ramps) {
    RampSegment seg;
    for (std::size_t k = ramp.first; k <= ramp.last; ++k) {
      seg.command_t_s.push_back(rec.sent_t[k]);
      seg.command_q.push_back(plan.targets[k][ramp.joint]);
    }
    for (std::size_t i = 0; i < rec.measured_t.size(); ++i) {
      if (rec.measured_t[i] < rec.sent_t[ramp.first] || rec.measured_t[i] > rec.sent_t[ramp.window_end]) continue;
      seg.measured_t_s.push_back(rec.measured_t[i]);
      seg.measured_q.push_back(rec.measured_q[i][ramp.joint]);
    }
    segments.push_back(std::move(seg));
  }
  fits.lag = fit_ramp_lag(segments);
  fits.frame_s = median_interval(rec.measured_t);
  // Late sends build a TT backlog (due_k = max(s_k + d, due_(k−1) + t)): the ramp lag is d plus it.
  // The timing block models that as arrival jitter, uniform in [0, jitter_s], whose backlog tends to
  // jitter_s: the sends' whole spread (the backlog is set by the latest send, not a typical one).
  fits.jitter_s = std::clamp(quantile(rec.late_s, 1.0) - quantile(rec.late_s, 0.0), 0.0, 0.5);
  return fits;
}

void accept_latency_fit(const LatencyFits& fits, double step_rad) {
  const DelayFit& delay = fits.delay;
  if (delay.samples < 50)
    throw std::runtime_error("only " + std::to_string(delay.samples) + " monitor samples: nothing written");
  if (delay.residual_rms > 0.25 * step_rad)
    throw std::runtime_error("the TT model does not explain the motion (residual " +
                             std::to_string(delay.residual_rms * 1e3) + " mrad RMS for steps of " +
                             std::to_string(step_rad * 1e3) + " mrad): nothing written");
  if (delay.delay_s < kMinLookaheadS || delay.delay_s > kMaxLookaheadS)
    throw std::runtime_error("the fitted delay " + std::to_string(delay.delay_s) +
                             " s is outside the lookahead range the timing block accepts [0.01, 1] s: nothing "
                             "written");
}

RobotTiming latency_timing(const LatencyFits& fits, bool clear_ends, double reinit_s, int state_after_init) {
  RobotTiming timing;
  timing.lookahead_s = fits.delay.delay_s;
  if (fits.frame_s >= 1e-4 && fits.frame_s <= 1.0) timing.monitor_period_s = fits.frame_s;
  timing.jitter_s = fits.jitter_s;
  timing.tt_clear_ends = clear_ends;
  if (clear_ends && std::isfinite(reinit_s)) timing.tt_reinit_s = std::clamp(reinit_s, 0.0, 5.0);
  timing.tt_state_after_init = state_after_init == 0 ? 0 : 3;
  return timing;
}

}  // namespace hrcscan::identification
