// Issue 21: the Elite driver under every TT behaviour public sources allow (README
// "Elite conformance"): a clear that keeps or ends TT, state 3 or 0 right after init,
// a put while TT is off answered false or with an error, underflow keeping or ending
// TT. Each test names its models explicitly (TEST_P over the named models), so these
// run in every build whatever HRCSCAN_EC_MODEL says; the deploy tests run under the
// environment's model (ctest -L conformance: each).

#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>

#include <cmath>
#include <string>

#include "core/drivers/elite_robot.hpp"
#include "core/drivers/posix_socket.hpp"
#include "tests/emulator/ec_controller_emulator.hpp"
#include "tests/emulator/emulator_test_support.hpp"

namespace hrcscan::emulator {
namespace {

using namespace testing;
using drivers::EliteRobot;
using drivers::EliteRobotOptions;

EliteRobotOptions robot_options(const EcControllerEmulator& emu, double lookahead_s = 0.06) {
  EliteRobotOptions o;
  o.command_port = emu.command_port();
  o.monitor_port = emu.monitor_port();
  o.urdf = ec66_urdf();
  o.period_s = kPeriod;
  o.lookahead_s = lookahead_s;
  // A loaded 2-core VM: the frames' staleness is not what these tests are about.
  o.monitor_stale_s = 0.2;
  return o;
}

EcEmulatorOptions model(const std::string& name) {
  EcEmulatorOptions o = ec66_home_emulator();
  o.tt = ec_tt_model(name);
  return o;
}

/// The TCP `dz` along base Z from the home pose (tool Z down: dz > 0 backs off).
Pose home_offset(const EliteRobot& robot, double dz) {
  Pose p = ChainKinematics(robot.chain()).fk(Eigen::VectorXd(ec66_home()));
  p.p.z() += dz;
  return p;
}

class EliteConformance : public ::testing::TestWithParam<std::string> {};

// The brake at the touch: no queued approach plays on, and streaming resumes in every model
// (a clear that ends TT is followed by state 0 and a fresh init before any target goes out).
TEST_P(EliteConformance, BrakeStopsTheQueuedApproachAndStreamingResumes) {
  const EcTtBehaviour b = ec_tt_model(GetParam());
  EcControllerEmulator emu(model(GetParam()));
  EliteRobot robot(robot_options(emu, 0.1));
  robot.connect();
  RobotState state;
  // 0.5 s down at 20 mm/s (10 mm), a brake, then 1 s of holding the measured pose.
  int k_brake = 25;
  double z_at_brake = 0.0;
  bool ok = true;
  const Pose start = home_offset(robot, 0.0);
  run_loop(80, [&](int k) {
    ok = robot.read_state(state);
    if (!ok) return false;
    if (k < k_brake) {
      ok = robot.send_target(home_offset(robot, -0.02 * kPeriod * (k + 1)));
    } else {
      if (k == k_brake) {
        EXPECT_TRUE(robot.brake()) << robot.last_error();
        z_at_brake = state.tcp_RB.p.z();
      }
      ok = robot.send_target(state.tcp_RB);
    }
    return ok;
  });
  ASSERT_TRUE(ok) << GetParam() << ": " << robot.last_error();
  // The approach queued behind the 100 ms lookahead (2 mm) did not play: the arm stopped
  // within about one period's motion of where the brake found it.
  ASSERT_TRUE(robot.read_state(state)) << robot.last_error();
  EXPECT_GT(state.tcp_RB.p.z(), z_at_brake - 0.0015) << GetParam();
  EXPECT_LT(state.tcp_RB.p.z(), start.p.z() - 0.003) << "the approach never moved";
  std::printf("%s: TT set up again %.3f s after the brake\n", GetParam().c_str(), robot.last_reinit_s());
  if (b.clear_ends_tt) {
    EXPECT_GE(robot.last_reinit_s(), b.clear_settle_s - 0.005);
  }
  EXPECT_EQ(robot.tt_clears_ended(), b.clear_ends_tt ? 1 : 0);
  EXPECT_EQ(robot.tt_clears_kept(), b.clear_ends_tt ? 0 : 1);
  EXPECT_EQ(emu.calls("transparent_transmission_init"), b.clear_ends_tt ? 2 : 1);
  EXPECT_TRUE(emu.tt_active());
  EXPECT_GT(emu.tt_targets_deg().size(), 40u) << "streaming did not resume";
  robot.hold();
  EXPECT_NE(robot.hold_report().find("stop: ok"), std::string::npos) << robot.hold_report();
}

// After init some firmware reads state 0 until points are queued: accepted until the first
// queued point is due, then running is required.
TEST_P(EliteConformance, StartsWhateverTheStateReadsRightAfterInit) {
  EcControllerEmulator emu(model(GetParam()));
  EliteRobot robot(robot_options(emu));
  ASSERT_NO_THROW(robot.connect());
  EXPECT_EQ(robot.state_after_init(), ec_tt_model(GetParam()).idle_until_queued ? 0 : 3);
  RobotState state;
  bool ok = true;
  run_loop(20, [&](int) {
    ok = robot.read_state(state) && robot.send_target(home_offset(robot, 0.0));
    return ok;
  });
  EXPECT_TRUE(ok) << robot.last_error();
  EXPECT_EQ(emu.robot_state(), 3);
}

// TT ending under the driver is never silent: the put's "false" (or error) stops, named.
TEST_P(EliteConformance, APutRefusedBecauseTtEndedStops) {
  const EcTtBehaviour b = ec_tt_model(GetParam());
  EcControllerEmulator emu(model(GetParam()));
  EliteRobot robot(robot_options(emu));
  robot.connect();
  RobotState state;
  int ticks = 0;
  run_loop(
      40,
      [&](int k) {
        if (k == 5) emu.inject(EcFault::kTtEnds);
        return robot.read_state(state) && robot.send_target(home_offset(robot, 0.0));
      },
      &ticks);
  EXPECT_LT(ticks, 12) << "TT ended at tick 5 and the driver went on";
  const std::string& e = robot.last_error();
  if (b.put_off_answers_false)
    EXPECT_NE(e.find("answered false"), std::string::npos) << e;
  else
    EXPECT_NE(e.find("not in transparent transmission"), std::string::npos) << e;
}

// The relief after a stop is a point-to-point move (stop, then moveByLine) whatever TT did:
// the arm reaches the relief pose, and the monitor supervises it.
TEST_P(EliteConformance, ReliefMovesByLineAfterABrakeInEveryModel) {
  EcControllerEmulator emu(model(GetParam()));
  EliteRobot robot(robot_options(emu, 0.1));
  robot.connect();
  RobotState state;
  bool ok = true;
  int k_relief = 15;
  Pose from;
  run_loop(70, [&](int k) {
    ok = robot.read_state(state);
    if (!ok) return false;
    if (k < 10) {
      ok = robot.send_target(home_offset(robot, -0.001 * (k + 1)));
    } else if (k == 10) {
      robot.brake();  // the touch: in some models this ends TT
      ok = robot.send_target(state.tcp_RB);
    } else if (k < k_relief) {
      ok = robot.send_target(state.tcp_RB);
    } else if (k == k_relief) {
      from = state.tcp_RB;
      Pose up = from;
      up.p.z() += 0.01;
      ok = robot.relieve(up, 0.05);
    }
    return ok;
  });
  ASSERT_TRUE(ok) << GetParam() << ": " << robot.last_error();
  EXPECT_EQ(emu.calls("moveByLine"), 1);
  const JointVector q = emu.joints_rad();
  const Pose reached = ChainKinematics(robot.chain()).fk(Eigen::VectorXd(q));
  // 10 mm above where the relief started, on the line (x, y kept).
  EXPECT_NEAR(reached.p.z(), from.p.z() + 0.01, 1e-4);
  EXPECT_NEAR((reached.p - from.p).head<2>().norm(), 0.0, 1e-4);
  EXPECT_FALSE(emu.moving());
  robot.hold();
  EXPECT_EQ(emu.robot_state(), 0);
}

INSTANTIATE_TEST_SUITE_P(Models, EliteConformance, ::testing::Values("keeps", "v3_11_2", "strict"),
                         [](const ::testing::TestParamInfo<std::string>& i) { return i.param; });

// A moveByLine while TT is on is refused by the controller: relieve() stops TT first.
TEST(EliteEmulator, RefusesAPointToPointMoveWhileTtIsOn) {
  EcControllerEmulator emu(ec66_home_emulator());
  drivers::EliteRpcClient rpc;
  rpc.connect("127.0.0.1", emu.command_port(), 1.0);
  rpc.call("syncMotorStatus", nlohmann::json::object(), 0.5);
  rpc.call("set_servo_status", {{"status", 1}}, 0.5);
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  rpc.call("transparent_transmission_init", {{"lookahead", 100}, {"t", 20}, {"smoothness", 0.1}}, 0.5);
  const nlohmann::json home = {0, -67.9, 56.93, 100.97, -90, 90, 0, 0};
  EXPECT_THROW(rpc.call("moveByLine", {{"targetPos", home}, {"speed", 50}, {"speed_type", 0}}, 0.5),
               drivers::DriverError);
  rpc.call("stop", nlohmann::json::object(), 0.5);
  EXPECT_NO_THROW(rpc.call("moveByJoint", {{"targetPos", home}, {"speed", 10}}, 0.5));
  EXPECT_EQ(emu.robot_state(), 3);  // moving
}

// A real EC accepts a second client on 8055 and closes it at once; hold() therefore uses the
// open connection and reconnects only when it is dead.
TEST(EliteConformanceHold, UsesTheOpenConnectionAndReconnectsOnlyWhenItIsDead) {
  EcControllerEmulator emu(ec66_home_emulator());
  EliteRobot robot(robot_options(emu));
  robot.connect();
  // A second client is closed at once.
  drivers::Socket other = drivers::tcp_connect("127.0.0.1", emu.command_port(), 1.0);
  char byte;
  ASSERT_EQ(drivers::wait_readable(other.fd(), 1.0), drivers::WaitResult::kReady);
  EXPECT_EQ(::recv(other.fd(), &byte, 1, 0), 0);
  EXPECT_EQ(emu.refused_clients(), 1);
  RobotState state;
  ASSERT_TRUE(robot.read_state(state)) << robot.last_error();
  ASSERT_TRUE(robot.send_target(state.tcp_RB)) << robot.last_error();
  robot.hold();
  EXPECT_EQ(robot.hold_report(), "tt_clear_servo_joint_buf: ok; stop: ok");
  EXPECT_EQ(emu.refused_clients(), 1) << "hold() opened a second connection beside a live one";
  EXPECT_EQ(emu.robot_state(), 0);
}

// clearAlarm: an e-stop that reads as an alarm (state 4 with the e-stop flag) is named, not cleared.
TEST(EliteConformanceStartUp, AnEstopThatReadsAsAnAlarmIsNamed) {
  EcEmulatorOptions eo = ec66_home_emulator();
  eo.robot_state = 4;
  eo.estop_reads_as_alarm = true;
  EcControllerEmulator emu(eo);
  EliteRobotOptions o = robot_options(emu);
  o.clear_alarm = true;
  EliteRobot robot(o);
  try {
    robot.connect();
    FAIL() << "connected with the e-stop pressed";
  } catch (const drivers::DriverError& e) {
    EXPECT_NE(std::string(e.what()).find("emergency stop"), std::string::npos) << e.what();
  }
  EXPECT_EQ(emu.calls("clearAlarm"), 0);
}

}  // namespace
}  // namespace hrcscan::emulator
