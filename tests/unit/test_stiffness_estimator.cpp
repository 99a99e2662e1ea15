// The stiffness measured on the guarded approach, against a 1-D spring-damper of
// known stiffness behind a command delay, and the b schedule it drives
// (b·k̂_e/k_ref keeps the contact loop gain of the reference).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "core/control/ft_filter.hpp"
#include "core/control/stiffness_estimator.hpp"
#include "core/control/variable_stiffness_admittance.hpp"

namespace hrcscan {
namespace {

constexpr double kDt = 0.02;

TEST(StiffnessEstimator, BeforeAnyTouchTheEstimateIsTheStiffEnd) {
  const StiffnessEstimationConfig c;
  StiffnessEstimator e(c);
  EXPECT_DOUBLE_EQ(e.estimate(), c.initial_n_per_m);
  EXPECT_DOUBLE_EQ(c.initial_n_per_m, c.max_n_per_m);
  EXPECT_EQ(e.samples(), 0);
}

TEST(StiffnessEstimator, FitsTheSlopeOfALineWhateverItsOffset) {
  StiffnessEstimationConfig c;
  c.forgetting = 1.0;
  StiffnessEstimator e(c);
  // f = k·x + c0 with a large offset (surface position, damping): the slope is k exactly.
  for (int k = 0; k < 20; ++k) e.approach_sample(1.3 + 1234.0 * (0.1 + 4e-4 * k), 0.1 + 4e-4 * k);
  EXPECT_NEAR(e.touch(), 1234.0, 1e-6);
  EXPECT_EQ(e.samples(), 20);
  // Samples below fit_from_n (free space, the touch's own tick) are not fitted.
  StiffnessEstimator f(c);
  f.approach_sample(0.0, 0.0);
  f.approach_sample(0.9, 4e-4);  // part free space: below the line
  for (int k = 2; k < 10; ++k) f.approach_sample(0.5 + 800.0 * 4e-4 * k, 4e-4 * k);
  EXPECT_NEAR(f.touch(), 800.0, 1e-6);
  EXPECT_EQ(f.samples(), 8);
}

TEST(StiffnessEstimator, ATouchTooStiffToResolveReadsAsTheStiffEnd) {
  const StiffnessEstimationConfig c;
  StiffnessEstimator e(c);
  e.approach_sample(0.0, 0.0);
  e.approach_sample(8.0, 4e-4);  // over contact_on within one tick: one sample
  EXPECT_DOUBLE_EQ(e.touch(), c.max_n_per_m);
  EXPECT_EQ(e.samples(), 1);
  // The range holds: a slope below min reads min.
  StiffnessEstimator s(c);
  for (int k = 0; k < 10; ++k) s.approach_sample(1.0 + 10.0 * 1e-3 * k, 1e-3 * k);
  EXPECT_DOUBLE_EQ(s.touch(), c.min_n_per_m);
}

TEST(StiffnessEstimator, NonFiniteSamplesAreSkipped) {
  StiffnessEstimationConfig c;
  c.forgetting = 1.0;
  StiffnessEstimator e(c);
  for (int k = 0; k < 10; ++k) {
    e.approach_sample(1.0 + 500.0 * 1e-3 * k, 1e-3 * k);
    e.approach_sample(std::nan(""), 1e-3 * k);
    e.approach_sample(2.0, std::numeric_limits<double>::infinity());
  }
  EXPECT_NEAR(e.touch(), 500.0, 1e-6);
}

// One tick of an approach at constant speed onto f = k·max(0, x − x_s) (+ c·v in
// contact): the tick's mean force and its force at the end, integrated finely.
struct TickForce {
  double mean = 0.0, end = 0.0;
};
TickForce spring_tick(double k, double c, double v, double x_start, double x_s) {
  constexpr int kSub = 2000;
  TickForce t;
  for (int i = 1; i <= kSub; ++i) {
    const double x = x_start + v * kDt * i / kSub;
    const double f = x > x_s ? k * (x - x_s) + c * v : 0.0;
    t.mean += f / kSub;
    t.end = f;
  }
  return t;
}

// A touch over contact_on within a tick of fit_from (one fitted sample): the last two
// tick means fix k_e and the contact point on an undamped spring, whatever the phase of
// the contact within the earlier tick; with contact damping the estimate errs high.
TEST(StiffnessEstimator, AOneTickTouchIsResolvedFromTheLastTwoTickMeans) {
  const StiffnessEstimationConfig c;
  const double v = 0.02, D = v * kDt;
  int cases = 0;
  for (const double k : {2500.0, 5000.0, 10000.0, 20000.0}) {
    for (const double phase : {0.15, 0.3, 0.5, 0.8, 0.99}) {
      // the surface `phase` of a tick's travel before the end of tick 0
      const double x_s = D * (1.0 - phase);
      StiffnessEstimator e(c);
      const TickForce t0 = spring_tick(k, 0.0, v, 0.0, x_s), t1 = spring_tick(k, 0.0, v, D, x_s);
      // this case: the earlier tick above the noise floor but not fitted, the later fitted
      if (t0.mean <= c.touch_tick_from_n || t0.mean >= c.fit_from_n || t1.mean < c.fit_from_n) continue;
      ++cases;
      e.approach_sample(spring_tick(k, 0.0, v, -D, x_s).mean, -D);
      e.approach_sample(t0.mean, 0.0);
      e.approach_sample(t1.mean, D);
      EXPECT_NEAR(e.touch(), k, 1e-3 * k) << k << " " << phase;
      EXPECT_EQ(e.samples(), 2);
    }
    if (k > 10000.0) continue;  // there the partial tick is itself fitted (the line's fit)
    // Damped contact (the phantoms' 40 N·s/m): high, never low, and within 30 %.
    StiffnessEstimator d(c);
    const double x_s = D * 0.5;
    d.approach_sample(spring_tick(k, 40.0, v, 0.0, x_s).mean, 0.0);
    d.approach_sample(spring_tick(k, 40.0, v, D, x_s).mean, D);
    const double kd = d.touch();
    EXPECT_GE(kd, k) << k;
    EXPECT_LE(kd, 1.3 * k) << k;
  }
  EXPECT_GE(cases, 8);
}

// Braked in its first partial tick (the earlier tick in free space): the tick's mean and
// its force at the end give k_e (exact on a partial tick); without the end it reads max.
TEST(StiffnessEstimator, ATouchBrakedInItsFirstTickIsResolvedFromItsMeanAndEnd) {
  const StiffnessEstimationConfig c;
  const double v = 0.02, D = v * kDt;
  for (const double k : {5000.0, 10000.0, 20000.0}) {
    for (const double phase : {0.3, 0.6, 0.95}) {
      const double x_s = D * (1.0 - phase);
      const TickForce t = spring_tick(k, 0.0, v, 0.0, x_s);
      if (t.mean <= c.touch_tick_from_n) continue;  // within the noise: not resolved (below)
      StiffnessEstimator e(c);
      e.approach_sample(0.0, -D, 0.0);
      e.approach_sample(t.mean, 0.0, t.end);
      EXPECT_NEAR(e.touch(), std::min(k, c.max_n_per_m), 2e-3 * k) << k << " " << phase;
      StiffnessEstimator no_end(c);
      no_end.approach_sample(0.0, -D);
      no_end.approach_sample(t.mean, 0.0);
      EXPECT_DOUBLE_EQ(no_end.touch(), c.max_n_per_m);
    }
  }
  // F/T noise in free space (below touch_tick_from_n) is not taken for a partial tick:
  // the touch tick alone resolves it.
  StiffnessEstimator n(c);
  n.approach_sample(0.05, -D, 0.08);
  n.approach_sample(6.0, 0.0, 9.0);
  EXPECT_NEAR(n.touch(), 9.0 * 9.0 / (2.0 * 6.0 * D), 1e-6);
  StiffnessEstimator q(c);
  q.approach_sample(0.0, -D, 0.0);
  q.approach_sample(0.05, 0.0, 0.09);  // a noisy tick alone: not a touch to resolve
  EXPECT_DOUBLE_EQ(q.touch(), c.max_n_per_m);
}

struct ApproachRun {
  std::vector<double> force_n;  ///< the true spring-damper force along f_d, per tick
  std::vector<double> estimate_n_per_m;
  std::vector<double> damping_ns_per_m;
};

// The guarded approach from `height` above a 1-D spring-damper (stiffness k_e,
// damping c) that the robot follows `delay_ticks` behind, the brake discarding
// its queue at the touch; F/T noise σ 0.03 N on the tick mean; the default filter.
ApproachRun approach(const ForceGains& g, double k_e, int delay_ticks, double height, int ticks,
                     double surface_step_at_s = -1.0) {
  const ForceControlConfig fc;
  VariableStiffnessAdmittance a(g, fc);
  FtFilter filter(FtFilterConfig{});
  std::mt19937_64 rng(11);
  std::normal_distribution<double> noise(0.0, 0.03);
  std::vector<double> x_c(delay_ticks + 1, 0.0);
  double x = 0.0, x_prev = 0.0, x_e = height;
  const double c = 40.0;  // N·s/m, the phantoms' contact damping
  ApproachRun r;
  for (int k = 0; k < ticks; ++k) {
    if (surface_step_at_s > 0.0 && k == static_cast<int>(surface_step_at_s / kDt)) x_e -= 0.01;  // lifted off
    const double v = (x - x_prev) / kDt;
    const double pressing = x > x_e ? std::max(0.0, k_e * (x - x_e) + c * v) : 0.0;
    r.force_n.push_back(pressing);
    Wrench w;
    w.force.z() = -pressing + noise(rng);
    const double xdot = a.step(filter.step(w, kDt).force.z(), kDt, w.force.z());
    if (a.touched()) std::fill(x_c.begin(), x_c.end(), x);
    std::rotate(x_c.rbegin(), x_c.rbegin() + 1, x_c.rend());
    x_c[0] = x_c[1] + xdot * kDt;
    x_prev = x;
    x = x_c[delay_ticks];
    r.estimate_n_per_m.push_back(a.stiffness_estimate());
    r.damping_ns_per_m.push_back(a.damping());
  }
  return r;
}

ForceGains scheduled_gains() {
  ForceGains g;  // data/params/tune_start.yaml
  g.kp = 1.0;
  g.ki = 4.0;
  g.kd = 0.0;
  g.damping_ns_per_m = 600.0;
  g.reference_stiffness_n_per_m = 1000.0;
  return g;
}

TEST(StiffnessEstimator, TheApproachMeasuresTheSpringBehindAnyLatencyAndDamping) {
  const ForceGains g = scheduled_gains();
  for (const double k_e : {300.0, 600.0, 1800.0, 3000.0}) {
    for (const int delay : {1, 3, 6}) {
      for (const double height : {0.005, 0.2}) {
        const ApproachRun r = approach(g, k_e, delay, height, static_cast<int>((height / 0.02 + 3.0) / kDt));
        EXPECT_NEAR(r.estimate_n_per_m.back(), k_e, 0.1 * k_e) << k_e << " " << delay << " " << height;
        EXPECT_NEAR(r.damping_ns_per_m.back(), 600.0 * r.estimate_n_per_m.back() / 1000.0, 1e-9);
      }
    }
  }
}

// With b ∝ k̂_e the loop gain k_e·(k_p + 1)/b is the reference's on every spring:
// one set of gains settles soft and stiff springs alike behind 20–120 ms.
TEST(StiffnessEstimator, ScheduledGainsSettleSoftAndStiffSpringsBehindLongLatencies) {
  const ForceGains g = scheduled_gains();
  for (const double k_e : {300.0, 3000.0, 10000.0}) {
    for (const int delay : {1, 3, 6}) {
      const ApproachRun r = approach(g, k_e, delay, 0.005, 400);
      const auto touch = std::find_if(r.force_n.begin(), r.force_n.end(), [](double f) { return f > 0.0; });
      ASSERT_NE(touch, r.force_n.end());
      EXPECT_LE(*std::max_element(touch, r.force_n.end()), 7.5) << k_e << " " << delay;
      // Within ±1 N of |f_d| from 1.5 s after the touch, and at rest at the end.
      const auto settled = touch + static_cast<long>(1.5 / kDt);
      for (auto it = settled; it != r.force_n.end(); ++it) ASSERT_NEAR(*it, 5.0, 1.0) << k_e << " " << delay;
      EXPECT_NEAR(r.force_n.back(), 5.0, 0.1) << k_e << " " << delay;
    }
  }
}

TEST(StiffnessEstimator, ContactLostMeasuresTheNextSurfaceAnew) {
  // Soft spring, then the surface drops 10 mm away: the approach resumes and the
  // second touch measures again (the same spring: the estimate is a fresh fit).
  const ForceGains g = scheduled_gains();
  const ApproachRun r = approach(g, 600.0, 3, 0.005, 800, 6.0);
  EXPECT_NEAR(r.estimate_n_per_m[static_cast<std::size_t>(5.9 / kDt)], 600.0, 60.0);
  EXPECT_NEAR(r.force_n.back(), 5.0, 0.2);
  EXPECT_NEAR(r.estimate_n_per_m.back(), 600.0, 60.0);
}

TEST(VariableStiffnessAdmittance, WithoutAReferenceStiffnessBStaysTheGains) {
  ForceGains g = scheduled_gains();
  g.reference_stiffness_n_per_m = 0.0;
  const ApproachRun r = approach(g, 3000.0, 1, 0.005, 100);
  EXPECT_NEAR(r.estimate_n_per_m.back(), 3000.0, 300.0);  // measured all the same (logged)
  for (const double b : r.damping_ns_per_m) ASSERT_DOUBLE_EQ(b, 600.0);
}

// With b ∝ k_e the force trajectories on 300 and 3000 N/m coincide (the robot
// tracks x_c exactly; the paper's law, no approach: the estimate is the initial one).
TEST(VariableStiffnessAdmittance, ScheduledGainsGiveTheSameForceResponseOnSoftAndStiffSprings) {
  auto run = [](double k_e) {
    ForceGains g = scheduled_gains();
    ForceControlConfig fc;
    fc.max_approach_speed_m_s = fc.max_retract_speed_m_s = 0.0;  // the law alone
    fc.stiffness_estimation.initial_n_per_m = k_e;               // a perfect estimate
    VariableStiffnessAdmittance a(g, fc);
    EXPECT_DOUBLE_EQ(a.damping(), 600.0 * k_e / 1000.0);
    std::vector<double> f;
    double x = 0.001 * 1000.0 / k_e;  // start pressing 1 N
    for (int k = 0; k < 300; ++k) {
      const double fe = -k_e * x;
      f.push_back(fe);
      x += a.step(fe, kDt) * kDt;
    }
    return f;
  };
  const auto soft = run(300.0), stiff = run(3000.0);
  for (std::size_t i = 0; i < soft.size(); ++i) ASSERT_NEAR(soft[i], stiff[i], 1e-9) << i;
  EXPECT_NEAR(soft.back(), -5.0, 1e-3);
}

}  // namespace
}  // namespace hrcscan
