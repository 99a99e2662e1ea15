// The robot's timing in the simulator against closed forms: the TT buffer's
// step delay and ramp lag (DESIGN.md "Robot timing"), the monitor frames'
// sampling and age, and the World's arm behind them.

#include <gtest/gtest.h>

#include <cmath>

#include "sim/monitor_frames.hpp"
#include "sim/tt_playback.hpp"
#include "sim/world.hpp"

namespace hrcscan::sim {
namespace {

JointVector joints(double a) {
  JointVector q = JointVector::Zero();
  q[0] = a;
  return q;
}

double setpoint_at(TtPlayback& tt, double tau) {
  JointVector q, qd;
  tt.setpoint(tau, q, qd);
  return q[0];
}

TEST(TtPlayback, AStepIsReachedOneLookaheadAfterItArrivesAndStartsOnePeriodBefore) {
  for (const double lookahead : {0.01, 0.02, 0.06, 0.12, 0.5}) {
    const double T = 0.02;
    TtPlayback tt(lookahead, T, joints(0.0));
    const double due = tt.push(0.1, joints(1.0));
    EXPECT_DOUBLE_EQ(due, 0.1 + lookahead);
    EXPECT_DOUBLE_EQ(setpoint_at(tt, 0.1 + lookahead - T), 0.0) << lookahead;
    EXPECT_NEAR(setpoint_at(tt, 0.1 + lookahead - 0.5 * T), 0.5, 1e-12) << lookahead;
    EXPECT_DOUBLE_EQ(setpoint_at(tt, 0.1 + lookahead), 1.0);
    EXPECT_DOUBLE_EQ(setpoint_at(tt, 5.0), 1.0);  // then holds
  }
}

TEST(TtPlayback, ARampLagsByExactlyTheLookahead) {
  const double T = 0.02, L = 0.06, v = 0.3;  // rad/s
  TtPlayback tt(L, T, joints(0.0));
  double worst = 0.0;
  for (int k = 1; k <= 100; ++k) {
    const double t = k * T;
    tt.push(t, joints(v * t));
    if (t > L + 2 * T) {
      // The set-point at t is the command of t − L: a lag of L, i.e. v·L behind.
      for (double tau = t; tau < t + T; tau += 0.001)
        worst = std::max(worst, std::abs(setpoint_at(tt, tau) - v * (tau - L)));
    }
  }
  EXPECT_LT(worst, 1e-12);
}

TEST(TtPlayback, TargetsArrivingFasterThanThePeriodQueueAtOnePeriodEach) {
  TtPlayback tt(0.05, 0.02, joints(0.0));
  EXPECT_DOUBLE_EQ(tt.push(0.0, joints(1.0)), 0.05);
  EXPECT_DOUBLE_EQ(tt.push(0.001, joints(2.0)), 0.07);  // max(arrival + L, due + t)
  EXPECT_DOUBLE_EQ(tt.push(0.002, joints(3.0)), 0.09);
  EXPECT_NEAR(setpoint_at(tt, 0.08), 2.5, 1e-12);
}

TEST(TtPlayback, ClearStopsWhereTheSetPointIsAndHolds) {
  TtPlayback tt(0.05, 0.02, joints(0.0));
  tt.push(0.0, joints(1.0));
  tt.push(0.02, joints(2.0));
  tt.clear(0.04);  // half-way to the first point
  EXPECT_NEAR(setpoint_at(tt, 0.04), 0.5, 1e-12);
  EXPECT_NEAR(setpoint_at(tt, 1.0), 0.5, 1e-12);
  EXPECT_EQ(tt.queued(), 0u);
  EXPECT_NEAR(tt.last_target()[0], 0.5, 1e-12);
}

TEST(MonitorFrames, AReadSeesTheNewestFrameThatHasArrived) {
  const double P = 0.008, age = 0.003, dt = 0.001;
  MonitorFrames m(P, age, dt);
  m.reset(0.0, joints(0.0));
  double stamp = 0.0;
  JointVector q;
  int k = 0;
  for (const double now : {0.02, 0.031, 0.05, 0.1}) {
    while ((k + 1) * dt <= now + 1e-12) {
      ++k;
      m.record(k * dt, joints(k * dt));  // joints = time
    }
    ASSERT_TRUE(m.latest(now, stamp, q)) << now;
    // frames at −age + n·P; the newest with t + age <= now
    const double frame = std::floor((now + 1e-9) / P) * P - age;
    EXPECT_NEAR(stamp, frame + age, 1e-12) << now;
    EXPECT_NEAR(q[0], std::max(0.0, std::round(frame / dt) * dt), 1e-12) << now;
    EXPECT_LE(now - q[0], P + age + 1e-9);
  }
}

WorldConfig quiet_config(double lookahead) {
  WorldConfig c = make_world_config("belly", "volunteer_a", ScanMode::kHybrid, 3);
  c.ft.force_noise_n = c.ft.torque_noise_nm = 0.0;
  c.ft.force_resolution_n = c.ft.torque_resolution_nm = 0.0;
  c.stroke_start_s = 1e9;
  c.operator_profile.tremor_rms_m = 0.0;
  c.start_height_m = 0.05;
  c.timing.lookahead_s = lookahead;
  c.timing.monitor_period_s = 0.008;
  return c;
}

// The arm in the physics follows a 2 mm step of its target one lookahead later
// (within the servos' own lag), and the measured pose shows it no earlier.
TEST(WorldTiming, AStepTargetMovesTheArmAfterTheLookahead) {
  for (const double L : {0.02, 0.1}) {
    World w(quiet_config(L));
    RobotState s;
    ASSERT_TRUE(w.read_state(s));
    const Pose start = s.tcp_RB;
    Pose target = start;
    target.p.z() -= 0.002;
    ASSERT_TRUE(w.send_target(target));
    double moved_half = -1.0, seen_half = -1.0;
    for (int k = 1; k <= 400; ++k) {
      w.sleep_until(k * 0.001);
      if (moved_half < 0 && start.p.z() - w.true_tcp_pose_RB().p.z() > 0.001) moved_half = w.now();
      ASSERT_TRUE(w.read_state(s));
      if (seen_half < 0 && start.p.z() - s.tcp_RB.p.z() > 0.001) seen_half = w.now();
    }
    // The set-point passes half-way at L − T/2; the 30 Hz servos add ~5 ms.
    EXPECT_GT(moved_half, L - 0.01) << L;
    EXPECT_LT(moved_half, L + 0.015) << L;
    EXPECT_GE(seen_half, moved_half) << L;
    EXPECT_LE(seen_half, moved_half + 0.008 + 1e-9) << L;  // one monitor frame at most
  }
}

TEST(WorldTiming, TheTickReadingReportsNoExtremes) {
  // See World::read: the simulated records' solver spikes are no contact force.
  World w(quiet_config(0.1));
  w.sleep_until(0.02);
  FtSample f;
  ASSERT_TRUE(w.read(f));
  EXPECT_TRUE(f.force_min_SS.array().isNaN().all());
  EXPECT_TRUE(f.force_max_SS.array().isNaN().all());
}

TEST(WorldTiming, JitterIsSeededAndOnlyDelays) {
  auto run = [](double jitter) {
    WorldConfig c = quiet_config(0.05);
    c.timing.jitter_s = jitter;
    World w(c);
    RobotState s;
    w.read_state(s);
    Pose target = s.tcp_RB;
    std::vector<double> z;
    for (int k = 1; k <= 50; ++k) {
      target.p.z() -= 1e-4;
      w.send_target(target);
      w.sleep_until(k * 0.02);
      z.push_back(w.true_tcp_pose_RB().p.z());
    }
    return z;
  };
  EXPECT_EQ(run(0.01), run(0.01));  // bit-identical for the same seed
  const auto none = run(0.0), some = run(0.01);
  EXPECT_NE(none, some);
  // Late arrival only delays: the arm is never further along than without jitter.
  for (std::size_t i = 0; i < none.size(); ++i) EXPECT_GE(some[i], none[i] - 1e-6);
}

}  // namespace
}  // namespace hrcscan::sim
