// Eq. (37) against its closed forms: the free-space approach, and a 1-D spring
// environment of unknown position and stiffness (Eqs. 30, 33–37).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/control/ft_filter.hpp"
#include "core/control/variable_stiffness_admittance.hpp"

namespace hrcscan {
namespace {

/// Eq. (37) as the paper writes it: no speed limits (the default config has them).
ForceControlConfig paper_law() {
  ForceControlConfig fc;
  fc.max_approach_speed_m_s = 0.0;
  fc.max_retract_speed_m_s = 0.0;
  return fc;
}

TEST(VariableStiffnessAdmittance, FreeSpaceApproachSpeedIsKpFdOverBGrowingWithKiFdTOverB) {
  const ForceGains g;  // the paper's: kp 0.08, ki 0.1, kd 0.3, b 100
  ForceControlConfig fc = paper_law();
  fc.desired_force_n = -5.0;
  VariableStiffnessAdmittance a(g, fc);
  const double dt = 0.02;
  for (int k = 0; k < 500; ++k) {
    const double t = k * dt;
    const double v = a.step(0.0, dt);  // free space: f_e = 0
    // Closed form (ERRATA Eq. 37): ẋ_c(t) = (k_p·|f_d| + k_i·|f_d|·t) / b, towards the surface (+Z).
    const double expected = (g.kp * 5.0 + g.ki * 5.0 * t) / g.damping_ns_per_m;
    ASSERT_NEAR(v, expected, 1e-12) << "t = " << t;
  }
  EXPECT_NEAR(a.velocity(), (0.08 * 5 + 0.1 * 5 * 499 * dt) / 100, 1e-12);
  EXPECT_GT(a.displacement(), 0.0);
}

TEST(VariableStiffnessAdmittance, AtTheDesiredForceTheLawRestsOnlyWithTheIntegralCharged) {
  // Δf = 0 ⇒ ẋ_c = (k_i∫Δf + f_d)/b: zero exactly when k_i∫Δf = −f_d (DESIGN.md).
  const ForceGains g;
  ForceControlConfig fc = paper_law();
  VariableStiffnessAdmittance a(g, fc);
  const double dt = 0.02;
  // Charge the integral to −f_d / k_i = 50 N·s: 10 s of Δf = +5 N.
  for (int k = 0; k < 500; ++k) a.step(0.0, dt);
  EXPECT_NEAR(a.integral(), 50.0, 1e-9);
  // First tick at f_d: only the derivative of the jump Δf 5 → 0 acts.
  EXPECT_NEAR(a.step(-5.0, dt), g.kd * (0.0 - 5.0) / dt / g.damping_ns_per_m, 1e-12);
  // From then on Δf = 0, Δḟ = 0 and k_i∫Δf = −f_d: the tool rests.
  EXPECT_NEAR(a.step(-5.0, dt), 0.0, 1e-12);
}

struct SpringCase {
  double stiffness;
  double dt;
};

// 1-D environment (Eq. 30): f_e = −k_e (x − x_e) in contact, 0 in free space; the robot tracks x_c exactly.
double run_spring(double k_e, double x_e, double dt, double duration, double* peak_error_after = nullptr,
                  double settle_from = 0.0) {
  const ForceGains g;  // the paper's gains
  ForceControlConfig fc = paper_law();
  FtFilterConfig filt;  // the default low-pass
  VariableStiffnessAdmittance a(g, fc);
  FtFilter filter(filt);
  double x = 0.0, f = 0.0, peak = 0.0;
  const int n = static_cast<int>(std::lround(duration / dt));
  for (int k = 0; k < n; ++k) {
    f = x > x_e ? -k_e * (x - x_e) : 0.0;
    Wrench w;
    w.force.z() = f;
    const double f_filtered = filter.step(w, dt).force.z();
    x += a.step(f_filtered, dt) * dt;
    if (k * dt >= settle_from) peak = std::max(peak, std::abs(f - fc.desired_force_n));
  }
  if (peak_error_after) *peak_error_after = peak;
  return f;
}

class SpringEnvironment : public ::testing::TestWithParam<SpringCase> {};

TEST_P(SpringEnvironment, PaperGainsReachTheDesiredForceWithZeroSteadyError) {
  const auto [k_e, dt] = GetParam();
  for (double x_e : {0.004, 0.013, 0.03}) {  // the surface position is unknown to the controller
    double late_error = 0.0;
    const double f_end = run_spring(k_e, x_e, dt, 240.0, &late_error, 200.0);
    EXPECT_NEAR(f_end, -5.0, 1e-4) << "k_e = " << k_e << ", x_e = " << x_e;
    EXPECT_LT(late_error, 1e-3) << "k_e = " << k_e << ", x_e = " << x_e;
  }
}

// The paper's 20 ms period for the soft/medium springs; at 1 kHz all three are stable.
INSTANTIATE_TEST_SUITE_P(PaperPeriod, SpringEnvironment,
                         ::testing::Values(SpringCase{500, 0.02}, SpringCase{2000, 0.02}));
INSTANTIATE_TEST_SUITE_P(OneKilohertz, SpringEnvironment,
                         ::testing::Values(SpringCase{500, 0.001}, SpringCase{2000, 0.001}, SpringCase{10000, 0.001}));

TEST(VariableStiffnessAdmittance, StiffSpringAtTwentyMillisecondsLimitCyclesAsDesignPredicts) {
  // DESIGN.md: with Δḟ a backward difference at 20 ms the loop is unstable once k_d·k_e/b ≫ 1
  // even with filtering. This pins the known limitation the tuned gains must fix.
  double late_error = 0.0;
  run_spring(10000, 0.013, 0.02, 60.0, &late_error, 40.0);
  EXPECT_GT(late_error, 1.0);
}

TEST(VariableStiffnessAdmittance, StiffnessFollowsEq35) {
  const ForceGains g;
  ForceControlConfig fc = paper_law();
  VariableStiffnessAdmittance a(g, fc);
  const double dt = 0.02;
  a.step(0.0, dt);
  a.step(-1.0, dt);
  // After two steps: Δf = 4, ∫Δf = 5·dt (left sum), Δḟ = (4 − 5)/dt.
  const double pid = g.kp * 4.0 + g.ki * 5.0 * dt + g.kd * (4.0 - 5.0) / dt;
  EXPECT_NEAR(a.stiffness(), -pid / a.displacement(), 1e-9);
}

TEST(VariableStiffnessAdmittance, OptionalAntiWindupClampsTheIntegral) {
  const ForceGains g;
  ForceControlConfig fc = paper_law();
  fc.integral_limit_ns = 2.0;
  VariableStiffnessAdmittance a(g, fc);
  for (int k = 0; k < 1000; ++k) a.step(0.0, 0.02);
  EXPECT_DOUBLE_EQ(a.integral(), 2.0);
}

TEST(VariableStiffnessAdmittance, ApproachSpeedIsLimitedAndTheIntegralDoesNotWindUpWhileLimited) {
  ForceGains g;  // the formerly shipped tuned gains: an unlimited approach of 0.36 m/s at once
  g.kp = 3.857;
  g.ki = 13.29;
  g.kd = 0.0;
  g.damping_ns_per_m = 54.26;
  ForceControlConfig fc;  // the default: 0.02 m/s towards the surface, 0.05 m/s away
  ASSERT_DOUBLE_EQ(fc.max_approach_speed_m_s, 0.02);
  VariableStiffnessAdmittance a(g, fc);
  for (int k = 0; k < 500; ++k) {  // 10 s of free space
    ASSERT_DOUBLE_EQ(a.step(0.0, 0.02), 0.02);
    ASSERT_TRUE(a.limited());
  }
  EXPECT_DOUBLE_EQ(a.integral(), 0.0);  // Δf = +5 N was never charged while held at the limit
  EXPECT_NEAR(a.displacement(), 0.2, 1e-12);
  // Pressing far too hard: the approach ends (the integral takes its rest value −f_d/k_i),
  // retreat no faster than the retract limit, the integral not discharged while held there.
  const double v = a.step(-40.0, 0.02);
  EXPECT_TRUE(a.touched());
  EXPECT_DOUBLE_EQ(v, -0.05);
  EXPECT_DOUBLE_EQ(a.integral(), 5.0 / g.ki);
  // Inside the limits the law is Eq. (37) exactly, and integrates.
  g.damping_ns_per_m = 500.0;
  VariableStiffnessAdmittance b(g, fc);
  b.step(-5.0, 0.02);  // touches at f_d: Δf = 0, k_i∫Δf = −f_d: the law rests
  EXPECT_TRUE(b.in_contact());
  EXPECT_NEAR(b.velocity(), 0.0, 1e-15);
  EXPECT_FALSE(b.limited());
  const double rest = 5.0 / g.ki;
  b.step(-5.1, 0.02);
  EXPECT_NEAR(b.integral(), rest - 0.1 * 0.02, 1e-15);
  b.step(-5.1, 0.02);
  EXPECT_NEAR(b.integral(), rest - 0.2 * 0.02, 1e-15);
  EXPECT_NEAR(b.velocity(), ((g.kp + 1.0) * -0.1 + g.ki * (rest - 0.1 * 0.02) - 5.0) / g.damping_ns_per_m, 1e-15);
}

// In contact the press into the surface is held to max_press_rate / k̂_e: 1.5 N per tick on a
// surface read as 20 000 N/m (a touch too stiff to resolve), which the force stop catches
// within a tick; on a soft surface the approach speed binds as before. Away: unchanged.
TEST(VariableStiffnessAdmittance, InContactThePressIsHeldToAForceRateOverTheMeasuredStiffness) {
  ForceGains g;  // the tuned gains: far past either limit when pressing 15 N short of f_d
  g.kp = 3.857;
  g.ki = 13.29;
  g.kd = 0.0;
  g.damping_ns_per_m = 54.26;
  ForceControlConfig fc;
  fc.desired_force_n = -25.0;
  ASSERT_DOUBLE_EQ(fc.max_press_rate_n_per_s, 75.0);
  ASSERT_DOUBLE_EQ(fc.stiffness_estimation.max_n_per_m, 20000.0);
  VariableStiffnessAdmittance stiff(g, fc);
  EXPECT_DOUBLE_EQ(stiff.step(-10.0, 0.02), 75.0 / 20000.0);  // touches unresolved: read as 20 000 N/m
  EXPECT_TRUE(stiff.touched());
  EXPECT_TRUE(stiff.limited());
  EXPECT_DOUBLE_EQ(stiff.step(-10.0, 0.02), 0.00375);
  EXPECT_DOUBLE_EQ(stiff.step(-40.0, 0.02), -0.05);  // the retract limit is untouched
  ForceControlConfig soft_fc = fc;
  soft_fc.stiffness_estimation.max_n_per_m = 600.0;
  soft_fc.stiffness_estimation.initial_n_per_m = 600.0;
  VariableStiffnessAdmittance soft(g, soft_fc);
  EXPECT_DOUBLE_EQ(soft.step(-10.0, 0.02), 0.02);  // 75 / 600 N/m is above the approach speed
  ForceControlConfig off = fc;
  off.max_press_rate_n_per_s = 0.0;
  VariableStiffnessAdmittance unlimited(g, off);
  EXPECT_DOUBLE_EQ(unlimited.step(-10.0, 0.02), 0.02);
}

// From 0.2 m above a 1-D spring behind a command delay (the robot plays x_c one
// latency later), the probe touches at no more than the limit and the first
// force peak stays ≤ 1.5·|f_d| — soft and stiff springs, short and long latencies —
// when, at first touch, the queued approach is discarded (the Session's brake:
// the robot stops where it is) and contact is detected on the unfiltered force.
TEST(VariableStiffnessAdmittance, LongApproachTouchesAtTheLimitWithoutAFirstPeak) {
  ForceGains g;  // one fixed set: loop gain k_e·(k_p + 1)/b of 0.4–4 s⁻¹ over the range
  g.kp = 1.0;
  g.ki = 4.0;
  g.kd = 0.0;
  g.damping_ns_per_m = 1500.0;
  const ForceControlConfig fc;
  for (const double k_e : {300.0, 3000.0}) {
    for (const int delay_ticks : {1, 3, 6}) {
      VariableStiffnessAdmittance a(g, fc);
      FtFilter filter(FtFilterConfig{});
      std::vector<double> x_c(delay_ticks + 1, 0.0);  // x_c history: the robot is delay_ticks behind
      const double x_e = 0.2, dt = 0.02;
      double x = 0.0, x_prev = 0.0, touch_speed = -1.0, peak = 0.0;
      for (int k = 0; k < 2000; ++k) {
        const double f = x > x_e ? -k_e * (x - x_e) : 0.0;
        if (touch_speed < 0 && x > x_e) touch_speed = (x - x_prev) / dt;
        if (x > x_e) peak = std::max(peak, -f);
        Wrench w;
        w.force.z() = f;
        const double v = a.step(filter.step(w, dt).force.z(), dt, f);
        if (a.touched()) std::fill(x_c.begin(), x_c.end(), x);  // brake: the queue is discarded
        std::rotate(x_c.rbegin(), x_c.rbegin() + 1, x_c.rend());
        x_c[0] = x_c[1] + v * dt;
        x_prev = x;
        x = x_c[delay_ticks];
      }
      EXPECT_GT(touch_speed, 0.0) << k_e << " " << delay_ticks;
      EXPECT_LE(touch_speed, 0.02 + 1e-12) << k_e << " " << delay_ticks;
      EXPECT_LE(peak, 1.5 * 5.0) << k_e << " " << delay_ticks;
      EXPECT_NEAR(x > x_e ? k_e * (x - x_e) : 0.0, 5.0, 0.01) << k_e << " " << delay_ticks;
      EXPECT_LE(peak, 6.5) << k_e << " " << delay_ticks;  // 4.5 N at the brake, then the reaction
    }
  }
}

// The touch on a stiff spring, the arm stopping at the brake (its force then is the
// peak): the approach ends on the force at the tick's end, and with touch_force_limit_n
// a tick early, so that over every phase of the contact within a tick the touch stays
// below the limit plus the first partial tick's rise (7.5 N for 7 N on 10 000 N/m, where
// a tick of approach is 4 N); without the limit it reaches contact_on + a tick, 8.5 N.
// On 300 N/m (0.12 N a tick) the limit changes nothing. touches() foretells touched().
double touch_peak(double k_e, double phase, double limit_n, double coast_s = 0.0, double touch_stiffness = 0.0,
                  double touch_peak_n = 0.0) {
  ForceGains g;
  g.kp = 1.0;
  g.ki = 4.0;
  g.damping_ns_per_m = 1500.0;
  ForceControlConfig fc;
  fc.touch_force_limit_n = limit_n;
  fc.brake_coast_s = coast_s;
  fc.touch_stiffness_n_per_m = touch_stiffness;
  fc.touch_peak_n = touch_peak_n;
  VariableStiffnessAdmittance a(g, fc);
  const double dt = 0.02, v = fc.approach_speed_m_s(dt), D = v * dt;
  const double x_s = 0.01 + D * (1.0 - phase);  // the contact `phase` of a tick before a tick's end
  double x = 0.0;
  for (int k = 0; k < 5000; ++k) {
    double mean = 0.0, end = 0.0;
    for (int i = 1; i <= 200; ++i) {  // the tick's records
      const double xi = x + D * i / 200.0;
      end = xi > x_s ? k_e * (xi - x_s) : 0.0;
      mean += end / 200.0;
    }
    x += D;
    const bool foretold = a.touches(-end);
    a.step(-mean, dt, -mean, -end);
    EXPECT_EQ(foretold, a.touched()) << k;
    if (a.touched()) return end + (coast_s / dt) * k_e * D;  // braked: the arm goes on for coast_s
  }
  return -1.0;
}

TEST(VariableStiffnessAdmittance, TheTouchStaysNearItsLimitOnStiffSpringsWhateverThePhase) {
  double worst_on = 0.0, worst_off = 0.0;
  for (double phase = 0.01; phase < 1.0; phase += 0.01) {
    const double on = touch_peak(10000.0, phase, 7.0), off = touch_peak(10000.0, phase, 0.0);
    ASSERT_GT(on, 0.0);
    worst_on = std::max(worst_on, on);
    worst_off = std::max(worst_off, off);
    EXPECT_DOUBLE_EQ(touch_peak(300.0, phase, 7.0), touch_peak(300.0, phase, 0.0)) << phase;
    EXPECT_GT(touch_peak(300.0, phase, 7.0), 4.5);
  }
  EXPECT_LE(worst_on, 7.5 + 1e-9);
  EXPECT_GT(worst_off, 8.0);  // what the limit is for
  EXPECT_LE(worst_off, 8.5 + 1e-9);
}

// An arm that goes on 30 ms after the brake (the speed channel: its delay and deceleration):
// the early touch looks as far ahead, (1 + coast/T) ticks, and holds 5000 N/m (2 N a tick, 3 N
// of coast) within 7.5 N over every phase, where looking one tick ahead reaches 9 N.
TEST(VariableStiffnessAdmittance, TheEarlyTouchLooksAheadByTheBrakesCoast) {
  double worst = 0.0, worst_blind = 0.0;
  for (double phase = 0.01; phase < 1.0; phase += 0.01) {
    worst = std::max(worst, touch_peak(5000.0, phase, 7.0, 0.03));
    // the same coast, but a controller that does not know it (coast 0 in its config)
    worst_blind = std::max(worst_blind, touch_peak(5000.0, phase, 7.0, 0.0) + 1.5 * 5000.0 * 0.0004);
  }
  EXPECT_LE(worst, 7.5 + 1e-9);
  EXPECT_GT(worst_blind, 8.5);
}

// With the touch's bound (touch_stiffness_n_per_m, touch_peak_n) the approach is no faster than
// (P − L/(2 + c)) / ((1 + c)·k·T) with c the coast in ticks: for 7 N, 7.5 N and 10 000 N/m at
// 50 Hz the configured 20 mm/s on TT (no coast) and 11 mm/s behind 30 ms of coast. The worst
// touch over every phase, on every spring up to that stiffness and every coast, is then the peak
// itself: the bound is the early touch's worst case, not a margin. Without it the speed channel's
// coast makes 12 N of the same touch (as DeploySpeedHil measured on 10 000 N/m).
TEST(VariableStiffnessAdmittance, TheTouchsBoundHoldsTheWorstTouchToItsPeak) {
  ForceControlConfig fc;
  fc.touch_force_limit_n = 7.0;
  fc.touch_stiffness_n_per_m = 10000.0;
  fc.touch_peak_n = 7.5;
  EXPECT_DOUBLE_EQ(fc.approach_speed_m_s(0.02), 0.02);
  fc.brake_coast_s = 0.03;
  EXPECT_NEAR(fc.approach_speed_m_s(0.02), 0.011, 1e-12);
  fc.touch_peak_n = 7.0;
  EXPECT_NEAR(fc.approach_speed_m_s(0.02), 0.01, 1e-12);
  fc.touch_peak_n = 7.5;
  fc.touch_stiffness_n_per_m = 0.0;
  EXPECT_DOUBLE_EQ(fc.approach_speed_m_s(0.02), 0.02);  // off
  for (const double coast : {0.0, 0.01, 0.03, 0.06}) {
    double worst_stiffest = 0.0;
    for (const double k : {300.0, 2500.0, 5000.0, 10000.0})
      for (double phase = 0.01; phase < 1.0; phase += 0.01) {
        const double peak = touch_peak(k, phase, 7.0, coast, 10000.0, 7.5);
        ASSERT_GT(peak, 0.0) << k << " " << phase;
        EXPECT_LE(peak, 7.5 + 1e-9) << k << " " << coast << " " << phase;
        if (k == 10000.0) worst_stiffest = std::max(worst_stiffest, peak);
      }
    EXPECT_GT(worst_stiffest, 7.3) << coast;  // tight: the bound is the worst case
  }
  double unbounded = 0.0;
  for (double phase = 0.01; phase < 1.0; phase += 0.01)
    unbounded = std::max(unbounded, touch_peak(10000.0, phase, 7.0, 0.03));
  EXPECT_GT(unbounded, 11.5);
}

}  // namespace
}  // namespace hrcscan

