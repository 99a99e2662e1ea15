// The simulator's speed channel (timing.command_channel speed; sim/speed_playback.hpp): targets
// one period apart at a constant speed move the physics arm at that speed after the channel's
// delay, each sign; when targets stop the arm comes to rest by itself after t.

#include <gtest/gtest.h>

#include <cmath>

#include "sim/world.hpp"

namespace hrcscan::sim {
namespace {

WorldConfig speed_config() {
  WorldConfig c = make_world_config("belly", "volunteer_a", ScanMode::kHybrid, 3);
  c.ft.force_noise_n = c.ft.torque_noise_nm = 0.0;
  c.ft.force_resolution_n = c.ft.torque_resolution_nm = 0.0;
  c.stroke_start_s = 1e9;
  c.operator_profile.tremor_rms_m = 0.0;
  c.start_height_m = 0.05;
  c.timing.command_channel = CommandChannel::kSpeed;
  c.timing.speed_delay_s = 0.03;
  c.timing.speed_acc_m_s2 = 0.5;
  c.timing.speed_t_s = 0.06;
  return c;
}

TEST(WorldSpeedChannel, TheArmMovesAtTheCommandedSpeedAfterTheDelayThenStopsByItself) {
  World w(speed_config());
  RobotState s;
  ASSERT_TRUE(w.read_state(s));
  const Pose start = w.true_tcp_pose_RB();
  Pose target = s.tcp_RB;
  const Vec3 v(0.01, -0.004, 0.005);  // m/s, each axis its sign
  for (int k = 1; k <= 50; ++k) {     // 1 s
    target.p += v * 0.02;
    ASSERT_TRUE(w.send_target(target));
    w.sleep_until(k * 0.02);
    ASSERT_TRUE(w.read_state(s));
  }
  const Vec3 moved = w.true_tcp_pose_RB().p - start.p;
  // 1 s at v less the delay (30 ms) and half the ramp (v/a: ≤ 22 ms); the servos' own lag ~ 10 ms.
  for (int i = 0; i < 3; ++i) {
    EXPECT_GT(moved[i] * v[i], 0.0) << i;
    EXPECT_NEAR(moved[i], v[i] * (1.0 - 0.03), std::fabs(v[i]) * 0.05) << i;
  }
  // No more targets: the twist holds t (60 ms) after it takes effect, then decelerates (≤ 23 ms).
  const Vec3 at_stop = w.true_tcp_pose_RB().p;
  w.sleep_until(1.0 + 0.5);
  const Vec3 rest = w.true_tcp_pose_RB().p;
  w.sleep_until(1.0 + 0.8);
  EXPECT_LT((w.true_tcp_pose_RB().p - rest).norm(), 2e-5);  // at rest
  // It went on for about delay + t + the ramp down at ~11.9 mm/s: ≈ 1.3 mm, not more than 1.5.
  EXPECT_GT((rest - at_stop).norm(), 0.0008);
  EXPECT_LT((rest - at_stop).norm(), 0.0015);
}

}  // namespace
}  // namespace hrcscan::sim
