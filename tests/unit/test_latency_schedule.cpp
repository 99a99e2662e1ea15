// The force gains scaled to the robot's command latency (latency_schedule.hpp):
// the formulas, and the property they are for — behind a delay, the scheduled
// loop's step response is the reference's, time-scaled by α.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <vector>

#include "core/control/ft_filter.hpp"
#include "core/control/latency_schedule.hpp"
#include "core/control/orientation_adjustment.hpp"
#include "core/control/variable_stiffness_admittance.hpp"

namespace hrcscan {
namespace {

constexpr double kDt = 0.02;

ForceGains reference_gains() {
  ForceGains g;
  g.kp = 2.0;
  g.ki = 3.0;
  g.kd = 0.01;
  g.damping_ns_per_m = 450.0;
  g.reference_latency_s = 0.12;
  return g;
}

TEST(LatencySchedule, ScalesBAndKdByAlphaAndKiByItsInverse) {
  const ForceGains g = reference_gains();
  const double alpha = (0.02 + kDt) / (0.12 + kDt);
  EXPECT_DOUBLE_EQ(latency_scale(g, 0.02, kDt), alpha);
  const ForceGains s = gains_for_latency(g, 0.02, kDt);
  EXPECT_DOUBLE_EQ(s.kp, g.kp);
  EXPECT_DOUBLE_EQ(s.ki, g.ki / alpha);
  EXPECT_DOUBLE_EQ(s.kd, g.kd * alpha);
  EXPECT_DOUBLE_EQ(s.damping_ns_per_m, g.damping_ns_per_m * alpha);
  // At the reference latency, without a reference, or with the latency unknown: as they are.
  EXPECT_DOUBLE_EQ(gains_for_latency(g, 0.12, kDt).damping_ns_per_m, g.damping_ns_per_m);
  ForceGains fixed = g;
  fixed.reference_latency_s = 0.0;
  EXPECT_DOUBLE_EQ(gains_for_latency(fixed, 0.02, kDt).damping_ns_per_m, g.damping_ns_per_m);
  EXPECT_DOUBLE_EQ(latency_scale(g, 0.0, kDt), 1.0);
}

// Eq. (37)'s law alone on a 1 000 N/m spring whose position follows x_c
// `delay` ticks late; the force along f_d from a 1 N start, per tick.
std::vector<double> step_response(const ForceGains& g, int delay, int ticks) {
  ForceControlConfig fc;
  fc.max_approach_speed_m_s = fc.max_retract_speed_m_s = 0.0;
  VariableStiffnessAdmittance a(g, fc);
  const double k_e = 1000.0;
  std::vector<double> x_c(delay + 1, 1.0 / k_e), f;
  for (int k = 0; k < ticks; ++k) {
    const double pressing = k_e * x_c[delay];
    f.push_back(pressing);
    const double v = a.step(-pressing, kDt);
    std::rotate(x_c.rbegin(), x_c.rbegin() + 1, x_c.rend());
    x_c[0] = x_c[1] + v * kDt;
  }
  return f;
}

double overshoot(const std::vector<double>& f) { return *std::max_element(f.begin(), f.end()) - 5.0; }

double settling_ticks(const std::vector<double>& f) {
  for (std::size_t k = f.size(); k-- > 0;)
    if (std::abs(f[k] - 5.0) > 0.1) return static_cast<double>(k + 1);
  return 0.0;
}

TEST(LatencySchedule, TheScheduledLoopIsTheReferenceLoopTimeScaled) {
  const ForceGains g = reference_gains();
  const std::vector<double> ref = step_response(g, 6, 1500);  // 120 ms: the reference
  ASSERT_NEAR(ref.back(), 5.0, 1e-3);
  for (const int delay : {1, 3}) {
    const double latency = delay * kDt, alpha = latency_scale(g, latency, kDt);
    const std::vector<double> scheduled = step_response(gains_for_latency(g, latency, kDt), delay, 1500);
    const std::vector<double> unscheduled = step_response(g, delay, 1500);
    EXPECT_NEAR(scheduled.back(), 5.0, 1e-3) << delay;
    // The same shape, α times faster (31 vs 32.3 and 64 vs 64.6 ticks).
    EXPECT_NEAR(overshoot(scheduled), overshoot(ref), 0.1) << delay;  // within 2 % of |f_d|
    EXPECT_NEAR(settling_ticks(scheduled), alpha * settling_ticks(ref), 0.3 * alpha * settling_ticks(ref)) << delay;
    // Unscheduled, the gains for 120 ms are slower than they need be at this latency.
    EXPECT_GT(settling_ticks(unscheduled), 1.5 * settling_ticks(scheduled)) << delay;
  }
}

TEST(LatencySchedule, TheOrientationLoopIsSlowedNeverSpedUp) {
  OrientationConfig o;  // gain 0.2, 1°/tick, reference 20 ms
  const double alpha = (0.12 + kDt) / (0.02 + kDt);
  EXPECT_DOUBLE_EQ(orientation_latency_scale(o, 0.12, kDt), alpha);
  const OrientationConfig s = orientation_for_latency(o, 0.12, kDt);
  EXPECT_DOUBLE_EQ(s.gain, o.gain / alpha);
  EXPECT_DOUBLE_EQ(s.max_step_rad, o.max_step_rad / alpha);
  EXPECT_DOUBLE_EQ(orientation_for_latency(o, 0.01, kDt).gain, o.gain);  // never faster than configured
  EXPECT_DOUBLE_EQ(orientation_for_latency(o, 0.0, kDt).gain, o.gain);   // latency unknown
  o.reference_latency_s = 0.0;
  EXPECT_DOUBLE_EQ(orientation_for_latency(o, 0.12, kDt).gain, o.gain);  // not scheduled
}

// The orientation loop alone, in the x–z plane: the surface normal along Z, the
// tool tilted by θ; the contact force (5 N) pushes back along the normal, is read in
// the tool frame through the 2 Hz F/T filter (the default controller's), and each
// turn reaches the tool `delay` ticks later (lookahead / period + the arm's tick).
// The tool's tilt (rad) per tick, from 10°.
std::vector<double> tilt_response(const OrientationConfig& config, int delay, int ticks) {
  OrientationAdjuster adjuster(config);
  FtFilter filter(FtFilterConfig{});
  std::vector<double> turns(delay, 0.0), theta;
  double tilt = 10.0 * M_PI / 180.0;
  for (int k = 0; k < ticks; ++k) {
    theta.push_back(tilt);
    Wrench w;
    w.force = Vec3(5.0 * std::sin(tilt), 0.0, -5.0 * std::cos(tilt));  // −F at −θ from tool Z
    const Mat3 R = adjuster.step(filter.step(w, kDt).force);
    const Vec3 z = R * Vec3::UnitZ();
    turns.push_back(std::atan2(z.x(), z.z()));
    tilt += turns.front();
    turns.erase(turns.begin());
  }
  return theta;
}

double amplitude_after(const std::vector<double>& theta, std::size_t from) {
  double a = 0.0;
  for (std::size_t k = from; k < theta.size(); ++k) a = std::max(a, std::abs(theta[k]));
  return a;
}

TEST(LatencySchedule, TheScheduledOrientationLoopSettlesBehind120MsWhereTheReferenceGainRings) {
  const OrientationConfig o;
  const double deg = M_PI / 180.0;
  // The reference timing (lookahead 20 ms = one period: two ticks to the tool): settled.
  const std::vector<double> ref = tilt_response(o, 2, 1500);
  EXPECT_LT(amplitude_after(ref, 250), 0.1 * deg);  // within 0.1° after 5 s
  // Behind 120 ms (seven ticks) the reference gain rings on: a limit cycle at θ_thresh.
  const std::vector<double> ringing = tilt_response(o, 7, 1500);
  EXPECT_GT(amplitude_after(ringing, 1000), 1.0 * deg);
  // Scheduled for the latency it settles, α times slower than the reference.
  const std::vector<double> scheduled = tilt_response(orientation_for_latency(o, 0.12, kDt), 7, 1500);
  EXPECT_LT(amplitude_after(scheduled, 1000), 0.1 * deg);
  EXPECT_LT(amplitude_after(scheduled, 0), 10.0 * deg + 1e-12);  // no overshoot past the start
  std::printf("tilt amplitude after 20 s: reference timing %.3g deg, 120 ms unscheduled %.3g deg, scheduled %.3g deg\n",
              amplitude_after(ref, 1000) / deg, amplitude_after(ringing, 1000) / deg,
              amplitude_after(scheduled, 1000) / deg);
}

}  // namespace
}  // namespace hrcscan

