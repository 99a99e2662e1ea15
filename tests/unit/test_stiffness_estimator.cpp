// The online stiffness estimate against a 1-D spring of known stiffness, and the
// b schedule it drives (b·k̂_e/k_ref keeps the contact loop gain of the reference).

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "core/control/stiffness_estimator.hpp"
#include "core/control/variable_stiffness_admittance.hpp"

namespace hrcscan {
namespace {

TEST(StiffnessEstimator, StartsAtTheStiffEndAndIgnoresFreeSpace) {
  StiffnessEstimator e(StiffnessEstimationConfig{});
  EXPECT_DOUBLE_EQ(e.estimate(), 3000.0);
  for (int k = 0; k < 100; ++k) e.update(0.0, 0.001 * k, false);
  EXPECT_DOUBLE_EQ(e.estimate(), 3000.0);
  EXPECT_EQ(e.samples(), 0);
}

TEST(StiffnessEstimator, RecoversASpringFromNoisyIncrementsWithinAFewMillimetres) {
  const StiffnessEstimationConfig c;  // the default: samples of at least 0.1 mm
  for (const double k_e : {300.0, 600.0, 1800.0, 3000.0}) {
    StiffnessEstimator e(c);
    std::mt19937_64 rng(7);
    std::normal_distribution<double> f_noise(0.0, 0.02), s_noise(0.0, 2e-6);
    const double s_e = 0.1;  // the surface: unknown to the estimator
    double s = s_e;
    for (int k = 0; k < 200; ++k) {
      s += 4e-4 * std::sin(0.2 * k) + 1e-4;  // pressing in with some back-and-forth
      const double f = k_e * (s - s_e);
      e.update(f + f_noise(rng), s + s_noise(rng), true);
    }
    EXPECT_NEAR(e.estimate(), k_e, 0.05 * k_e) << k_e;
    EXPECT_GT(e.samples(), 100);
  }
}

TEST(StiffnessEstimator, FollowsAStiffnessChangeAndStaysInItsRange) {
  StiffnessEstimationConfig c;
  c.min_step_m = 2e-5;
  StiffnessEstimator e(c);
  double s = 0.0, f = 0.0;
  for (int k = 0; k < 400; ++k) {
    const double k_e = k < 200 ? 500.0 : 2500.0;
    const double ds = 1e-4 * std::sin(0.3 * k);
    s += ds;
    f += k_e * ds;
    e.update(f, s, true);
  }
  EXPECT_NEAR(e.estimate(), 2500.0, 50.0);
  // A spring far stiffer than the range is held at its end.
  StiffnessEstimator h(c);
  for (int k = 0; k < 100; ++k) h.update(1e5 * 1e-4 * k, 1e-4 * k, true);
  EXPECT_DOUBLE_EQ(h.estimate(), c.max_n_per_m);
}

TEST(StiffnessEstimator, NonFiniteInputsLeaveTheEstimate) {
  StiffnessEstimator e(StiffnessEstimationConfig{});
  e.update(std::nan(""), 0.0, true);
  e.update(1.0, std::numeric_limits<double>::infinity(), true);
  EXPECT_DOUBLE_EQ(e.estimate(), 3000.0);
}

TEST(VariableStiffnessAdmittance, ScheduledDampingScalesWithTheEstimateOverTheReference) {
  ForceGains g;
  g.damping_ns_per_m = 100.0;
  g.reference_stiffness_n_per_m = 1000.0;
  VariableStiffnessAdmittance a(g, ForceControlConfig{});
  a.schedule(3000.0);
  EXPECT_DOUBLE_EQ(a.damping(), 300.0);
  a.schedule(300.0);
  EXPECT_DOUBLE_EQ(a.damping(), 30.0);
  // Without a reference b stays fixed.
  g.reference_stiffness_n_per_m = 0.0;
  VariableStiffnessAdmittance fixed(g, ForceControlConfig{});
  fixed.schedule(3000.0);
  EXPECT_DOUBLE_EQ(fixed.damping(), 100.0);
}

// With b ∝ k̂_e the force loop's dynamics are the same on every spring: the
// force trajectories on 300 and 3000 N/m coincide (the robot tracks x_c exactly).
TEST(VariableStiffnessAdmittance, ScheduledGainsGiveTheSameForceResponseOnSoftAndStiffSprings) {
  auto run = [](double k_e) {
    ForceGains g;
    g.kp = 1.0;
    g.ki = 4.0;
    g.kd = 0.0;
    g.damping_ns_per_m = 500.0;
    g.reference_stiffness_n_per_m = 1000.0;
    ForceControlConfig fc;
    fc.max_approach_speed_m_s = fc.max_retract_speed_m_s = 0.0;  // the law alone
    VariableStiffnessAdmittance a(g, fc);
    a.schedule(k_e);  // a perfect estimate
    std::vector<double> f;
    double x = 0.001 * 1000.0 / k_e;  // start pressing 1 N
    for (int k = 0; k < 300; ++k) {
      const double fe = -k_e * x;
      f.push_back(fe);
      x += a.step(fe, 0.02) * 0.02;
    }
    return f;
  };
  const auto soft = run(300.0), stiff = run(3000.0);
  for (std::size_t i = 0; i < soft.size(); ++i) ASSERT_NEAR(soft[i], stiff[i], 1e-9) << i;
  EXPECT_NEAR(soft.back(), -5.0, 1e-3);
}

}  // namespace
}  // namespace hrcscan
