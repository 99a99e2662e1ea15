// The run summary against hand-made signals whose figures are known in closed form.

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "experiments/run/run_metrics.hpp"

namespace hrcscan::experiments {
namespace {

constexpr double kDt = 0.02;
constexpr double kPi = 3.14159265358979323846;

/// n ticks at 50 Hz, f_d = −5, f_ez = f(t), contact from t_contact on, angle a(t) (deg).
template <class F, class A>
RunTrace make_trace(long n, double t_contact, F f, A angle_deg) {
  RunTrace tr;
  for (long i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) * kDt;
    tr.push(t, f(t), -5.0, t >= t_contact ? 5.0 : 0.0, t >= t_contact ? 1.0 : 0.0, angle_deg(t) * kPi / 180.0, true);
  }
  return tr;
}

TEST(RunMetrics, ConstantAtTheDesiredForceSettlesAtFirstContact) {
  const RunTrace tr = make_trace(
      1500, 2.0, [](double t) { return t < 2.0 ? 0.0 : -5.0; }, [](double) { return 3.0; });
  const RunSummary s = summarize(tr);
  EXPECT_NEAR(s.first_contact_s, 2.0, 1e-12);
  EXPECT_NEAR(s.settling_time_s, 0.0, 1e-12);
  EXPECT_NEAR(s.steady_rms_error_n, 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(s.within_1n_fraction, 1.0);
  EXPECT_DOUBLE_EQ(s.within_2n_fraction, 1.0);
  EXPECT_DOUBLE_EQ(s.peak_force_n, 5.0);
  EXPECT_NEAR(s.mean_normal_angle_deg, 3.0, 1e-12);
  EXPECT_NEAR(s.p95_normal_angle_deg, 3.0, 1e-12);
  EXPECT_DOUBLE_EQ(s.contact_lost_fraction, 0.0);
  EXPECT_EQ(s.safety_stops, 0);
  EXPECT_NEAR(s.sim_time_s, 30.0, 1e-9);
  EXPECT_NEAR(s.scan_force_std_n, 0.0, 1e-12);
}

TEST(RunMetrics, ExponentialApproachSettlesWhenTheErrorEntersTheBand) {
  // f = −5 − 4·exp(−(t − 1)/τ) after contact at 1 s: |e| = 4·exp(−(t − 1)/τ) <= 1
  // from t − 1 = τ·ln 4 on; the first tick at or after that is the settling tick.
  const double tau = 0.7;
  const RunTrace tr = make_trace(
      1500, 1.0, [&](double t) { return t < 1.0 ? 0.0 : -5.0 - 4.0 * std::exp(-(t - 1.0) / tau); },
      [](double) { return 0.0; });
  const RunSummary s = summarize(tr);
  const double exact = tau * std::log(4.0);
  EXPECT_GE(s.settling_time_s, exact - 1e-12);
  EXPECT_LT(s.settling_time_s, exact + kDt);
  // Peak: the first contact tick, |−5 − 4| = 9.
  EXPECT_NEAR(s.peak_force_n, 9.0, 1e-12);
  EXPECT_DOUBLE_EQ(s.within_1n_fraction, 1.0);
}

TEST(RunMetrics, SettlingNeedsTheBandHeldForOneSecond) {
  // In the band on [1, 1.9) s, out at 1.9 s for one tick, then in for good:
  // the first 1 s hold starts at the tick after the excursion.
  const RunTrace tr = make_trace(
      500, 1.0, [](double t) { return std::abs(t - 1.9) < 1e-9 ? -7.0 : (t < 1.0 ? 0.0 : -5.5); },
      [](double) { return 0.0; });
  const RunSummary s = summarize(tr);
  EXPECT_NEAR(s.settling_time_s, 1.92 - 1.0, 1e-9);
  EXPECT_NEAR(s.steady_rms_error_n, 0.5, 1e-12);
}

TEST(RunMetrics, NoSettlingWhenTheHoldRunsPastTheEnd) {
  // Enters the band 0.5 s before the end: the 1 s hold cannot be verified.
  const long n = 500;  // 10 s
  const RunTrace tr = make_trace(
      n, 1.0, [](double t) { return t < 9.5 ? -8.0 : -5.0; }, [](double) { return 0.0; });
  const RunSummary s = summarize(tr);
  EXPECT_TRUE(std::isnan(s.settling_time_s));
  // Steady figures then cover everything after first contact: 25 of 450 ticks in the band.
  EXPECT_NEAR(s.within_1n_fraction, 25.0 / 450.0, 1e-12);
  EXPECT_TRUE(summary_json(s)["settling_time_s"].is_null());
}

TEST(RunMetrics, SquareWaveErrorGivesItsRmsAndBandFractions) {
  // After contact the error alternates +0.5, −1.5 N tick by tick (never settles
  // in the 1 N band for 1 s? it does not: every other tick is 1.5 N off).
  const RunTrace tr = make_trace(
      1000, 0.0,
      [](double t) {
        const long k = std::lround(t / kDt);
        return -5.0 + (k % 2 == 0 ? 0.5 : -1.5);
      },
      [](double) { return 0.0; });
  const RunSummary s = summarize(tr);
  EXPECT_TRUE(std::isnan(s.settling_time_s));
  EXPECT_NEAR(s.steady_rms_error_n, std::sqrt((0.25 + 2.25) / 2.0), 1e-12);
  EXPECT_NEAR(s.within_1n_fraction, 0.5, 1e-12);
  EXPECT_NEAR(s.within_2n_fraction, 1.0, 1e-12);
  EXPECT_NEAR(s.peak_force_n, 6.5, 1e-12);
  // Scan window std of a ±1 square wave about −5.5: 1.0.
  EXPECT_NEAR(s.scan_force_mean_n, -5.5, 1e-12);
  EXPECT_NEAR(s.scan_force_std_n, 1.0, 1e-12);
}

TEST(RunMetrics, AnglePercentileAndContactLoss) {
  // Angles 0..99 deg over 100 in-contact ticks repeated, 1 tick in 5 out of contact.
  RunTrace tr;
  for (long i = 0; i < 1000; ++i) {
    const double t = static_cast<double>(i) * kDt;
    const bool lost = i % 5 == 4;
    const double a = static_cast<double>((i - i / 5) % 100);
    tr.push(t, -5.0, -5.0, lost ? 0.0 : 5.0, lost ? 0.0 : 1.0, a * kPi / 180.0, true);
  }
  const RunSummary s = summarize(tr);
  EXPECT_NEAR(s.contact_lost_fraction, 0.2, 1e-12);
  EXPECT_NEAR(s.mean_normal_angle_deg, 49.5, 1e-9);
  EXPECT_NEAR(s.p95_normal_angle_deg, 94.0, 1e-9);  // nearest rank: the 760th of 800
}

TEST(RunMetrics, SafetyStopsCountTransitions) {
  RunTrace tr;
  for (long i = 0; i < 100; ++i) {
    const bool ok = !(i >= 10 && i < 20) && !(i >= 50 && i < 51);
    tr.push(i * kDt, -5.0, -5.0, 5.0, 1.0, 0.0, ok);
  }
  EXPECT_EQ(summarize(tr).safety_stops, 2);
}

TEST(RunMetrics, ScanWindowEndsAtTheFirstStop) {
  // Contact at 0; f alternates −4/−6 (std 1) until a stop at 10 s, then holds at −20.
  RunTrace tr;
  for (long i = 0; i < 1500; ++i) {
    const double t = static_cast<double>(i) * kDt;
    const bool stopped = t >= 10.0 - 1e-9;
    tr.push(t, stopped ? -20.0 : (i % 2 == 0 ? -4.0 : -6.0), -5.0, 5.0, 1.0, 0.0, !stopped);
  }
  const RunSummary s = summarize(tr);
  EXPECT_NEAR(s.scan_force_mean_n, -5.0, 1e-12);
  EXPECT_NEAR(s.scan_force_std_n, 1.0, 1e-12);
  EXPECT_EQ(s.safety_stops, 1);
  EXPECT_NEAR(s.peak_force_n, 20.0, 1e-12);
}

TEST(RunMetrics, NeverTouching) {
  const RunTrace tr = make_trace(
      100, 1e9, [](double) { return 0.0; }, [](double) { return 0.0; });
  const RunSummary s = summarize(tr);
  EXPECT_TRUE(std::isnan(s.first_contact_s));
  EXPECT_TRUE(std::isnan(s.settling_time_s));
  EXPECT_DOUBLE_EQ(s.contact_lost_fraction, 1.0);
}

TEST(RunMetrics, RealTimeFactorAndJsonKeys) {
  RunTrace tr = make_trace(
      1500, 0.0, [](double) { return -5.0; }, [](double) { return 0.0; });
  tr.wall_time_s = 0.5;
  const RunSummary s = summarize(tr);
  EXPECT_NEAR(s.real_time_factor, 60.0, 1e-9);
  const auto j = summary_json(s);
  for (const char* key : {"settling_time_s", "steady_rms_error_n", "within_1n_fraction", "within_2n_fraction",
                          "peak_force_n", "mean_normal_angle_deg", "p95_normal_angle_deg", "contact_lost_fraction",
                          "safety_stops", "sim_time_s", "wall_time_s", "real_time_factor"})
    EXPECT_TRUE(j.contains(key)) << key;
}

TEST(RunMetrics, MismatchedColumnsThrow) {
  RunTrace tr = make_trace(
      10, 0.0, [](double) { return -5.0; }, [](double) { return 0.0; });
  tr.angle_rad.pop_back();
  EXPECT_THROW(summarize(tr), std::invalid_argument);
}

}  // namespace
}  // namespace hrcscan::experiments
