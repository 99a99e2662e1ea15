// identify-latency's collection (identification/latency_collection.hpp) without a socket: a
// fake arm that plays each target linearly over the period before send + d (the TT model),
// with monitor frames every 8 ms, on a clock that advances only when slept. The plan's shape,
// the delay recovered through collection + fit, the TT probe, and the acceptance rule.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "identification/latency_collection.hpp"
#include "tests/identification/step_clock.hpp"

namespace hrcscan::identification {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;
constexpr double kT = 0.02;

using testing::StepClock;

/// Joint 6 only, carried in the pose's x (the test's tcp_of): target k, sent at s_k, is
/// reached linearly during [s_k + d − T, s_k + d].
class TtArm final : public RobotInterface {
 public:
  TtArm(Clock& clock, double delay_s) : clock_(clock), d_(delay_s) {}
  bool read_state(RobotState& s) override {
    const double frame = std::floor(clock_.now() / 0.008) * 0.008;
    s.stamp_s = frame;
    s.q = JointVector::Zero();
    double q = 0.0;
    for (std::size_t k = 0; k < sent_.size(); ++k) {
      const double prev = k == 0 ? 0.0 : values_[k - 1];
      const double f = std::clamp((frame - (sent_[k] + d_ - kT)) / kT, 0.0, 1.0);
      if (f > 0.0) q = prev + f * (values_[k] - prev);
    }
    s.q[5] = q;
    return true;
  }
  bool send_target(const Pose& tcp) override {
    sent_.push_back(clock_.now());
    values_.push_back(tcp.p.x());
    return true;
  }
  void hold() override {}
  bool brake() override {
    ++brakes_;
    return true;
  }
  const std::string& last_error() const override { return error_; }
  int brakes_ = 0;

 private:
  Clock& clock_;
  double d_;
  std::vector<double> sent_, values_;
  std::string error_;
};

Pose joint6_as_x(const JointVector& q) {
  Pose p;
  p.p = Vec3(q[5], 0.0, 0.0);
  return p;
}

LatencyPlanOptions joint6() {
  LatencyPlanOptions o;
  o.joints = {5};
  o.period_s = kT;
  o.hold_s = 0.5;
  return o;
}

TEST(LatencyCollection, PlanStaysNearTheStartAndEndsThere) {
  const JointVector q0 = JointVector::Constant(0.3);
  LatencyPlanOptions o = joint6();
  o.joints = {4, 5};
  const LatencyPlan plan = plan_latency_moves(q0, o);
  ASSERT_FALSE(plan.targets.empty());
  EXPECT_EQ(plan.ramps.size(), 4u);  // up and back, per joint
  EXPECT_LT((plan.targets.back() - q0).cwiseAbs().maxCoeff(), 1e-12);
  for (const JointVector& q : plan.targets) {
    EXPECT_LE((q - q0).cwiseAbs().maxCoeff(), std::max(o.step_rad, o.ramp_rad) + 1e-12);
    EXPECT_LT(std::fabs(q[0] - q0[0]), 1e-12);  // only the chosen joints move
  }
  for (const auto& r : plan.ramps) {
    EXPECT_LT(r.first, r.last);
    EXPECT_LT(r.last, r.window_end);
    EXPECT_NEAR(std::fabs(plan.targets[r.last][r.joint] - plan.targets[r.first][r.joint]), o.ramp_rad, 1e-12);
  }
}

TEST(LatencyCollection, CollectionAndFitRecoverTheDelay) {
  for (const double d : {0.04, 0.12, 0.3}) {
    StepClock clock;
    TtArm arm(clock, d);
    LatencyPlanOptions o = joint6();
    o.hold_s = 2.0 * d + 0.3;
    const JointVector q0 = JointVector::Zero();
    const LatencyPlan plan = plan_latency_moves(q0, o);
    const LatencyRecording rec = collect_latency(arm, clock, plan, kT, joint6_as_x, q0, 1.0);
    EXPECT_EQ(arm.brakes_, 1);  // the TT probe
    ASSERT_EQ(rec.sent_t.size(), plan.targets.size());
    const LatencyFits fits = fit_latency_recording(plan, o, q0, rec);
    EXPECT_NEAR(fits.delay.delay_s, d, 0.002) << d;
    EXPECT_NEAR(fits.frame_s, 0.008, 1e-9);
    EXPECT_NEAR(fits.jitter_s, 0.0, 1e-9);  // this clock is never late
    EXPECT_NO_THROW(accept_latency_fit(fits, o.step_rad)) << d;
    const RobotTiming t = latency_timing(fits, true, 0.123, 0);
    EXPECT_EQ(t.lookahead_s, fits.delay.delay_s);
    EXPECT_TRUE(t.tt_clear_ends);
    EXPECT_NEAR(t.tt_reinit_s, 0.123, 1e-12);
    EXPECT_EQ(t.tt_state_after_init, 0);
  }
}

TEST(LatencyCollection, AFitIsBelievedOnlyWithinItsRule) {
  LatencyFits f;
  f.delay.samples = 40;
  f.delay.delay_s = 0.1;
  const auto refusal = [](const LatencyFits& fits) {
    try {
      accept_latency_fit(fits, 1.0 * kDeg);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("(believed)");
  };
  EXPECT_NE(refusal(f).find("only 40 monitor samples"), std::string::npos);
  f.delay.samples = 500;
  f.delay.residual_rms = 0.3 * kDeg;  // above a quarter of the 1 deg step
  EXPECT_NE(refusal(f).find("does not explain the motion"), std::string::npos);
  f.delay.residual_rms = 0.0;
  f.delay.delay_s = 0.005;
  EXPECT_NE(refusal(f).find("outside the lookahead range"), std::string::npos);
  f.delay.delay_s = 0.1;
  EXPECT_EQ(refusal(f), "(believed)");
  // State 3 after init, a clear that keeps TT: the timing says so and keeps the default re-init.
  const RobotTiming t = latency_timing(f, false, 0.5, 3);
  EXPECT_FALSE(t.tt_clear_ends);
  EXPECT_EQ(t.tt_state_after_init, 3);
  EXPECT_EQ(t.tt_reinit_s, RobotTiming{}.tt_reinit_s);
}

}  // namespace
}  // namespace hrcscan::identification
