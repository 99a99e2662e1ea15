// The latency fits (identification/latency_fit.hpp) against closed forms: a
// step commanded at s is reached linearly during [s + d − t, s + d]; a ramp of
// constant speed a, streamed every t, is followed at a·(τ − d); noise averages out.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "identification/latency_fit.hpp"

namespace hrcscan::identification {
namespace {

constexpr double kT = 0.02;       // stream period
constexpr double kFrame = 0.008;  // monitor frame period

/// One joint: `n` targets sent every kT from `t0`, value f(k).
template <class F>
JointSeries stream(int n, double t0, F f) {
  JointSeries c;
  c.q.resize(n, 1);
  for (int k = 0; k < n; ++k) {
    c.t_s.push_back(t0 + k * kT);
    c.q(k, 0) = f(k);
  }
  return c;
}

/// Samples g(τ) every kFrame over [from, to), offset by `phase`.
template <class G>
JointSeries frames(double from, double to, double phase, G g) {
  JointSeries m;
  std::vector<double> v;
  for (double tau = from + phase; tau < to; tau += kFrame) {
    m.t_s.push_back(tau);
    v.push_back(g(tau));
  }
  m.q = Eigen::Map<Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
  return m;
}

/// The closed form of a step of `a` commanded at `s` (and held) behind delay d.
double step_response(double tau, double s, double d, double a) {
  return a * std::clamp((tau - (s + d - kT)) / kT, 0.0, 1.0);
}

TEST(LatencyFit, StepDelayIsRecovered) {
  const Eigen::RowVectorXd q0 = Eigen::RowVectorXd::Zero(1);
  for (const double d : {0.02, 0.063, 0.12, 0.3}) {
    const double a = 0.0175, s_step = 0.2;
    const JointSeries cmd = stream(60, 0.0, [&](int k) { return k * kT >= s_step - 1e-12 ? a : 0.0; });
    const JointSeries meas = frames(0.0, 1.2 + d, 0.0013, [&](double tau) { return step_response(tau, s_step, d, a); });
    const DelayFit fit = fit_tt_delay(cmd, q0, meas, kT);
    EXPECT_NEAR(fit.delay_s, d, 2e-5) << d;
    EXPECT_LT(fit.residual_rms, 1e-9) << d;
    EXPECT_EQ(fit.samples, meas.size());
  }
}

TEST(LatencyFit, ModelMatchesTheClosedFormsAndTheBacklog) {
  const Eigen::RowVectorXd q0 = Eigen::RowVectorXd::Constant(1, 0.5);
  // Before the first target is due the arm holds the start; each target is reached at its due time.
  const JointSeries cmd = stream(5, 1.0, [](int k) { return 0.5 + 0.01 * (k + 1); });
  const auto at = std::vector<double>{0.0, 1.1 - kT, 1.1, 1.1 + kT / 2, 1.1 + 4 * kT, 9.0};
  const Eigen::MatrixXd q = tt_model_response(cmd, q0, kT, 0.1, at);
  EXPECT_DOUBLE_EQ(q(0, 0), 0.5);
  EXPECT_DOUBLE_EQ(q(1, 0), 0.5);
  EXPECT_NEAR(q(2, 0), 0.51, 1e-12);
  EXPECT_NEAR(q(3, 0), 0.515, 1e-12);
  EXPECT_NEAR(q(4, 0), 0.55, 1e-12);
  EXPECT_NEAR(q(5, 0), 0.55, 1e-12);
  // Targets sent in a burst play one per period: due_k = max(s_k + d, due_(k−1) + t).
  JointSeries burst;
  burst.t_s = {1.0, 1.0, 1.0};
  burst.q = Eigen::Vector3d(1.0, 2.0, 3.0);
  const Eigen::MatrixXd b = tt_model_response(burst, Eigen::RowVectorXd::Zero(1), kT, 0.1, {1.1, 1.12, 1.13, 1.14});
  EXPECT_NEAR(b(0, 0), 1.0, 1e-12);
  EXPECT_NEAR(b(1, 0), 2.0, 1e-12);
  EXPECT_NEAR(b(2, 0), 2.5, 1e-12);
  EXPECT_NEAR(b(3, 0), 3.0, 1e-12);
}

TEST(LatencyFit, RampLagIsTheDelay) {
  for (const double d : {0.02, 0.12, 0.3}) {
    const double a = 0.05;  // rad/s
    RampSegment up;
    for (int k = 0; k <= 50; ++k) {
      up.command_t_s.push_back(k * kT);
      up.command_q.push_back(a * k * kT);
    }
    const JointSeries m =
        frames(0.0, 1.0 + d + 0.2, 0.003, [&](double tau) { return std::clamp(a * (tau - d), 0.0, a * 1.0); });
    up.measured_t_s = m.t_s;
    up.measured_q.assign(m.q.data(), m.q.data() + m.q.size());
    // The same ramp back down, 2 s later.
    RampSegment down;
    for (std::size_t k = 0; k < up.command_t_s.size(); ++k) {
      down.command_t_s.push_back(2.0 + up.command_t_s[k]);
      down.command_q.push_back(a * 1.0 - up.command_q[k]);
    }
    for (std::size_t i = 0; i < up.measured_t_s.size(); ++i) {
      down.measured_t_s.push_back(2.0 + up.measured_t_s[i]);
      down.measured_q.push_back(a * 1.0 - up.measured_q[i]);
    }
    const RampLagFit fit = fit_ramp_lag({up, down});
    EXPECT_NEAR(fit.lag_s, d, 1e-9) << d;
    EXPECT_LT(fit.residual_rms_s, 1e-9) << d;
    EXPECT_GT(fit.samples, 150u);
  }
}

// 1° steps up and back, 1 mrad of frame noise (seeded): the least-squares delay is within a
// fraction of a millisecond (the step's 20 ms edge carries the timing: σ_d ≈ σ·t/a/√(edge samples)).
TEST(LatencyFit, NoiseAveragesOut) {
  std::mt19937_64 rng(20261215);
  std::normal_distribution<double> noise(0.0, 0.001);
  const double d = 0.087, a = 0.0175;
  const JointSeries cmd = stream(200, 0.0, [&](int k) {
    const int phase = (k / 25) % 4;  // 0 → a → 0 → −a, 0.5 s each
    return phase == 1 ? a : phase == 3 ? -a : 0.0;
  });
  const JointSeries clean = frames(0.0, 4.0 + d, 0.0021, [](double) { return 0.0; });
  const Eigen::MatrixXd model = tt_model_response(cmd, Eigen::RowVectorXd::Zero(1), kT, d, clean.t_s);
  JointSeries meas = clean;
  for (Eigen::Index i = 0; i < meas.q.rows(); ++i) meas.q(i, 0) = model(i, 0) + noise(rng);
  const DelayFit fit = fit_tt_delay(cmd, Eigen::RowVectorXd::Zero(1), meas, kT);
  EXPECT_NEAR(fit.delay_s, d, 0.001);
  EXPECT_NEAR(fit.residual_rms, 0.001, 0.0002);  // what is left is the noise
}

TEST(LatencyFit, BadInputThrows) {
  const JointSeries cmd = stream(3, 0.0, [](int k) { return k; });
  JointSeries bad = cmd;
  bad.t_s.pop_back();
  EXPECT_THROW(fit_tt_delay(bad, Eigen::RowVectorXd::Zero(1), cmd, kT), std::invalid_argument);
  EXPECT_THROW(fit_tt_delay(cmd, Eigen::RowVectorXd::Zero(2), cmd, kT), std::invalid_argument);
  RampSegment flat{{0.0, 0.02, 0.04}, {0.0, 0.0, 0.1}, {0.01}, {0.05}};
  EXPECT_THROW(fit_ramp_lag({flat}), std::invalid_argument);
  RampSegment outside{{0.0, 0.02}, {0.0, 0.1}, {0.01}, {0.5}};
  EXPECT_THROW(fit_ramp_lag({outside}), std::invalid_argument);
}

}  // namespace
}  // namespace hrcscan::identification
