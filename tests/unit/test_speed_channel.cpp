// The speed-channel model (core/robot/speed_channel.hpp) against closed forms: the delay, the
// acceleration ramp (v = a·t, x = ½·a·t²), the hold t and the deceleration after it, the newest
// command replacing the last, stopl, and each axis' sign.

#include <gtest/gtest.h>

#include <cmath>

#include "core/robot/speed_channel.hpp"

namespace hrcscan {
namespace {

Twist twist(double vx, double vy, double vz, double wx = 0, double wy = 0, double wz = 0) {
  Twist v;
  v << vx, vy, vz, wx, wy, wz;
  return v;
}

/// Advances `ch` to `t` in steps of `dt`, summing the motion.
void run_to(SpeedChannel& ch, double t, Vec3& p, Vec3& th, double dt = 0.001) {
  Vec3 dp, dth;
  while (ch.time_s() < t - 1e-12) {
    ch.advance(std::min(t, ch.time_s() + dt), dp, dth);
    p += dp;
    th += dth;
  }
}

TEST(SpeedChannel, TheDelayThenARampAtTheAccelerationThenTheSpeed) {
  SpeedChannel ch(SpeedChannelLimits{0.03, 0.5, 2.0});
  ch.reset(0.0);
  Vec3 p = Vec3::Zero(), th = Vec3::Zero();
  // 20 mm/s along +x, commanded acc 1 m/s² (above the arm's 0.5), held 10 s.
  ASSERT_TRUE(ch.command(0.0, twist(0.02, 0, 0), 1.0, 5.0, 10.0));
  run_to(ch, 0.03, p, th);
  EXPECT_NEAR(p.norm(), 0.0, 1e-15);  // nothing before the delay
  EXPECT_TRUE(ch.moving());
  run_to(ch, 0.05, p, th);  // 20 ms into the ramp at 0.5 m/s²: v = 0.01, x = ½·0.5·0.02²
  EXPECT_NEAR(ch.twist()[0], 0.01, 1e-12);
  EXPECT_NEAR(p.x(), 0.5 * 0.5 * 0.02 * 0.02, 1e-12);
  run_to(ch, 0.17, p, th);  // the ramp ends at 0.03 + 0.04; then 0.1 s at 20 mm/s
  EXPECT_NEAR(ch.twist()[0], 0.02, 1e-12);
  EXPECT_NEAR(p.x(), 0.5 * 0.5 * 0.04 * 0.04 + 0.02 * 0.1, 1e-12);
  EXPECT_NEAR(p.y(), 0.0, 1e-15);
  EXPECT_NEAR(p.z(), 0.0, 1e-15);
}

TEST(SpeedChannel, TheTwistHoldsForTThenDeceleratesToRest) {
  SpeedChannel ch(SpeedChannelLimits{0.0, 10.0, 10.0});
  ch.reset(1.0);
  Vec3 p = Vec3::Zero(), th = Vec3::Zero();
  ASSERT_TRUE(ch.command(1.0, twist(0, 0, -0.01), 0.2, 1.0, 0.06));  // −z (into the surface), t = 60 ms
  run_to(ch, 1.06, p, th);
  EXPECT_NEAR(ch.twist()[2], -0.01, 1e-12);  // reached after 50 ms at 0.2 m/s²
  run_to(ch, 1.08, p, th);                   // 20 ms into the deceleration: 0.2·0.02 = 0.004 off
  EXPECT_NEAR(ch.twist()[2], -0.006, 1e-12);
  run_to(ch, 1.2, p, th);
  EXPECT_EQ(ch.twist().norm(), 0.0);
  EXPECT_FALSE(ch.moving());
  // Ramp up 50 ms, hold 10 ms, down 50 ms: 0.01·(0.025 + 0.01 + 0.025) m, negative z.
  EXPECT_NEAR(p.z(), -0.01 * 0.06, 1e-12);
}

TEST(SpeedChannel, TheNewestCommandReplacesTheLastAndStoplStops) {
  SpeedChannel ch(SpeedChannelLimits{0.02, 1e300, 1e300});  // no acceleration limit: steps
  ch.reset(0.0);
  Vec3 p = Vec3::Zero(), th = Vec3::Zero();
  ASSERT_TRUE(ch.command(0.0, twist(0, 0.01, 0), 1e9, 1e9, 1.0));
  ASSERT_TRUE(ch.command(0.1, twist(0, -0.02, 0), 1e9, 1e9, 1.0));
  ASSERT_TRUE(ch.stop(0.2, 1e9, 1e9));
  run_to(ch, 0.5, p, th);
  // +10 mm/s over [0.02, 0.12], −20 mm/s over [0.12, 0.22], then rest.
  EXPECT_NEAR(p.y(), 0.01 * 0.1 - 0.02 * 0.1, 1e-9);
  EXPECT_FALSE(ch.moving());
}

TEST(SpeedChannel, RotationRampsAtArotAboutEachAxisWithItsSign) {
  SpeedChannel ch(SpeedChannelLimits{0.0, 1.0, 0.5});
  ch.reset(0.0);
  Vec3 p = Vec3::Zero(), th = Vec3::Zero();
  ASSERT_TRUE(ch.command(0.0, twist(0, 0, 0, 0.1, -0.05, 0.02), 1.0, 2.0, 10.0));  // arot limited to 0.5
  run_to(ch, 1.0, p, th);
  // |Δω| = 0.1145 rad/s reached in 0.229 s at 0.5 rad/s² along the target's direction.
  const double w = std::sqrt(0.1 * 0.1 + 0.05 * 0.05 + 0.02 * 0.02);
  const double reach = w / 0.5;
  const double scale = 0.5 * reach + (1.0 - reach);  // ∫ of the ramp, per unit target
  EXPECT_NEAR(th.x(), 0.1 * scale, 1e-9);
  EXPECT_NEAR(th.y(), -0.05 * scale, 1e-9);
  EXPECT_NEAR(th.z(), 0.02 * scale, 1e-9);
  EXPECT_NEAR(p.norm(), 0.0, 1e-15);
}

}  // namespace
}  // namespace hrcscan