namespace hrcscan {
namespace {

// Which part of the latency the dead-time compensation takes (dead_time_compensation.hpp).
TEST(ForceLatencyPlan, CompensatesTheLatencyBeyondTheReference) {
  ForceControlConfig f;
  ForceGains g;
  EXPECT_EQ(f.compensate_latency_beyond_s, 0.0);  // off by default: the paper's law
  ForceLatencyPlan off = force_latency_plan(g, f, 0.12, 0.02);
  EXPECT_EQ(off.extra_ticks, 0);
  EXPECT_EQ(off.gains_latency_s, 0.12);  // the gains' own schedule sees the whole latency
  f.compensate_latency_beyond_s = 0.02;
  const ForceLatencyPlan p = force_latency_plan(g, f, 0.12, 0.02);
  EXPECT_EQ(p.reference_ticks, 2);  // round(0.02 / 0.02) + 1
  EXPECT_EQ(p.extra_ticks, 5);      // round(0.10 / 0.02)
  EXPECT_EQ(p.gains_latency_s, 0.02);
  // At or below the reference, or with the latency unknown: nothing compensated.
  EXPECT_EQ(force_latency_plan(g, f, 0.02, 0.02).extra_ticks, 0);
  EXPECT_EQ(force_latency_plan(g, f, 0.0, 0.02).extra_ticks, 0);
  // Less than half a tick beyond: nothing, and the gains keep the robot's latency.
  const ForceLatencyPlan small = force_latency_plan(g, f, 0.029, 0.02);
  EXPECT_EQ(small.extra_ticks, 0);
  EXPECT_EQ(small.gains_latency_s, 0.029);
  // Gains that name their own reference latency are compensated beyond theirs.
  g.reference_latency_s = 0.06;
  const ForceLatencyPlan own = force_latency_plan(g, f, 0.12, 0.02);
  EXPECT_EQ(own.reference_ticks, 4);
  EXPECT_EQ(own.extra_ticks, 3);
  EXPECT_EQ(own.gains_latency_s, 0.06);
  EXPECT_DOUBLE_EQ(latency_scale(g, own.gains_latency_s, 0.02), 1.0);
}

// A latency schedule (ForceGains::by_latency): the set for the smallest reference latency at
// or above the robot's, then scaled from its own reference by α (sped up; slowed only beyond
// the last set).
ForceGains schedule() {
  ForceGains g;
  static_cast<GainSet&>(g) = GainSet{1.3, 32.0, 0.0, 23.0, 0.0, 0.02};
  g.by_latency[0] = GainSet{1.4, 0.5, 0.05, 100.0, 1000.0, 0.06};
  g.by_latency[1] = GainSet{0.1, 0.8, 0.05, 124.0, 1000.0, 0.12};
  g.by_latency_count = 2;
  return g;
}

TEST(LatencyGainSchedule, TheRobotRunsTheSetForTheSmallestReferenceAtOrAboveItsLatency) {
  const ForceGains g = schedule();
  EXPECT_EQ(latency_set(g, 0.02).damping_ns_per_m, 23.0);  // at its own latency
  EXPECT_EQ(latency_set(g, 0.021).damping_ns_per_m, 100.0);
  EXPECT_EQ(latency_set(g, 0.06).damping_ns_per_m, 100.0);
  EXPECT_EQ(latency_set(g, 0.09).damping_ns_per_m, 124.0);
  EXPECT_EQ(latency_set(g, 0.12).damping_ns_per_m, 124.0);
  EXPECT_EQ(latency_set(g, 0.5).damping_ns_per_m, 124.0);  // beyond the last: the last
  // Below the first set's latency, or the latency unknown: the first set.
  EXPECT_EQ(latency_set(g, 0.01).damping_ns_per_m, 23.0);
  EXPECT_EQ(latency_set(g, 0.0).damping_ns_per_m, 23.0);
  // The chosen set keeps its own schedules and carries no further sets.
  const ForceGains mid = latency_set(g, 0.04);
  EXPECT_EQ(mid.reference_stiffness_n_per_m, 1000.0);
  EXPECT_EQ(mid.reference_latency_s, 0.06);
  EXPECT_EQ(mid.by_latency_count, 0);
  // A count beyond the array is not read past its end.
  ForceGains bad = g;
  bad.by_latency_count = 1000;
  EXPECT_EQ(latency_set(bad, 0.09).damping_ns_per_m, 124.0);
}

TEST(LatencyGainSchedule, TheChosenSetIsScaledFromItsOwnReference) {
  const ForceGains g = schedule();
  // 40 ms: the 60 ms set sped up by α = (0.04 + T)/(0.06 + T) < 1.
  const double alpha = (0.04 + kDt) / (0.06 + kDt);
  const ForceGains s = gains_for_latency(g, 0.04, kDt);
  EXPECT_DOUBLE_EQ(s.kp, 1.4);
  EXPECT_DOUBLE_EQ(s.ki, 0.5 / alpha);
  EXPECT_DOUBLE_EQ(s.kd, 0.05 * alpha);
  EXPECT_DOUBLE_EQ(s.damping_ns_per_m, 100.0 * alpha);
  EXPECT_EQ(s.by_latency_count, 0);
  // At each set's own latency: that set as it is; beyond the last: the last slowed.
  EXPECT_DOUBLE_EQ(gains_for_latency(g, 0.12, kDt).damping_ns_per_m, 124.0);
  EXPECT_DOUBLE_EQ(gains_for_latency(g, 0.02, kDt).ki, 32.0);
  EXPECT_DOUBLE_EQ(gains_for_latency(g, 0.2, kDt).damping_ns_per_m, 124.0 * (0.2 + kDt) / (0.12 + kDt));
  // Without further sets the schedule is the one set's, as before.
  ForceGains one = g;
  one.by_latency_count = 0;
  EXPECT_DOUBLE_EQ(gains_for_latency(one, 0.09, kDt).damping_ns_per_m, 23.0 * (0.09 + kDt) / (0.02 + kDt));
  // The dead-time compensation plans on the chosen set's reference: none beyond it below it.
  ForceControlConfig f;
  f.compensate_latency_beyond_s = 0.02;
  EXPECT_EQ(force_latency_plan(g, f, 0.10, kDt).extra_ticks, 0);
  const ForceLatencyPlan plan = force_latency_plan(g, f, 0.16, kDt);
  EXPECT_EQ(plan.gains_latency_s, 0.12);
  EXPECT_EQ(plan.extra_ticks, 2);
  EXPECT_DOUBLE_EQ(gains_for_latency(g, plan.gains_latency_s, kDt).damping_ns_per_m, 124.0);
}

}  // namespace
}  // namespace hrcscan
