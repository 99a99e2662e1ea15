// identify-latency --channel speed's collection (identification/speed_collection.hpp) without
// a socket: a fake arm that plays each target's step as a speed command through the speed
// channel's model (speed_model_positions: delay d, acceleration a), with monitor frames every
// 8 ms, on a clock that advances only when slept. The plan's shape, the delay and acceleration
// recovered through collection + fit, the acceptance rule and the timing block.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>
#include <vector>

#include "identification/speed_collection.hpp"
#include "tests/identification/step_clock.hpp"

namespace hrcscan::identification {
namespace {

constexpr double kT = 0.02;

using testing::StepClock;

/// The TCP along z: each target's step over the period is a speed command, played by the model.
class SpeedArm final : public RobotInterface {
 public:
  SpeedArm(Clock& clock, double delay_s, double acc_m_s2, double command_acc_m_s2, double command_t_s)
      : clock_(clock), d_(delay_s), a_(acc_m_s2) {
    commands_.acc_m_s2 = command_acc_m_s2;
    commands_.hold_s = command_t_s;
  }
  bool read_state(RobotState& s) override {
    const double frame = std::floor(clock_.now() / 0.008) * 0.008;
    if (first_frame_ < 0.0) first_frame_ = frame;
    s.stamp_s = frame;
    s.tcp_RB.p = Vec3(0.4, 0.0, speed_model_positions(commands_, d_, a_, kZ0, {first_frame_, frame})[1]);
    return true;
  }
  bool send_target(const Pose& tcp) override {
    commands_.sent_s.push_back(clock_.now());
    commands_.v_m_s.push_back((tcp.p.z() - last_z_) / kT);
    last_z_ = tcp.p.z();
    return true;
  }
  void hold() override {}
  bool brake() override { return true; }
  const std::string& last_error() const override { return error_; }

 private:
  static constexpr double kZ0 = 0.3;
  Clock& clock_;
  double d_, a_;
  SpeedSteps commands_;
  double first_frame_ = -1.0;
  double last_z_ = kZ0;
  std::string error_;
};

TEST(SpeedCollection, PlanStepsUpAndDownAndEndsAtRest) {
  SpeedStepOptions o;
  o.period_s = kT;
  const std::vector<double> plan = plan_speed_steps(o);
  const std::size_t settle = 15, hold = 20;  // 0.3 s and 0.4 s at 20 ms
  ASSERT_EQ(plan.size(), settle + 2 * 4 * hold);
  EXPECT_NEAR(std::accumulate(plan.begin(), plan.end(), 0.0), 0.0, 1e-12);  // ends where it started
  for (std::size_t k = 0; k < settle; ++k) EXPECT_EQ(plan[k], 0.0);
  EXPECT_EQ(plan[settle], o.speed_m_s);
  EXPECT_EQ(plan[settle + hold], 0.0);
  EXPECT_EQ(plan[settle + 2 * hold], -o.speed_m_s);
  EXPECT_EQ(plan.back(), 0.0);
}

TEST(SpeedCollection, CollectionAndFitRecoverDelayAndAcceleration) {
  for (const double d : {0.03, 0.08}) {
    StepClock clock;
    SpeedArm arm(clock, d, 0.5, 2.0, 0.06);
    SpeedStepOptions o;
    o.period_s = kT;
    const std::vector<double> plan = plan_speed_steps(o);
    const SpeedRecording rec = collect_speed_steps(arm, clock, plan, o, 2.0, 0.06);
    ASSERT_EQ(rec.steps.sent_s.size(), plan.size());
    EXPECT_EQ(rec.steps.v_m_s, plan);
    EXPECT_EQ(rec.steps.acc_m_s2, 2.0);
    EXPECT_EQ(rec.steps.hold_s, 0.06);
    EXPECT_GE(rec.measured.t_s.back(), rec.steps.sent_s.back() + 0.06 + 0.3 - 0.008);  // the rest at the end
    const SpeedFit fit = fit_speed_channel(rec.steps, rec.measured);
    EXPECT_NEAR(fit.delay_s, d, 0.002) << d;
    EXPECT_NEAR(fit.acc_m_s2, 0.5, 0.02) << d;
    EXPECT_NO_THROW(accept_speed_fit(fit, o)) << d;
    const RobotTiming t = speed_timing(fit, 1.5, 0.06, 0.12);
    EXPECT_EQ(t.command_channel, CommandChannel::kSpeed);
    EXPECT_EQ(t.speed_delay_s, fit.delay_s);
    EXPECT_EQ(t.speed_acc_m_s2, fit.acc_m_s2);
    EXPECT_EQ(t.speed_arot_rad_s2, 1.5);
    EXPECT_EQ(t.speed_t_s, 0.06);
    EXPECT_EQ(t.lookahead_s, 0.12);
  }
}

TEST(SpeedCollection, AFitIsBelievedOnlyWithinItsRule) {
  SpeedStepOptions o;  // 20 mm/s for 0.4 s: 8 mm a step
  SpeedFit f;
  f.samples = 40;
  const auto refusal = [&](const SpeedFit& fit) {
    try {
      accept_speed_fit(fit, o);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("(believed)");
  };
  EXPECT_NE(refusal(f).find("only 40 monitor samples"), std::string::npos);
  f.samples = 500;
  f.residual_rms_m = 0.0017;  // above a fifth of 8 mm
  EXPECT_NE(refusal(f).find("does not explain the motion"), std::string::npos);
  f.residual_rms_m = 0.0015;
  EXPECT_EQ(refusal(f), "(believed)");
}

}  // namespace
}  // namespace hrcscan::identification
