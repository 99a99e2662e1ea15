// The force loop's stability margins (core/control/force_loop_margin.hpp, issue 22 item 5):
// against closed forms (a delayed integrator, continuous and discrete; a P law on a spring
// behind a delay; the tick's reading of a TT-played target), and against the controller
// itself — VariableStiffnessAdmittance and FtFilter, run in closed loop on a simulated
// spring behind a TT-style playback (its own event queue, not the model's formula): a
// margin below 1 diverges, above 1 converges.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <deque>
#include <vector>

#include "core/control/force_loop_margin.hpp"
#include "core/control/ft_filter.hpp"
#include "core/control/variable_stiffness_admittance.hpp"

namespace hrcscan {
namespace {

// L(z) = K·T·z^−N / (1 − z^−1): a discrete integrator behind N ticks.
DiscreteLoop delayed_integrator(double K, double T, int N) {
  DiscreteLoop l;
  l.period_s = T;
  l.num.assign(static_cast<std::size_t>(N) + 1, 0.0);
  l.num[static_cast<std::size_t>(N)] = K * T;
  l.den = {1.0, -1.0};
  return l;
}

// Its closed forms: arg L = −π/2 + ωT/2 − NωT, |L| = K·T / (2 sin(ωT/2)).
struct IntegratorForms {
  double w180, gain_margin, wc, phase_margin_deg;
};
IntegratorForms integrator_forms(double K, double T, int N) {
  IntegratorForms f;
  f.w180 = M_PI / (2.0 * T * (N - 0.5));
  f.gain_margin = 2.0 * std::sin(f.w180 * T / 2.0) / (K * T);
  f.wc = 2.0 / T * std::asin(K * T / 2.0);
  f.phase_margin_deg = 90.0 - f.wc * T * (N - 0.5) * 180.0 / M_PI;
  return f;
}

TEST(ForceLoopMargin, DelayedIntegratorMatchesTheDiscreteAndContinuousClosedForms) {
  // K/s·e^{−sτ}: ω_180 = π/(2τ), gain margin π/(2Kτ); sampled at T = 1 ms with τ = N·T the
  // discrete loop's own closed form holds exactly, the continuous one to O(T/τ).
  for (const double K : {0.5, 2.0, 10.0}) {
    const double T = 1e-3;
    const int N = 100;
    const LoopMargins m = loop_margins(delayed_integrator(K, T, N));
    const IntegratorForms f = integrator_forms(K, T, N);
    EXPECT_NEAR(m.gain_margin, f.gain_margin, 1e-6 * f.gain_margin) << "K " << K;
    EXPECT_NEAR(2.0 * M_PI * m.phase_crossover_hz, f.w180, 1e-6 * f.w180);
    EXPECT_NEAR(m.phase_margin_deg, f.phase_margin_deg, 1e-5);
    EXPECT_NEAR(2.0 * M_PI * m.gain_crossover_hz, f.wc, 1e-6 * f.wc);
    const double tau = N * T;
    EXPECT_NEAR(m.gain_margin, M_PI / (2.0 * K * tau), 0.01 * M_PI / (2.0 * K * tau));
    EXPECT_NEAR(2.0 * M_PI * m.phase_crossover_hz, M_PI / (2.0 * tau), 0.01 * M_PI / (2.0 * tau));
    // Stable exactly when the margin exceeds 1 (here for K < π/(2τ) ≈ 15.7 s⁻¹).
    EXPECT_EQ(m.stable, m.gain_margin > 1.0);
    EXPECT_TRUE(m.stable);
    EXPECT_NEAR(m.delay_margin_s, m.phase_margin_deg * M_PI / 180.0 / (2.0 * M_PI * m.gain_crossover_hz), 1e-12);
  }
}

TEST(ForceLoopMargin, AnUnstableIntegratorReportsTheFactorToStability) {
  // K = 40 s⁻¹ behind 0.1 s: the margin is the same closed form, below 1, and the loop
  // scaled by it sits on the boundary (spectral radius 1).
  const double K = 40.0, T = 1e-3;
  const int N = 100;
  const DiscreteLoop loop = delayed_integrator(K, T, N);
  const LoopMargins m = loop_margins(loop);
  const IntegratorForms f = integrator_forms(K, T, N);
  EXPECT_FALSE(m.stable);
  EXPECT_GT(m.spectral_radius, 1.0);
  EXPECT_NEAR(m.gain_margin, f.gain_margin, 1e-6 * f.gain_margin);
  EXPECT_LT(closed_loop_spectral_radius(loop, 0.999 * m.gain_margin), 1.0);
  EXPECT_GT(closed_loop_spectral_radius(loop, 1.001 * m.gain_margin), 1.0);
}

TEST(ForceLoopMargin, ALoopUnstableAtSmallGainReportsItsLowerMargin) {
  // PI with its zero k_i/(k_p + 1) above the filter's pole: for a small loop gain g the two
  // slow roots of s² + gK[(k_p + 1)s + k_i](1 − s(τ_f + τ)) have the damping
  // gK[(k_p + 1) − k_i(τ_f + τ)], negative here (2.34 − 32.2·(0.080 + 0.02) < 0): unstable
  // at small g, stable at g = 1 (the spring's damper adds lead), unstable again at large g.
  ForceLoopModel m;
  m.kp = 1.34;
  m.ki = 32.2;
  m.kd = 0.0;
  m.damping_ns_per_m = 23.0;
  m.command_latency_s = 0.02;
  m.contact_stiffness_n_per_m = 3000.0;
  m.contact_damping_ns_per_m = 40.0;
  ASSERT_LT((m.kp + 1.0) - m.ki * (1.0 / (2.0 * M_PI * m.filter.cutoff_hz) + m.command_latency_s), 0.0);
  const DiscreteLoop loop = force_loop(m);
  const LoopMargins lm = loop_margins(loop);
  ASSERT_TRUE(lm.stable);
  EXPECT_GT(lm.gain_margin, 1.0);
  ASSERT_GT(lm.lower_gain_margin, 0.0);
  EXPECT_LT(lm.lower_gain_margin, 1.0);
  EXPECT_LT(closed_loop_spectral_radius(loop, 1.001 * lm.lower_gain_margin), 1.0);
  EXPECT_GT(closed_loop_spectral_radius(loop, 0.999 * lm.lower_gain_margin), 1.0);
  EXPECT_LT(closed_loop_spectral_radius(loop, 0.999 * lm.gain_margin), 1.0);
  EXPECT_GT(closed_loop_spectral_radius(loop, 1.001 * lm.gain_margin), 1.0);
}

// The model of a P law (k_i = k_d = 0, no filter) on a spring k behind a whole number of
// ticks N, read once per tick at its end (ft_period = T): the reading is k·x_c(k − N), so
// L(z) = k(k_p + 1)/b · T z^−N/(1 − z^−1), the delayed integrator with K = k(k_p + 1)/b.
ForceLoopModel p_on_spring(double kp, double b, double k, int N, double T) {
  ForceLoopModel m;
  m.period_s = T;
  m.kp = kp;
  m.ki = 0.0;
  m.kd = 0.0;
  m.damping_ns_per_m = b;
  m.filter.type = FtFilterType::kNone;
  m.command_latency_s = N * T;
  m.ft_period_s = T;
  m.contact_stiffness_n_per_m = k;
  return m;
}

TEST(ForceLoopMargin, PControllerOnASpringBehindADelay) {
  for (const int N : {1, 3, 6}) {
    for (const double k : {500.0, 3000.0}) {
      const double kp = 0.5, b = 400.0, T = 0.02;
      const LoopMargins m = loop_margins(force_loop(p_on_spring(kp, b, k, N, T)));
      const double K = k * (kp + 1.0) / b;
      const IntegratorForms f = integrator_forms(K, T, N);
      EXPECT_NEAR(m.gain_margin, f.gain_margin, 1e-6 * f.gain_margin) << "N " << N << " k " << k;
      EXPECT_NEAR(2.0 * M_PI * m.phase_crossover_hz, f.w180, 1e-6 * f.w180);
      EXPECT_EQ(m.stable, f.gain_margin > 1.0);
    }
  }
}

TEST(ForceLoopMargin, TheTickReadsTheMeanOfItsRecordsOfTheInterpolatedTarget) {
  // 20 records a tick, latency N·T: record i of 20 sees x_c(k−N−1) + (i/20)·(x_c(k−N) − x_c(k−N−1)).
  ForceLoopModel m = p_on_spring(0.0, 100.0, 1000.0, 3, 0.02);
  m.ft_period_s = 0.001;
  m.contact_damping_ns_per_m = 40.0;
  const std::vector<double> w = reading_weights(m);
  const double M = 20.0, k = 1000.0, c = 40.0, T = 0.02;
  ASSERT_GE(w.size(), 5u);
  EXPECT_EQ(w[0], 0.0);
  EXPECT_NEAR(w[3], k * (M + 1) / (2 * M) + c / T, 1e-9);
  EXPECT_NEAR(w[4], k * (M - 1) / (2 * M) - c / T, 1e-9);
  double sum = 0.0;
  for (const double x : w) sum += x;
  EXPECT_NEAR(sum, k, 1e-9);  // at rest the reading is k·x
  // Linear interpolation reproduces a ramp: the weights' centroid is the mean record's age,
  // (L − mean t)/T = L/T + 1/2 − 1/(2M) ticks, for any latency (whole ticks or not).
  m.contact_damping_ns_per_m = 0.0;
  for (const double ticks : {1.0, 3.0, 3.5, 5.25}) {
    m.command_latency_s = ticks * T;
    const std::vector<double> p = reading_weights(m);
    double centroid = 0.0, total = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      centroid += static_cast<double>(i) * p[i];
      total += p[i];
    }
    EXPECT_NEAR(total, k, 1e-9);
    EXPECT_NEAR(centroid / total, ticks + 0.5 - 1.0 / (2.0 * M), 1e-9) << ticks << " ticks";
  }
}

TEST(ForceLoopMargin, RejectsAModelOutOfItsDomain) {
  ForceLoopModel m;
  m.damping_ns_per_m = 0.0;
  EXPECT_THROW(force_loop(m), std::invalid_argument);
  ControllerConfig c;
  c.target_base = TargetBase::kCurrentPose;
  EXPECT_THROW(force_loop_model(ForceGains{}, c, 0.1, 0.001, 1000.0, 0.0, 0.0), std::invalid_argument);
}

TEST(ForceLoopMargin, AgreesWithThePinnedOneDimensionalSpringVerdicts) {
  // tests/unit/test_variable_stiffness_admittance.cpp: the paper's gains behind the 2 Hz
  // filter, the robot tracking x_c exactly (the reading is k·x_c(k − 1): latency 0, one record
  // a tick), settle on 500 and 2000 N/m at 20 ms and on all three at 1 ms; 10 000 N/m
  // limit-cycles at 20 ms (DESIGN.md: the derivative at the 25 Hz Nyquist rate).
  struct Verdict {
    double k, T;
    bool stable;
  };
  for (const Verdict v : {Verdict{500, 0.02, true}, Verdict{2000, 0.02, true}, Verdict{10000, 0.02, false},
                          Verdict{500, 0.001, true}, Verdict{2000, 0.001, true}, Verdict{10000, 0.001, true}}) {
    ForceLoopModel m;  // the paper's gains, the default filter
    m.period_s = v.T;
    m.ft_period_s = v.T;
    m.command_latency_s = 0.0;
    m.contact_stiffness_n_per_m = v.k;
    const LoopMargins lm = loop_margins(force_loop(m));
    EXPECT_EQ(lm.stable, v.stable) << v.k << " N/m at " << v.T << " s: margin " << lm.gain_margin;
    EXPECT_EQ(lm.gain_margin > 1.0, v.stable) << v.k << " N/m at " << v.T << " s";
    if (!v.stable) {
      EXPECT_NEAR(lm.phase_crossover_hz, 0.5 / v.T, 1e-6);  // it rings at Nyquist
      EXPECT_NEAR(lm.dominant_pole_hz, 0.5 / v.T, 1e-6);
    }
  }
}

// ---------------------------------------------------------------------------------------
// The controller itself in closed loop: VariableStiffnessAdmittance (Eq. 37 as it runs) and
// FtFilter at T, a TT playback (targets due at their send time + L, each reached linearly
// over the period before it, a target not yet sent not played), 1 ms F/T records of a
// spring-damper averaged over the tick. Linear everywhere (no contact loss, no speed limits).

struct Case {
  GainSet gains;
  double latency_s;
  double k, c;
  FtFilterConfig filter;
};

struct Trajectory {
  double early_rms_n = 0.0;    ///< |f − f_d| RMS over 5–10 s
  double late_rms_n = 0.0;     ///< over the last 5 s
  bool blew_up = false;        ///< |f − f_d| passed 1e30 N (the run ended there)
  double ring_hz = 0.0;        ///< sign changes of f − f_d over the later half (at most 5 s), as Hz
  double ring_window_s = 0.0;  ///< the span they were counted over
};

double ring_frequency(const std::vector<double>& e, double T) {
  const std::size_t n = std::min<std::size_t>(e.size() / 2, 250);  // the later half: past the start-up
  if (n < 3) return 0.0;
  int changes = 0;
  for (std::size_t i = e.size() - n + 1; i < e.size(); ++i) changes += (e[i] < 0.0) != (e[i - 1] < 0.0);
  return changes / 2.0 / (static_cast<double>(n - 1) * T);
}

Trajectory run_closed_loop(const Case& cs, double duration_s) {
  const double T = 0.02, dt = 0.001, f_d = -5.0;
  ForceControlConfig fc;
  fc.desired_force_n = f_d;
  fc.max_approach_speed_m_s = 0.0;  // the law of Eq. (37) throughout, no guarded approach
  fc.max_retract_speed_m_s = 0.0;
  fc.integral_limit_ns = 0.0;
  ForceGains g{cs.gains};
  VariableStiffnessAdmittance law(g, fc);
  FtFilter filter(cs.filter);
  struct Point {
    double due, x;
  };
  std::deque<Point> queue;
  double x_prev = 0.0, due_prev = -1.0, x = 0.0, x_last = 0.0, x_c = 0.0;
  const int records = static_cast<int>(std::lround(T / dt));
  const long ticks = std::lround(duration_s / T);
  double early = 0.0, late = 0.0;
  int n_early = 0, n_late = 0;
  double reading = 0.0;  // the last tick's mean (N, as the sensor reads: pressing negative)
  std::vector<double> history;
  for (long j = 0; j < ticks; ++j) {
    const double t = static_cast<double>(j) * T;
    // The tick: filter the reading, step the law, send the target.
    Wrench w;
    w.force.z() = reading;
    const double f_e = filter.step(w, T).force.z();
    const double v = law.step(f_e, T);
    x_c += v * T;
    queue.push_back({t + cs.latency_s, x_c});
    const double e = reading - f_d;
    if (!(std::abs(e) < 1e30)) {  // linear: let it grow long enough to count its ring
      Trajectory blown;
      blown.blew_up = true;
      blown.ring_hz = ring_frequency(history, T);
      blown.ring_window_s = std::min<std::size_t>(history.size() / 2, 250) * T;
      return blown;
    }
    history.push_back(e);
    if (t >= 5.0 && t < 10.0) early += e * e, ++n_early;
    if (t >= duration_s - 5.0) late += e * e, ++n_late;
    // The physics until the next tick: the playback's set-point, a record per ms.
    double sum = 0.0;
    for (int i = 1; i <= records; ++i) {
      const double tau = t + i * dt;
      while (!queue.empty() && queue.front().due <= tau + 1e-12) {
        x_prev = queue.front().x;
        due_prev = queue.front().due;
        queue.pop_front();
      }
      if (queue.empty()) {
        x = x_prev;
      } else {
        const double begin = std::max(due_prev, queue.front().due - T);
        const double s = tau <= begin ? 0.0 : std::clamp((tau - begin) / (queue.front().due - begin), 0.0, 1.0);
        x = x_prev + s * (queue.front().x - x_prev);
      }
      const double xdot = (x - x_last) / dt;
      x_last = x;
      sum += -(cs.k * x + cs.c * xdot);  // the environment on the tool: pressing reads negative
    }
    reading = sum / records;
  }
  Trajectory tr;
  tr.early_rms_n = std::sqrt(early / std::max(1, n_early));
  tr.late_rms_n = std::sqrt(late / std::max(1, n_late));
  tr.ring_hz = ring_frequency(history, T);
  tr.ring_window_s = std::min<std::size_t>(history.size() / 2, 250) * T;
  return tr;
}

LoopMargins model_margins(const Case& cs) {
  ForceLoopModel m;
  m.period_s = 0.02;
  m.kp = cs.gains.kp;
  m.ki = cs.gains.ki;
  m.kd = cs.gains.kd;
  m.damping_ns_per_m = cs.gains.damping_ns_per_m;
  m.filter = cs.filter;
  m.command_latency_s = cs.latency_s;
  m.ft_period_s = 0.001;
  m.contact_stiffness_n_per_m = cs.k;
  m.contact_damping_ns_per_m = cs.c;
  return loop_margins(force_loop(m));
}

TEST(ForceLoopMargin, PredictsWhetherTheControllerDivergesOnADelayedSpring) {
  FtFilterConfig lp2;  // the default 2 Hz low-pass
  FtFilterConfig none;
  none.type = FtFilterType::kNone;
  const GainSet paper{};                             // k_p 0.08, k_i 0.1, k_d 0.3, b 100
  const GainSet pi{0.5, 2.0, 0.0, 400.0, 0.0, 0.0};  // a PI law
  const GainSet pid{3.0, 0.8, 0.09, 115.0, 0.0, 0.0};
  const std::vector<Case> cases = {
      {pi, 0.04, 1000.0, 0.0, lp2},
      {pi, 0.04, 3000.0, 0.0, lp2},
      {pi, 0.10, 3000.0, 0.0, lp2},
      {pi, 0.20, 3000.0, 0.0, lp2},
      {pi, 0.12, 1000.0, 40.0, none},
      {pi, 0.3, 3000.0, 40.0, none},
      {pid, 0.04, 2000.0, 40.0, lp2},
      {pid, 0.06, 3000.0, 40.0, lp2},
      {pid, 0.03, 600.0, 0.0, lp2},
      {pid, 0.10, 3000.0, 0.0, lp2},
      {paper, 0.02, 300.0, 0.0, lp2},
      {paper, 0.02, 3000.0, 0.0, none},
      // near the boundary, both sides
      {pi, 0.06, 3000.0, 0.0, lp2},
      {pi, 0.08, 3000.0, 0.0, lp2},
      {pid, 0.03, 2000.0, 40.0, lp2},
      {pid, 0.05, 2000.0, 40.0, lp2},
      {pid, 0.04, 3000.0, 40.0, lp2},
      {pid, 0.035, 3000.0, 40.0, lp2},
      {paper, 0.02, 500.0, 0.0, none},
      {paper, 0.02, 250.0, 0.0, none},
      {pi, 0.12, 3000.0, 0.0, lp2},
      {pi, 0.10, 3000.0, 0.0, lp2},
      {paper, 0.02, 800.0, 0.0, none},
      {paper, 0.02, 650.0, 0.0, none},
  };
  int below = 0, above = 0, rings_checked = 0;
  for (const Case& cs : cases) {
    const LoopMargins lm = model_margins(cs);
    const double gm = lm.gain_margin;
    // Clear of the boundary only: within ±10 % of 1 the 60 s run may not yet tell.
    if (std::abs(gm - 1.0) < 0.1) continue;
    const Trajectory tr = run_closed_loop(cs, 60.0);
    std::printf(
        "  kp %.3g ki %.3g kd %.3g b %.4g, L %.3f s, k %.0f N/m, c %.0f N·s/m: margin %.3f, RMS 5-10 s %.3g N, "
        "last 5 s %.3g N%s, rings at %.3g Hz (dominant pole %.3g Hz)\n",
        cs.gains.kp, cs.gains.ki, cs.gains.kd, cs.gains.damping_ns_per_m, cs.latency_s, cs.k, cs.c, gm, tr.early_rms_n,
        tr.late_rms_n, tr.blew_up ? " (blew up)" : "", tr.ring_hz, lm.dominant_pole_hz);
    if (gm < 1.0) {
      ++below;
      EXPECT_TRUE(tr.blew_up || tr.late_rms_n > 10.0 * tr.early_rms_n)
          << "margin " << gm << " at " << cs.latency_s << " s, k " << cs.k << ": expected to diverge";
      // ... at the frequency of the closed loop's dominant pole (counted over 5 periods at least).
      if (tr.ring_window_s * lm.dominant_pole_hz >= 5.0) {
        ++rings_checked;
        EXPECT_NEAR(tr.ring_hz, lm.dominant_pole_hz, 0.05 * lm.dominant_pole_hz + 0.1)
            << "margin " << gm << " at " << cs.latency_s << " s, k " << cs.k;
      }
    } else {
      ++above;
      EXPECT_FALSE(tr.blew_up);
      EXPECT_LT(tr.late_rms_n, 0.1 * tr.early_rms_n + 1e-6)
          << "margin " << gm << " at " << cs.latency_s << " s, k " << cs.k << ": expected to converge";
    }
  }
  // Both sides of the boundary are exercised.
  EXPECT_GE(below, 3);
  EXPECT_GE(above, 3);
  EXPECT_GE(rings_checked, 3);
}

}  // namespace
}  // namespace hrcscan
