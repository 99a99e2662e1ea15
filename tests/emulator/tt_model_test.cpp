// The simulator's TT playback (sim/tt_playback.hpp) against the EC emulator's
// arm (tests/emulator/ec_controller_emulator): the same targets with the same
// arrival times give the same joints, at several lookaheads — so a gain set
// tuned behind the simulator's timing meets the emulator's (and the EC's, as
// documented) timing.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/drivers/elite_robot.hpp"
#include "sim/tt_playback.hpp"
#include "tests/emulator/ec_controller_emulator.hpp"
#include "tests/emulator/emulator_test_support.hpp"

namespace hrcscan::emulator {
namespace {

using namespace testing;
constexpr double kDeg = 3.14159265358979323846 / 180.0;

TEST(TtModel, SimulatorPlaybackMatchesTheEcEmulatorsArm) {
  for (const double lookahead : {0.02, 0.06, 0.12}) {
    SCOPED_TRACE(lookahead);
    EcEmulatorOptions eo;
    eo.urdf = ec66_urdf();
    eo.q0_rad = ec66_home();
    EcControllerEmulator emu(eo);
    drivers::EliteRobotOptions o;
    o.address = "127.0.0.1";
    o.command_port = emu.command_port();
    o.monitor_port = emu.monitor_port();
    o.urdf = ec66_urdf();
    o.period_s = kPeriod;
    o.lookahead_s = lookahead;
    o.monitor_stale_s = 0.2;
    drivers::EliteRobot robot(o);
    robot.connect();
    RobotState start;
    ASSERT_TRUE(robot.read_state(start)) << robot.last_error();
    // A ramp down then a step sideways: 0.5 mm per tick for 20 ticks, then a 3 mm step.
    Pose target = start.tcp_RB;
    struct Sample {
      EcControllerEmulator::Clock::time_point before, after;
      JointVector q;
    };
    std::vector<Sample> samples;
    auto sample = [&] {
      Sample s;
      s.before = EcControllerEmulator::Clock::now();
      s.q = emu.joints_rad();
      s.after = EcControllerEmulator::Clock::now();
      samples.push_back(s);
    };
    int ticks = 0;
    run_loop(
        40,
        [&](int k) {
          if (k < 20) target.p.z() -= 0.0005;
          if (k == 20) target.p.x() += 0.003;
          if (!robot.send_target(target)) return false;
          // Sample the arm a few times within the tick.
          for (int i = 0; i < 3; ++i) {
            sample();
            std::this_thread::sleep_for(std::chrono::milliseconds(5));
          }
          return true;
        },
        &ticks);
    ASSERT_EQ(ticks, 40) << robot.last_error();
    // Keep sampling while the buffer drains.
    for (int i = 0; i < 40; ++i) {
      sample();
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    const auto times = emu.tt_target_times();
    const auto targets = emu.tt_targets_deg();
    ASSERT_EQ(times.size(), 40u);
    const auto t0 = times.front();
    auto sec = [&](EcControllerEmulator::Clock::time_point t) { return seconds_between(t0, t); };
    // The model fed the same arrivals. A sample was taken somewhere inside the
    // emulator's call: bracket it by the model just before and just after it.
    JointVector q0 = start.q;
    double worst = 0.0, moved = 0.0;
    for (const Sample& smp : samples) {
      const auto t = smp.after;
      const JointVector& q_emu = smp.q;
      sim::TtPlayback early(lookahead, kPeriod, q0, -1.0), late(lookahead, kPeriod, q0, -1.0);
      for (std::size_t k = 0; k < times.size() && sec(times[k]) <= sec(t); ++k) {
        JointVector q;
        for (int i = 0; i < 6; ++i) q[i] = targets[k][static_cast<std::size_t>(i)] * kDeg;
        early.push(sec(times[k]), q);
        late.push(sec(times[k]), q);
      }
      JointVector qa, qb, qd;
      early.setpoint(sec(smp.before), qa, qd);
      late.setpoint(sec(smp.after), qb, qd);
      for (int i = 0; i < 6; ++i) {
        const double lo = std::min(qa[i], qb[i]) - 1e-9, hi = std::max(qa[i], qb[i]) + 1e-9;
        worst = std::max(worst, std::max(lo - q_emu[i], q_emu[i] - hi));
      }
      moved = std::max(moved, (q_emu - q0).cwiseAbs().maxCoeff());
    }
    EXPECT_LT(worst, 1e-6) << "rad outside the model's bracket";
    EXPECT_GT(moved, 1e-3);  // the arm did move
  }
}

}  // namespace
}  // namespace hrcscan::emulator
