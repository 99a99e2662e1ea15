// The force limit on the raw force: the supervisor bounds the largest compensated
// force a tick's F/T records can have held (per-axis min/max about the constant
// bias + gravity offset) and stops on it, unfiltered and before anything else.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "controller_fixture.hpp"
#include "core/control/ft_filter.hpp"
#include "core/control/load_compensation.hpp"
#include "core/control/safety_supervisor.hpp"

namespace hrcscan {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDt = 0.02;

TEST(RawForceBound, PerAxisLargestDeviationFromTheOffset) {
  ControllerInput in;
  in.ft_SS.force = Vec3(0.0, 0.0, -3.0);
  in.ft_force_min_SS = Vec3(-1.0, -0.5, -30.0);
  in.ft_force_max_SS = Vec3(2.0, 0.5, 1.0);
  const Vec3 c(0.5, -0.2, 4.0);
  // x: max(|2 − 0.5|, |−1 − 0.5|) = 1.5; y: max(0.7, 0.3) = 0.7; z: max(3, 34) = 34.
  EXPECT_NEAR(SafetySupervisor::raw_force_bound(in, c), std::sqrt(1.5 * 1.5 + 0.7 * 0.7 + 34.0 * 34.0), 1e-12);
}

TEST(RawForceBound, UnreportedExtremesFallBackToTheMeanPerAxis) {
  ControllerInput in;
  in.ft_SS.force = Vec3(1.0, 2.0, -7.0);
  const Vec3 c(0.0, 0.0, 1.0);
  EXPECT_NEAR(SafetySupervisor::raw_force_bound(in, c), std::sqrt(1.0 + 4.0 + 64.0), 1e-12);
  in.ft_force_min_SS = Vec3(kNaN, 1.0, -9.0);
  in.ft_force_max_SS = Vec3(kNaN, 3.0, -6.0);
  EXPECT_NEAR(SafetySupervisor::raw_force_bound(in, c), std::sqrt(1.0 + 9.0 + 100.0), 1e-12);
}

TEST(RawForceBound, InfiniteExtremesAreAnInvalidReading) {
  SafetySupervisor s{SafetyConfig{}};
  ControllerInput in = test::make_input(0.0, test::start_pose());
  in.ft_force_max_SS = Vec3(0, 0, std::numeric_limits<double>::infinity());
  in.ft_force_min_SS = Vec3(0, 0, 0);
  EXPECT_EQ(s.check_inputs(in, 0.0, true).reason, SafetyReason::kFtInvalid);
}

// The review's case: behind the paper scenarios' 0.5 Hz filter, a 100 ms impact of 40 N
// on top of −5 N reads only ~15 N filtered: the filtered limit of 20 N never fires.
TEST(RawForceLimit, TheFilteredForceAloneMissesTheImpact) {
  FtFilterConfig f;
  f.cutoff_hz = 0.5;
  FtFilter filter(f);
  Wrench w;
  w.force.z() = -5.0;
  for (int k = 0; k < 500; ++k) filter.step(w, kDt);
  double peak = 0.0;
  w.force.z() = -45.0;
  for (int k = 0; k < 5; ++k) peak = std::max(peak, std::abs(filter.step(w, kDt).force.z()));
  EXPECT_LT(peak, 20.0);
  EXPECT_GT(peak, 10.0);
}

class ImpactBehindSlowFilter : public ::testing::Test {
 protected:
  void SetUp() override {
    config_.ft_filter.cutoff_hz = 0.5;
    config_.orientation.enabled = false;
    params_.load.gravity_n = 4.9;  // a non-trivial offset: the probe's weight and a bias
    params_.load.com_SS = Vec3(0, 0, 0.05);
    params_.load.force_bias_SS = Vec3(0.3, -0.4, 1.2);
  }
  /// Tick k's input: 20 records at 1 kHz of −5 N contact plus, from record `impact_from`
  /// of tick `impact_tick` for 100 records, a 40 N impact (pressing: −Z in SS).
  ControllerInput tick(int k, int impact_tick, int impact_from, bool extremes) const {
    const Mat3 R = test::tool_down().toRotationMatrix();
    const Vec3 offset = LoadCompensator(params_.load).expected_reading_SS(R).force;
    double sum = 0.0, lo = 1e9, hi = -1e9;
    for (int j = 0; j < 20; ++j) {
      const int ms = k * 20 + j, start = impact_tick * 20 + impact_from;
      const double fz = -5.0 + 0.2 * std::sin(0.7 * ms) - (ms >= start && ms < start + 100 ? 40.0 : 0.0);
      sum += fz;
      lo = std::min(lo, fz);
      hi = std::max(hi, fz);
    }
    ControllerInput in = test::make_input(k * kDt, test::start_pose(), offset + Vec3(0, 0, sum / 20.0));
    if (extremes) {
      in.ft_force_min_SS = offset + Vec3(-0.05, -0.05, lo);
      in.ft_force_max_SS = offset + Vec3(0.05, 0.05, hi);
    }
    return in;
  }
  ControllerConfig config_;
  Parameters params_;
};

TEST_F(ImpactBehindSlowFilter, StopsInTheTickTheImpactBegins) {
  HybridController c(config_, params_);
  // The impact begins 15 ms into tick 100: that tick's mean is only −15 N, its extreme −45 N.
  for (int k = 0; k < 100; ++k) ASSERT_EQ(c.step(tick(k, 100, 15, true), kDt).safety, SafetyReason::kOk) << k;
  const ControllerOutput out = c.step(tick(100, 100, 15, true), kDt);
  EXPECT_EQ(out.safety, SafetyReason::kForceLimitRaw);
  EXPECT_STREQ(safety_reason_name(out.safety), "force_limit_raw");
  EXPECT_NEAR(out.safety_value, 45.0, 0.5);  // the figure: the bound on the compensated force
  EXPECT_NEAR(out.force_bound_n, out.safety_value, 1e-12);
  EXPECT_LT(out.external_SS.force.norm(), 20.0);     // the filtered view had not seen it
  EXPECT_EQ(out.stop_action, StopAction::kRetract);  // a force stop relieves the contact
}

TEST_F(ImpactBehindSlowFilter, WithoutExtremesTheTickMeanStopsOneTickLater) {
  HybridController c(config_, params_);
  for (int k = 0; k <= 100; ++k) ASSERT_EQ(c.step(tick(k, 100, 15, false), kDt).safety, SafetyReason::kOk) << k;
  const ControllerOutput out = c.step(tick(101, 100, 15, false), kDt);  // the first tick all inside the impact
  EXPECT_EQ(out.safety, SafetyReason::kForceLimitRaw);
  EXPECT_NEAR(out.safety_value, 45.0, 0.5);
}

TEST_F(ImpactBehindSlowFilter, ACleanContactNeverStops) {
  config_.ft_filter.cutoff_hz = 2.0;
  config_.target_base = TargetBase::kCurrentPose;  // the pose is fixed: keep the targets by it
  HybridController c(config_, params_);
  for (int k = 0; k < 2000; ++k) {
    const ControllerOutput out = c.step(tick(k, 100000, 0, true), kDt);
    ASSERT_EQ(out.safety, SafetyReason::kOk) << k;
    EXPECT_LT(out.force_bound_n, 6.0);
    EXPECT_GT(out.force_bound_n, 4.5);
  }
}

}  // namespace
}  // namespace hrcscan
