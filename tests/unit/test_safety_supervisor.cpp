// Every safety trigger, one test each, through the whole controller; a stop is
// latched, holds the pose measured at the stop, and only reset() clears it.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "controller_fixture.hpp"

namespace hrcscan {
namespace {

using test::make_input;
using test::start_pose;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDt = 0.02;

class Safety : public ::testing::Test {
 protected:
  void SetUp() override {
    config_.ft_filter.type = FtFilterType::kNone;
    params_.friction.mu_k = 0.0;
  }
  // Runs two good ticks then the given input; returns the output of that tick.
  ControllerOutput after_good_ticks(HybridController& c, ControllerInput bad) {
    c.step(make_input(0.00, start_pose()), kDt);
    c.step(make_input(0.02, start_pose()), kDt);
    return c.step(bad, kDt);
  }
  void expect_latched(HybridController& c, SafetyReason reason, const Pose& hold) {
    EXPECT_TRUE(c.stopped());
    EXPECT_EQ(c.stop_reason(), reason);
    // Later, perfectly good ticks keep the stop and the hold pose.
    for (int k = 0; k < 5; ++k) {
      Pose moved = start_pose();
      moved.p.x() += 0.001 * k;
      const ControllerOutput out = c.step(make_input(1.0 + k * kDt, moved), kDt);
      EXPECT_EQ(out.safety, reason);
      EXPECT_LT((out.cmd_RB.p - hold.p).norm(), 1e-15);
      EXPECT_LT(out.cmd_RB.q.angularDistance(hold.q), 1e-12);
    }
  }
  ControllerConfig config_;
  Parameters params_;
};

TEST_F(Safety, ContactForceAboveLimit) {
  config_.safety.on_stop_in_contact = StopInContact::kHold;  // retracting: tests/unit/faults
  HybridController c(config_, params_);
  // Unfiltered, the raw bound (checked first) sees it: force_limit_raw with its figure.
  const ControllerOutput out = after_good_ticks(c, make_input(0.04, start_pose(), Vec3(0, 0, -20.5)));
  EXPECT_EQ(out.safety, SafetyReason::kForceLimitRaw);
  EXPECT_STREQ(safety_reason_name(out.safety), "force_limit_raw");
  EXPECT_NEAR(out.safety_value, 20.5, 1e-12);
  expect_latched(c, SafetyReason::kForceLimitRaw, start_pose());
}

TEST_F(Safety, CompensatedForceAboveLimit) {
  // |F_e| after friction compensation exceeds the limit while the raw force does not:
  // sliding +x at 50 mm/s under 19.9 N normal, μ 0.6 adds back 11.9 N of friction.
  config_.safety.on_stop_in_contact = StopInContact::kHold;
  config_.orientation.enabled = false;
  params_.friction.mu_k = 0.6;
  HybridController c(config_, params_);
  Pose p = start_pose();
  c.step(make_input(0.00, p, Vec3(0, 0, -19.9)), kDt);  // in contact (friction acts only there)
  p.p.x() += 0.001;
  const ControllerOutput out = c.step(make_input(0.02, p, Vec3(0, 0, -19.9)), kDt);
  EXPECT_EQ(out.safety, SafetyReason::kForceLimit);
  EXPECT_STREQ(safety_reason_name(out.safety), "force_limit");
  EXPECT_NEAR(out.safety_value, std::hypot(0.6 * 19.9, 19.9), 1e-9);
  expect_latched(c, SafetyReason::kForceLimit, p);
}

TEST_F(Safety, TiltBeyondLimit) {
  config_.safety.max_tilt_rad = 10.0 * M_PI / 180.0;
  config_.orientation.max_step_rad = 3.0 * M_PI / 180.0;
  config_.safety.max_rotation_per_tick_rad = 5.0 * M_PI / 180.0;
  HybridController c(config_, params_);
  // A strongly tangential contact force makes the orientation adjustment turn 3° per tick.
  const Vec3 F(4.0, 0.0, -4.0);
  ControllerOutput out;
  Pose pose = start_pose();
  for (int k = 0; k < 20 && !c.stopped(); ++k) {
    out = c.step(make_input(k * kDt, pose, F), kDt);
    if (!c.stopped()) pose = out.cmd_RB;
  }
  EXPECT_EQ(c.stop_reason(), SafetyReason::kTiltLimit);
}

TEST_F(Safety, TranslationPerTick) {
  config_.mode = ControlMode::kTeleoperation;
  config_.safety.max_translation_per_tick_m = 0.005;
  HybridController c(config_, params_);
  HapticSample h;
  h.button = true;
  c.step(make_input(0.0, start_pose(), Vec3::Zero(), h), kDt);
  h.p_TB.x() = 0.002;  // ×4 scale = 8 mm in one tick
  const ControllerOutput out = c.step(make_input(0.02, start_pose(), Vec3::Zero(), h), kDt);
  EXPECT_EQ(out.safety, SafetyReason::kTranslationStep);
  expect_latched(c, SafetyReason::kTranslationStep, start_pose());
}

TEST_F(Safety, RotationPerTick) {
  config_.mode = ControlMode::kTeleoperation;
  HybridController c(config_, params_);
  HapticSample h;
  h.button = true;
  c.step(make_input(0.0, start_pose(), Vec3::Zero(), h), kDt);
  h.q_TB_TT = Quat(Eigen::AngleAxisd(10.0 * M_PI / 180.0, Vec3::UnitZ()));  // 10° in one tick
  const ControllerOutput out = c.step(make_input(0.02, start_pose(), Vec3::Zero(), h), kDt);
  EXPECT_EQ(out.safety, SafetyReason::kRotationStep);
  expect_latched(c, SafetyReason::kRotationStep, start_pose());
}

TEST_F(Safety, WorkspaceBox) {
  config_.safety.workspace_max_RB.z() = 0.30 + 1e-5;  // the tool starts at z = 0.30
  config_.mode = ControlMode::kTeleoperation;
  HybridController c(config_, params_);
  HapticSample h;
  h.button = true;
  c.step(make_input(0.0, start_pose(), Vec3::Zero(), h), kDt);
  h.p_TB.y() = 0.001;  // TB +y → RB +z (R_RB_TB), ×4 = 4 mm up
  const ControllerOutput out = c.step(make_input(0.02, start_pose(), Vec3::Zero(), h), kDt);
  EXPECT_EQ(out.safety, SafetyReason::kWorkspace);
  expect_latched(c, SafetyReason::kWorkspace, start_pose());
}

TEST_F(Safety, NanForce) {
  HybridController c(config_, params_);
  const ControllerOutput out = after_good_ticks(c, make_input(0.04, start_pose(), Vec3(0, kNaN, 0)));
  EXPECT_EQ(out.safety, SafetyReason::kFtInvalid);
  expect_latched(c, SafetyReason::kFtInvalid, start_pose());
}

TEST_F(Safety, InfiniteTorque) {
  HybridController c(config_, params_);
  ControllerInput in = make_input(0.04, start_pose());
  in.ft_SS.torque.z() = std::numeric_limits<double>::infinity();
  EXPECT_EQ(after_good_ticks(c, in).safety, SafetyReason::kFtInvalid);
}

TEST_F(Safety, ForceBeyondSensorRange) {
  HybridController c(config_, params_);
  EXPECT_EQ(after_good_ticks(c, make_input(0.04, start_pose(), Vec3(0, 0, 1000))).safety, SafetyReason::kFtInvalid);
}

TEST_F(Safety, StaleForce) {
  HybridController c(config_, params_);
  ControllerInput in = make_input(0.04, start_pose());
  in.ft_stamp = 0.04 - 0.2;
  EXPECT_EQ(after_good_ticks(c, in).safety, SafetyReason::kFtStale);
  expect_latched(c, SafetyReason::kFtStale, start_pose());
}

TEST_F(Safety, NanPoseHoldsTheLastGoodPose) {
  HybridController c(config_, params_);
  Pose bad = start_pose();
  bad.p.x() = kNaN;
  EXPECT_EQ(after_good_ticks(c, make_input(0.04, bad)).safety, SafetyReason::kPoseInvalid);
  expect_latched(c, SafetyReason::kPoseInvalid, start_pose());
}

TEST_F(Safety, NonUnitQuaternionPose) {
  HybridController c(config_, params_);
  Pose bad = start_pose();
  bad.q.coeffs() *= 1.1;
  EXPECT_EQ(after_good_ticks(c, make_input(0.04, bad)).safety, SafetyReason::kPoseInvalid);
}

TEST_F(Safety, StalePose) {
  HybridController c(config_, params_);
  ControllerInput in = make_input(0.04, start_pose());
  in.tcp_stamp = -1.0;
  EXPECT_EQ(after_good_ticks(c, in).safety, SafetyReason::kPoseStale);
}

TEST_F(Safety, NanHaptic) {
  HybridController c(config_, params_);
  HapticSample h;
  h.p_TB.z() = kNaN;
  EXPECT_EQ(after_good_ticks(c, make_input(0.04, start_pose(), Vec3::Zero(), h)).safety, SafetyReason::kHapticInvalid);
  expect_latched(c, SafetyReason::kHapticInvalid, start_pose());
}

TEST_F(Safety, StaleHaptic) {
  HybridController c(config_, params_);
  ControllerInput in = make_input(0.04, start_pose());
  in.haptic_stamp = 0.04 - 0.5;
  EXPECT_EQ(after_good_ticks(c, in).safety, SafetyReason::kHapticStale);
}

TEST_F(Safety, TimeMustIncrease) {
  HybridController c(config_, params_);
  EXPECT_EQ(after_good_ticks(c, make_input(0.02, start_pose())).safety, SafetyReason::kTimeNotIncreasing);
}

TEST_F(Safety, ExternalStopAndExplicitReset) {
  HybridController c(config_, params_);
  c.step(make_input(0.0, start_pose()), kDt);
  c.trigger_stop(SafetyReason::kDriverFault);
  EXPECT_TRUE(c.stopped());
  EXPECT_EQ(c.step(make_input(0.02, start_pose()), kDt).safety, SafetyReason::kDriverFault);
  c.reset();
  EXPECT_FALSE(c.stopped());
  Pose elsewhere = start_pose();
  elsewhere.p.y() = 0.1;
  const ControllerOutput out = c.step(make_input(0.04, elsewhere), kDt);
  EXPECT_EQ(out.safety, SafetyReason::kOk);
  // Restarts from the measured pose (free space: only the small approach step along tool Z = −Z of RB).
  EXPECT_NEAR(out.cmd_RB.p.y(), 0.1, 1e-12);
}

}  // namespace
}  // namespace hrcscan
