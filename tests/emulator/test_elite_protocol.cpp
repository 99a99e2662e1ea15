// The Elite EC driver against the EC controller emulator: start-up sequence,
// units and conventions, TT streaming, longer monitor frames, and each fault
// (dropped connection, error reply, malformed JSON, truncated monitor frame)
// reported within one control period with its reason.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/drivers/byte_order.hpp"
#include "core/drivers/elite_monitor_frame.hpp"
#include "core/drivers/elite_robot.hpp"
#include "core/drivers/elite_rpc_client.hpp"
#include "core/drivers/json_object_framer.hpp"
#include "tests/emulator/ec_controller_emulator.hpp"
#include "tests/emulator/emulator_test_support.hpp"

namespace hrcscan::emulator {
namespace {

using namespace testing;
using drivers::EliteRobot;
using drivers::EliteRobotOptions;

constexpr double kDeg = 3.14159265358979323846 / 180.0;

EcEmulatorOptions emulator_options() {
  EcEmulatorOptions o;
  o.urdf = ec66_urdf();
  o.q0_rad = ec66_home();
  return o;
}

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

TEST(JsonObjectFramer, SplitsObjectsWithAndWithoutNewlines) {
  drivers::JsonObjectFramer framer;
  std::string object, why;
  const std::string text = "{\"a\":\"}{\\\"\"}\n{\"b\":[1,{\"c\":2}]}{\"d\"";
  framer.append(text.data(), text.size());
  ASSERT_EQ(framer.next(object, why), drivers::JsonObjectFramer::Result::kObject);
  EXPECT_EQ(object, "{\"a\":\"}{\\\"\"}");
  ASSERT_EQ(framer.next(object, why), drivers::JsonObjectFramer::Result::kObject);
  EXPECT_EQ(object, "{\"b\":[1,{\"c\":2}]}");
  EXPECT_EQ(framer.next(object, why), drivers::JsonObjectFramer::Result::kIncomplete);
  framer.append(":1}x", 4);
  ASSERT_EQ(framer.next(object, why), drivers::JsonObjectFramer::Result::kObject);
  EXPECT_EQ(framer.next(object, why), drivers::JsonObjectFramer::Result::kMalformed);
  EXPECT_NE(why.find("malformed"), std::string::npos);
}

TEST(EliteRpc, DecodesStringResultsAndErrors) {
  drivers::RpcReply reply;
  std::string error;
  ASSERT_TRUE(drivers::parse_rpc_reply("{\"jsonrpc\":\"2.0\",\"result\":\"2\",\"id\":7}", reply, error));
  EXPECT_TRUE(reply.ok);
  EXPECT_EQ(reply.id, 7);
  EXPECT_EQ(drivers::rpc_int(reply.result, "m"), 2);
  ASSERT_TRUE(drivers::parse_rpc_reply("{\"jsonrpc\":\"2.0\",\"result\":\"[1.5,-2]\",\"id\":8}", reply, error));
  ASSERT_TRUE(reply.result.is_array());
  EXPECT_DOUBLE_EQ(reply.result[0].get<double>(), 1.5);
  ASSERT_TRUE(drivers::parse_rpc_reply("{\"jsonrpc\":\"2.0\",\"result\":\"true\",\"id\":9}", reply, error));
  EXPECT_TRUE(drivers::rpc_bool(reply.result, "m"));
  ASSERT_TRUE(drivers::parse_rpc_reply("{\"jsonrpc\":\"2.0\",\"error\":{\"code\":-1,\"message\":\"no\"},\"id\":3}",
                                       reply, error));
  EXPECT_FALSE(reply.ok);
  EXPECT_EQ(reply.error, "no");
  // The peer's text is escaped (it ends up in one line on a terminal).
  ASSERT_TRUE(drivers::parse_rpc_reply(
      "{\"jsonrpc\":\"2.0\",\"error\":{\"code\":-1,\"message\":\"no\\n\\u001b[2Jway\"},\"id\":4}", reply, error));
  EXPECT_EQ(reply.error.find('\n'), std::string::npos) << reply.error;
  EXPECT_EQ(reply.error.find('\x1b'), std::string::npos) << reply.error;
  EXPECT_NE(reply.error.find("way"), std::string::npos) << reply.error;
  // A whole float beyond long's range is not an integer result (its cast would be UB).
  EXPECT_THROW(drivers::rpc_int(nlohmann::json(4.4e52), "m"), drivers::DriverError);
  EXPECT_THROW(drivers::rpc_int(nlohmann::json(18446744073709551615ull), "m"), drivers::DriverError);
  EXPECT_EQ(drivers::rpc_int(nlohmann::json(-3.0), "m"), -3);
  EXPECT_FALSE(drivers::parse_rpc_reply("{\"jsonrpc\":\"2.0\",\"id\":3}", reply, error));
  EXPECT_FALSE(drivers::parse_rpc_reply("{\"result\":\"1\"\"id\":3}", reply, error));
}

TEST(ElitePose, MillimetreRadianRoundTrip) {
  // 100 mm along x, a turn of 90 deg about Z (rz): the tool's X points along base Y.
  const double wire[6] = {100.0, -20.0, 300.0, 0.0, 0.0, 90.0 * kDeg};
  const Pose p = drivers::elite_pose_to_si(wire);
  EXPECT_NEAR(p.p.x(), 0.1, 1e-12);
  EXPECT_NEAR(p.p.y(), -0.02, 1e-12);
  EXPECT_NEAR(p.p.z(), 0.3, 1e-12);
  EXPECT_NEAR((p.q * Vec3::UnitX() - Vec3::UnitY()).norm(), 0.0, 1e-12);
  // R = Rz(rz)·Ry(ry)·Rx(rx): check a general rotation against the product.
  const double general[6] = {0, 0, 0, 0.3, -0.4, 1.1};
  const Pose g = drivers::elite_pose_to_si(general);
  const Mat3 expected = (Eigen::AngleAxisd(1.1, Vec3::UnitZ()) * Eigen::AngleAxisd(-0.4, Vec3::UnitY()) *
                         Eigen::AngleAxisd(0.3, Vec3::UnitX()))
                            .toRotationMatrix();
  EXPECT_LT((g.q.toRotationMatrix() - expected).norm(), 1e-12);
  double back[6];
  drivers::si_pose_to_elite(g, back);
  EXPECT_NEAR(back[3], 0.3, 1e-12);
  EXPECT_NEAR(back[4], -0.4, 1e-12);
  EXPECT_NEAR(back[5], 1.1, 1e-12);
}

TEST(EliteMonitorFrame, RejectsASizeFieldThatDisagrees) {
  std::vector<std::uint8_t> frame(drivers::elite_monitor::kKnownFrameSize, 0);
  drivers::store_be<std::uint32_t>(frame.data(), 600);
  drivers::EliteMonitorFrame parsed;
  std::string error;
  EXPECT_FALSE(drivers::parse_elite_monitor_frame(frame.data(), frame.size(), parsed, error));
  drivers::store_be<std::uint32_t>(frame.data(), static_cast<std::uint32_t>(frame.size()));
  drivers::store_be_f64(frame.data() + drivers::elite_monitor::kJointOffset + 8, 12.5);
  drivers::store_be_i32(frame.data() + drivers::elite_monitor::kRobotModeOffset, 2);
  ASSERT_TRUE(drivers::parse_elite_monitor_frame(frame.data(), frame.size(), parsed, error)) << error;
  EXPECT_DOUBLE_EQ(parsed.joints_deg[1], 12.5);
  EXPECT_EQ(parsed.robot_mode, 2);
  EXPECT_TRUE(parsed.has_estop);
}

TEST(EliteRobot, StartUpSequenceAndUnits) {
  EcControllerEmulator emu(emulator_options());
  EliteRobot robot(robot_options(emu));
  ASSERT_NO_THROW(robot.connect());
  const std::vector<std::string> calls = emu.methods();
  // No clearAlarm: a latched alarm is the operator's to clear (faults_elite.cpp).
  const std::vector<std::string> expected = {"getRobotMode",   "getRobotState",  "getMotorStatus",  "syncMotorStatus",
                                             "getMotorStatus", "getServoStatus", "set_servo_status"};
  ASSERT_GE(calls.size(), expected.size());
  EXPECT_TRUE(std::equal(expected.begin(), expected.end(), calls.begin()));
  const auto pos = [&](const std::string& m) { return std::find(calls.begin(), calls.end(), m) - calls.begin(); };
  EXPECT_LT(pos("getRobotState"), pos("get_joint_pos"));
  EXPECT_EQ(std::count(calls.begin(), calls.end(), "clearAlarm"), 0);
  EXPECT_LT(pos("get_tcp_pose"), pos("transparent_transmission_init"));
  EXPECT_EQ(calls.back(), "transparent_transmission_init");
  // The servo comes on after a delay: the driver polled getServoStatus until it did.
  EXPECT_GE(std::count(calls.begin(), calls.end(), "getServoStatus"), 2);
  const nlohmann::json init = emu.last_params("transparent_transmission_init");
  EXPECT_EQ(init["t"], 20);
  EXPECT_EQ(init["lookahead"], 60);
  EXPECT_DOUBLE_EQ(init["smoothness"].get<double>(), 0.1);
  EXPECT_EQ(init["response_enable"], 1);
  EXPECT_EQ(emu.last_params("get_tcp_pose")["unit_type"], 1);

  RobotState state;
  ASSERT_TRUE(robot.read_state(state)) << robot.last_error();
  EXPECT_LT((state.q - ec66_home()).norm(), 1e-9);  // degrees on the wire, radians here
  // The URDF's home: tcp at (0.45, 0.12152, 0.35), R_RB_RE = diag(1, -1, -1).
  EXPECT_NEAR((state.tcp_RB.p - Vec3(0.45, 0.12152, 0.35)).norm(), 0.0, 1e-5);
  EXPECT_LT((state.tcp_RB.q.toRotationMatrix() - Vec3(1, -1, -1).asDiagonal().toDenseMatrix()).norm(), 1e-5);
  // The controller's own TCP (machinePose, mm + rad) agrees with the URDF's FK.
  drivers::EliteRobotOptions from_controller = robot_options(emu);
  from_controller.pose_from_controller = true;
  robot.close();
  EliteRobot robot2(from_controller);
  ASSERT_NO_THROW(robot2.connect());
  RobotState state2;
  ASSERT_TRUE(robot2.read_state(state2)) << robot2.last_error();
  EXPECT_NEAR((state2.tcp_RB.p - state.tcp_RB.p).norm(), 0.0, 1e-9);
  EXPECT_LT(state2.tcp_RB.q.angularDistance(state.tcp_RB.q), 1e-9);
}

TEST(EliteRobot, RefusesARobotNotInRemoteMode) {
  EcEmulatorOptions o = emulator_options();
  o.robot_mode = 0;
  EcControllerEmulator emu(o);
  EliteRobot robot(robot_options(emu));
  try {
    robot.connect();
    FAIL() << "connect() accepted teach mode";
  } catch (const drivers::DriverError& e) {
    EXPECT_NE(std::string(e.what()).find("remote"), std::string::npos) << e.what();
  }
}

TEST(EliteRobot, StreamsJointTargetsTheArmFollows) {
  EcEmulatorOptions eo = emulator_options();
  eo.frame_extra_bytes = 96;  // newer firmware: a longer frame still parses
  EcControllerEmulator emu(eo);
  EliteRobot robot(robot_options(emu));
  robot.connect();
  RobotState start;
  ASSERT_TRUE(robot.read_state(start)) << robot.last_error();
  // 20 mm along base X and 10 mm down, 1.5 mm per tick; then hold the target.
  Pose target = start.tcp_RB;
  const Vec3 goal = start.tcp_RB.p + Vec3(0.02, 0.0, -0.01);
  int ticks = 0;
  run_loop(
      40,
      [&](int) {
        RobotState s;
        if (!robot.read_state(s)) return false;
        const Vec3 step = goal - target.p;
        target.p += step.norm() > 0.0015 ? (step.normalized() * 0.0015).eval() : step;
        return robot.send_target(target);
      },
      &ticks);
  ASSERT_EQ(ticks, 40) << robot.last_error();
  RobotState end;
  ASSERT_TRUE(robot.read_state(end)) << robot.last_error();
  EXPECT_LT((end.tcp_RB.p - goal).norm(), 1e-5);
  EXPECT_LT(end.tcp_RB.q.angularDistance(start.tcp_RB.q), 1e-5);
  // What went over the wire: degrees of the IK solution whose FK is the goal.
  const auto targets = emu.tt_targets_deg();
  ASSERT_EQ(targets.size(), 40u);
  Eigen::VectorXd q(6);
  for (int i = 0; i < 6; ++i) q[i] = targets.back()[static_cast<std::size_t>(i)] * kDeg;
  EXPECT_LT((ChainKinematics(robot.chain()).fk(q).p - goal).norm(), 1e-5);
  EXPECT_EQ(robot.targets_sent(), 40);
  // The TT state was polled while streaming, and the driver holds on request.
  const auto calls = emu.methods();
  EXPECT_GE(std::count(calls.begin(), calls.end(), "get_transparent_transmission_state"), 2);
  robot.hold();
  EXPECT_FALSE(emu.tt_active());
}

/// Starts streaming, injects `fault` at tick 10, returns (failure latency s, reason).
std::pair<double, std::string> fault_latency(EcFault fault) {
  EcControllerEmulator emu(emulator_options());
  EliteRobot robot(robot_options(emu));
  robot.connect();
  RobotState s0;
  EXPECT_TRUE(robot.read_state(s0)) << robot.last_error();
  const Pose target = s0.tcp_RB;
  int ticks = 0;
  const auto failed_at = run_loop(
      100,
      [&](int k) {
        if (k == 10) emu.inject(fault);
        RobotState s;
        return robot.read_state(s) && robot.send_target(target);
      },
      &ticks);
  EXPECT_LT(ticks, 100) << "the fault was never reported";
  EXPECT_GE(ticks, 10) << "failed before the fault: " << robot.last_error();
  const auto injected = emu.fault_time();
  EXPECT_TRUE(injected.has_value());
  if (!injected) return {1e9, robot.last_error()};
  // Later calls keep failing with the same reason.
  RobotState s;
  EXPECT_FALSE(robot.read_state(s));
  EXPECT_FALSE(robot.send_target(target));
  // The hold that follows (the Session's) reaches the controller with stop, whatever failed.
  robot.hold();
  const auto stopped = emu.last_call_time("stop");
  EXPECT_TRUE(stopped.has_value() && *stopped > *injected) << robot.hold_report();
  EXPECT_NE(robot.hold_report().find("stop: ok"), std::string::npos) << robot.hold_report();
  return {seconds_between(*injected, failed_at), robot.last_error()};
}

TEST(EliteRobotFaults, ConnectionDropped) {
  const auto [latency, reason] = fault_latency(EcFault::kDropConnection);
  ::testing::Test::RecordProperty("latency_ms", std::to_string(latency * 1e3));
  std::printf("connection dropped: reported after %.1f ms: %s\n", latency * 1e3, reason.c_str());
  EXPECT_LE(latency, kPeriod + kSlack);
  EXPECT_NE(reason.find("dropped"), std::string::npos) << reason;
}

TEST(EliteRobotFaults, ErrorReply) {
  const auto [latency, reason] = fault_latency(EcFault::kErrorReply);
  std::printf("error reply: reported after %.1f ms: %s\n", latency * 1e3, reason.c_str());
  EXPECT_LE(latency, kPeriod + kSlack);
  EXPECT_NE(reason.find("controller error reply"), std::string::npos) << reason;
}

TEST(EliteRobotFaults, MalformedJson) {
  const auto [latency, reason] = fault_latency(EcFault::kMalformedJson);
  std::printf("malformed JSON: reported after %.1f ms: %s\n", latency * 1e3, reason.c_str());
  EXPECT_LE(latency, kPeriod + kSlack);
  EXPECT_NE(reason.find("malformed"), std::string::npos) << reason;
}

TEST(EliteRobotFaults, TruncatedMonitorFrame) {
  const auto [latency, reason] = fault_latency(EcFault::kTruncatedFrame);
  std::printf("truncated monitor frame: reported after %.1f ms: %s\n", latency * 1e3, reason.c_str());
  // Detectable once the next frame (8 ms later) lands where the rest of this one should be.
  EXPECT_LE(latency, kPeriod + 0.008 + kSlack);
  EXPECT_NE(reason.find("truncated monitor frame"), std::string::npos) << reason;
}

}  // namespace
}  // namespace hrcscan::emulator
