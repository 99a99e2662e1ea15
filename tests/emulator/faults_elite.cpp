// The Elite EC driver's reflexes against the EC controller emulator (ctest
// labels `emulator` and `faults`): each controller fault injected while
// streaming — e-stop, collision, alarm, pause, stop, servo off, mode change,
// motors unsynchronised, frozen monitor timestamp, rejected targets (answered
// with an error, or silently with response_enable 0), no reply, dropped
// connection — is reported within a few control periods with its reason, and
// the hold that follows delivers `stop` to the controller. At start a latched
// alarm or collision refuses unless the operator asked to clear it; an e-stop
// always refuses. Clean streams with a long lookahead raise no false stop.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>

#include "core/drivers/elite_robot.hpp"
#include "core/drivers/elite_rpc_client.hpp"
#include "tests/emulator/ec_controller_emulator.hpp"
#include "tests/emulator/emulator_test_support.hpp"

namespace hrcscan::emulator {
namespace {

using namespace testing;
using drivers::EliteRobot;
using drivers::EliteRobotOptions;

EliteRobotOptions robot_options(const EcControllerEmulator& emu) {
  EliteRobotOptions o;
  o.address = "127.0.0.1";
  o.command_port = emu.command_port();
  o.monitor_port = emu.monitor_port();
  o.urdf = ec66_urdf();
  o.period_s = kPeriod;
  o.lookahead_s = 0.06;
  o.monitor_stale_s = 0.04;
  return o;
}

struct FaultOutcome {
  int ticks_to_report = -1;  ///< control periods from the injection to the failing tick
  std::string reason;
  bool stop_after_fault = false;
  std::string hold_report;
};

/// Streams (moving 1.5 mm per tick along base X if `move`), injects `fault` at tick 10,
/// runs until the driver fails, holds as the Session does, and reports.
FaultOutcome stream_with_fault(EcFault fault, const std::function<void(EliteRobotOptions&)>& tweak = {},
                               bool move = false) {
  EcControllerEmulator emu(ec66_home_emulator());
  EliteRobotOptions o = robot_options(emu);
  if (tweak) tweak(o);
  EliteRobot robot(o);
  robot.connect();
  RobotState s0;
  EXPECT_TRUE(robot.read_state(s0)) << robot.last_error();
  Pose target = s0.tcp_RB;
  int ticks = 0;
  run_loop(
      150,
      [&](int k) {
        if (k == 10) emu.inject(fault);
        if (move) target.p.x() += 0.0015;
        RobotState s;
        return robot.read_state(s) && robot.send_target(target);
      },
      &ticks);
  FaultOutcome out;
  EXPECT_GE(ticks, 10) << "failed before the fault: " << robot.last_error();
  EXPECT_LT(ticks, 150) << "the fault was never reported";
  out.ticks_to_report = ticks - 10;
  out.reason = robot.last_error();
  // Later calls keep failing with the same reason.
  RobotState s;
  EXPECT_FALSE(robot.read_state(s));
  EXPECT_EQ(robot.last_error(), out.reason);
  robot.hold();
  out.hold_report = robot.hold_report();
  const auto t_fault = emu.fault_time();
  const auto t_stop = emu.last_call_time("stop");
  out.stop_after_fault = t_fault && t_stop && *t_stop > *t_fault;
  std::printf("| %-28s | %2d ticks | stop %-3s | %s | hold: %s\n",
              ::testing::UnitTest::GetInstance()->current_test_info()->name(), out.ticks_to_report,
              out.stop_after_fault ? "yes" : "no", out.reason.c_str(), out.hold_report.c_str());
  return out;
}

void expect_reflex(EcFault fault, const std::string& reason, int max_ticks = 2) {
  const FaultOutcome r = stream_with_fault(fault);
  EXPECT_NE(r.reason.find(reason), std::string::npos) << r.reason;
  EXPECT_LE(r.ticks_to_report, max_ticks) << r.reason;
  EXPECT_TRUE(r.stop_after_fault) << r.hold_report;
  EXPECT_NE(r.hold_report.find("stop: ok"), std::string::npos) << r.hold_report;
}

TEST(EliteReflexes, EmergencyStop) { expect_reflex(EcFault::kEstop, "emergency stop"); }
TEST(EliteReflexes, Collision) { expect_reflex(EcFault::kCollision, "collision"); }
TEST(EliteReflexes, Alarm) { expect_reflex(EcFault::kAlarm, "state 4 (error)"); }
TEST(EliteReflexes, Pause) { expect_reflex(EcFault::kPause, "state 1 (pause)"); }
TEST(EliteReflexes, StoppedByTheController) { expect_reflex(EcFault::kStopped, "state 0 (stop)"); }
TEST(EliteReflexes, ServoOff) { expect_reflex(EcFault::kServoOff, "servo is off"); }
TEST(EliteReflexes, ModeChange) { expect_reflex(EcFault::kModeChange, "left remote mode (mode 1)"); }
TEST(EliteReflexes, MotorsUnsynchronised) { expect_reflex(EcFault::kMotorUnsync, "encoder synchronisation"); }
// Detectable once monitor_stale_s (2 periods) has passed without an advancing timestamp.
TEST(EliteReflexes, FrozenMonitorTimestamp) { expect_reflex(EcFault::kFrozenTimestamp, "frozen monitor timestamp", 4); }
TEST(EliteReflexes, RejectedTargetAnswered) {
  expect_reflex(EcFault::kRejectTargets, "controller error reply to tt_put_servo_joint_to_buf");
}
TEST(EliteReflexes, ConnectionDroppedStillStops) {
  // The command connection is gone: hold() reconnects once for the clear and the stop.
  expect_reflex(EcFault::kDropConnection, "dropped");
}

TEST(EliteReflexes, NoReplyToTargets) {
  // stream_reply_timeout_s (0.1 s = 5 periods) without the reply owed for a target.
  const FaultOutcome r = stream_with_fault(EcFault::kNoReply);
  EXPECT_NE(r.reason.find("no reply to tt_put_servo_joint_to_buf"), std::string::npos) << r.reason;
  EXPECT_LE(r.ticks_to_report, 7) << r.reason;
  // stop was sent and carried out, though never answered.
  EXPECT_TRUE(r.stop_after_fault) << r.hold_report;
  EXPECT_NE(r.hold_report.find("stop: sent, no reply"), std::string::npos) << r.hold_report;
}

TEST(EliteReflexes, RejectedTargetSilentlyWithoutResponses) {
  // response_enable 0: the controller answers nothing, the refused targets are not played;
  // moving 1.5 mm per tick, the arm falls behind its command until the tracking limit
  // (1 deg per joint) stops it: after the lookahead (3 periods) and ~6 periods of motion.
  const FaultOutcome r = stream_with_fault(
      EcFault::kRejectTargets, [](EliteRobotOptions& o) { o.tt_response = false; }, /*move=*/true);
  // Where underflow ends TT (the strict model) the dry buffer ends it first: state 0, named.
  EXPECT_NE(r.reason.find(ec_tt_model_from_env().underflow_ends_tt ? "state 0 (stop) while streaming"
                                                                   : "does not follow its command"),
            std::string::npos)
      << r.reason;
  EXPECT_LE(r.ticks_to_report, 20) << r.reason;
  EXPECT_TRUE(r.stop_after_fault) << r.hold_report;
}

TEST(EliteReflexes, NoFalseStopWhileMovingWithALongLookahead) {
  // 0.3 s lookahead, 1.5 mm per tick for 40 ticks then still: the measured joints lag the
  // newest target by 15 ticks (~22 mm), yet match the target due now within a tight limit.
  EcControllerEmulator emu(ec66_home_emulator());
  EliteRobotOptions o = robot_options(emu);
  o.lookahead_s = 0.3;
  o.max_tracking_error_rad = JointVector::Constant(0.2 * 3.14159265358979323846 / 180.0);
  EliteRobot robot(o);
  robot.connect();
  RobotState s0;
  ASSERT_TRUE(robot.read_state(s0)) << robot.last_error();
  Pose target = s0.tcp_RB;
  double max_lag_m = 0.0;
  int ticks = 0;
  run_loop(
      70,
      [&](int k) {
        RobotState s;
        if (!robot.read_state(s)) return false;
        max_lag_m = std::max(max_lag_m, (target.p - s.tcp_RB.p).norm());
        if (k < 40) target.p.x() += 0.0015;
        return robot.send_target(target);
      },
      &ticks);
  EXPECT_EQ(ticks, 70) << robot.last_error();
  EXPECT_GT(max_lag_m, 0.01);  // the newest target was far ahead: comparing with it would stop
  robot.hold();
  EXPECT_NE(robot.hold_report().find("stop: ok"), std::string::npos) << robot.hold_report();
}

TEST(EliteReflexes, HoldSendsStopWhenTheClearFails) {
  // An error reply to tt_clear_servo_joint_buf (and a stale reply in the way) must not keep
  // stop from being sent.
  EcControllerEmulator emu(ec66_home_emulator());
  EliteRobot robot(robot_options(emu));
  robot.connect();
  RobotState s;
  ASSERT_TRUE(robot.read_state(s));
  emu.inject(EcFault::kErrorReply);  // the next request: the clear
  robot.hold();
  EXPECT_NE(robot.hold_report().find("tt_clear_servo_joint_buf: error reply"), std::string::npos)
      << robot.hold_report();
  EXPECT_NE(robot.hold_report().find("stop: ok"), std::string::npos) << robot.hold_report();
  EXPECT_FALSE(emu.tt_active());
}

TEST(EliteRpc, StaleRepliesAreSkippedNotFatal) {
  EcControllerEmulator emu(ec66_home_emulator());
  drivers::EliteRpcClient rpc;
  rpc.connect("127.0.0.1", emu.command_port(), 1.0);
  // A request whose reply nobody awaited (it timed out earlier), and one answered with an
  // error: both replies arrive before the next call's, which must still get its own.
  long id = -1;
  std::string error;
  ASSERT_TRUE(rpc.send_request("getServoStatus", "{}", id, error)) << error;
  emu.inject(EcFault::kErrorReply);
  ASSERT_TRUE(rpc.send_request("getMotorStatus", "{}", id, error)) << error;
  long mode = -1;
  ASSERT_NO_THROW(mode = drivers::rpc_int(rpc.call("getRobotMode", nlohmann::json::object(), 1.0), "getRobotMode"));
  EXPECT_EQ(mode, 2);
  // await_reply by id skips the others too.
  long a = -1, b = -1;
  ASSERT_TRUE(rpc.send_request("getRobotMode", "{}", a, error));
  ASSERT_TRUE(rpc.send_request("getRobotState", "{}", b, error));
  drivers::RpcReply reply;
  ASSERT_EQ(rpc.await_reply(b, 1.0, reply, error), drivers::EliteRpcClient::ReadStatus::kReply) << error;
  EXPECT_EQ(reply.id, b);
  EXPECT_EQ(drivers::rpc_int(reply.result, "getRobotState"), 0);
}

TEST(EliteStartUp, RefusesALatchedCollisionAndNamesIt) {
  EcEmulatorOptions eo = ec66_home_emulator();
  eo.robot_state = 5;
  EcControllerEmulator emu(eo);
  EliteRobot robot(robot_options(emu));
  try {
    robot.connect();
    FAIL() << "connect() started on a latched collision";
  } catch (const drivers::DriverError& e) {
    EXPECT_NE(std::string(e.what()).find("latched collision"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("--clear-alarm"), std::string::npos) << e.what();
  }
  EXPECT_EQ(emu.calls("clearAlarm"), 0);
  EXPECT_EQ(emu.calls("transparent_transmission_init"), 0);
  EXPECT_EQ(emu.robot_state(), 5);
}

TEST(EliteStartUp, RefusesALatchedAlarm) {
  EcEmulatorOptions eo = ec66_home_emulator();
  eo.robot_state = 4;
  EcControllerEmulator emu(eo);
  EliteRobot robot(robot_options(emu));
  EXPECT_THROW(robot.connect(), drivers::DriverError);
  EXPECT_EQ(emu.calls("clearAlarm"), 0);
}

TEST(EliteStartUp, ClearsAnAlarmOnlyWhenTheOperatorAsks) {
  EcEmulatorOptions eo = ec66_home_emulator();
  eo.robot_state = 5;
  EcControllerEmulator emu(eo);
  EliteRobotOptions o = robot_options(emu);
  o.clear_alarm = true;
  EliteRobot robot(o);
  ASSERT_NO_THROW(robot.connect());
  EXPECT_EQ(emu.calls("clearAlarm"), 1);
  EXPECT_NE(robot.cleared_alarm().find("collision"), std::string::npos) << robot.cleared_alarm();
  RobotState s;
  EXPECT_TRUE(robot.read_state(s)) << robot.last_error();
}

TEST(EliteStartUp, AnEmergencyStopAlwaysRefuses) {
  EcEmulatorOptions eo = ec66_home_emulator();
  eo.robot_state = 2;
  EcControllerEmulator emu(eo);
  EliteRobotOptions o = robot_options(emu);
  o.clear_alarm = true;
  EliteRobot robot(o);
  try {
    robot.connect();
    FAIL() << "connect() started in emergency stop";
  } catch (const drivers::DriverError& e) {
    EXPECT_NE(std::string(e.what()).find("emergency stop"), std::string::npos) << e.what();
  }
  EXPECT_EQ(emu.calls("clearAlarm"), 0);
}

TEST(EliteStartUp, NoAlarmClearedOnACleanStart) {
  EcControllerEmulator emu(ec66_home_emulator());
  EliteRobot robot(robot_options(emu));
  ASSERT_NO_THROW(robot.connect());
  EXPECT_EQ(emu.calls("clearAlarm"), 0);
  EXPECT_TRUE(robot.cleared_alarm().empty());
  EXPECT_EQ(emu.last_params("transparent_transmission_init")["response_enable"], 1);
}

}  // namespace
}  // namespace hrcscan::emulator