namespace hrcscan {
namespace {

// A 1-D spring behind `delay_ticks` of command delay (as LongApproach above: the robot
// plays x_c delay_ticks + 1 ticks after it is computed, counting the tick the force is
// read in); returns the true contact force from the touch on.
std::vector<double> spring_run(const ForceGains& g, double k_e, int delay_ticks, int reference_ticks, int extra_ticks,
                               int ticks, double* stiffness_estimate = nullptr) {
  VariableStiffnessAdmittance a(g, ForceControlConfig{}, reference_ticks, extra_ticks, FtFilterConfig{});
  FtFilter filter(FtFilterConfig{});
  std::vector<double> x_c(delay_ticks + 1, 0.0);
  const double x_e = 0.01, dt = 0.02;
  double x = 0.0;
  std::vector<double> after_touch;
  for (int k = 0; k < ticks; ++k) {
    const double f = x > x_e ? -k_e * (x - x_e) : 0.0;
    if (!after_touch.empty() || a.in_contact()) after_touch.push_back(-f);
    Wrench w;
    w.force.z() = f;
    const double v = a.step(filter.step(w, dt).force.z(), dt, f);
    if (a.touched()) std::fill(x_c.begin(), x_c.end(), x);
    std::rotate(x_c.rbegin(), x_c.rbegin() + 1, x_c.rend());
    x_c[0] = x_c[1] + v * dt;
    x = x_c[delay_ticks];
  }
  if (stiffness_estimate) *stiffness_estimate = a.stiffness_estimate();
  return after_touch;
}

// The Smith predictor's closed form: with the surface's stiffness measured at the touch
// (a linear spring: exactly), the loop behind 6 ticks with the 5 beyond the reference
// compensated is the loop behind 1 tick, force for force from the touch on, 5 ticks later
// (what the robot has not yet played no controller can hasten) — and the same gains
// uncompensated behind 6 ticks ring.
TEST(DeadTimeCompensation, SixTicksBehindBehaveAsOne) {
  ForceGains g;  // loop gain k_e(k_p + 1)/b 8 s⁻¹ on 3000 N/m: settled behind one tick, unstable behind six
  g.kp = 3.857;
  g.ki = 13.29;
  g.kd = 0.0;
  g.damping_ns_per_m = 1800.0;
  for (const double k_e : {600.0, 3000.0}) {
    double k_hat = 0.0;
    const std::vector<double> reference = spring_run(g, k_e, 1, 2, 0, 1500, &k_hat);
    EXPECT_NEAR(k_hat, k_e, 1e-6 * k_e);
    const std::vector<double> compensated = spring_run(g, k_e, 6, 2, 5, 1500);
    const std::vector<double> uncompensated = spring_run(g, k_e, 6, 2, 0, 1500);
    ASSERT_GT(reference.size(), 1000u);
    const std::size_t n = std::min(reference.size(), compensated.size() - 5);
    for (std::size_t i = 0; i < n; ++i) ASSERT_NEAR(compensated[i + 5], reference[i], 1e-9) << k_e << " tick " << i;
    for (std::size_t i = 0; i < 5; ++i) ASSERT_EQ(compensated[i], compensated[0]);  // held at the brake
    EXPECT_NEAR(reference.back(), 5.0, 1e-3) << k_e;
    if (k_e < 3000.0) continue;
    // Uncompensated: still swinging by more than a newton at the end.
    const auto [lo, hi] = std::minmax_element(uncompensated.end() - 100, uncompensated.end());
    EXPECT_GT(*hi - *lo, 1.0) << k_e;
  }
}

// Off (extra_ticks 0) it is the paper's law, bit for bit; a brake restarts it.
TEST(DeadTimeCompensation, OffIsThePapersLaw) {
  ForceGains g;
  g.kp = 1.0;
  g.ki = 4.0;
  g.kd = 0.0;
  g.damping_ns_per_m = 1500.0;
  VariableStiffnessAdmittance plain(g, ForceControlConfig{});
  VariableStiffnessAdmittance off(g, ForceControlConfig{}, 2, 0, FtFilterConfig{});
  for (int k = 0; k < 300; ++k) {
    const double f = k < 50 ? 0.0 : -0.2 * (k - 50);
    ASSERT_EQ(plain.step(f, 0.02, f), off.step(f, 0.02, f));
    ASSERT_EQ(off.latency_correction(), 0.0);
  }
}

TEST(DeadTimeCompensator, PredictsTheForceInFlight) {
  // No filter, 1 tick reference, 3 extra: the correction is −k̂·(x_c(k−1) − x_c(k−4)).
  DeadTimeCompensator c(1, 3, FtFilterConfig{FtFilterType::kNone, 2.0, 10});
  const double xs[] = {0.0, 0.001, 0.003, 0.006, 0.010, 0.015};
  const double expected[] = {0.0, -1.0, -3.0, -6.0, -9.0, -12.0};  // k̂ = 1000 N/m
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(c.step(xs[k], 1000.0, 0.02), expected[k], 1e-12) << k;
  c.restart(0.015);
  EXPECT_NEAR(c.step(0.015, 1000.0, 0.02), 0.0, 1e-15);  // nothing in flight
  EXPECT_NEAR(c.step(0.016, 1000.0, 0.02), -1.0, 1e-12);
  DeadTimeCompensator off(2, 0, FtFilterConfig{});
  EXPECT_FALSE(off.enabled());
  EXPECT_EQ(off.step(0.01, 1000.0, 0.02), 0.0);
}

}  // namespace
}  // namespace hrcscan
