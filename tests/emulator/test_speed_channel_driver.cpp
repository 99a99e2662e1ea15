// The speed channel (issue 22) through EliteRobot against the EC emulator: what goes on the
// wire (moveBySpeedl's v in mm/s and rad/s or deg/s, acc in mm/s², t in s; each sign), that the
// arm follows, that a unit mismatch and a refused command stop (the tracking reflex, the reply
// check), and hold(): stopl, then stop, the arm at rest.

#include <gtest/gtest.h>

#include <cmath>

#include "core/drivers/elite_robot.hpp"
#include "tests/emulator/ec_controller_emulator.hpp"
#include "tests/emulator/emulator_test_support.hpp"

namespace hrcscan::emulator {
namespace {

using namespace testing;
using drivers::EliteRobot;
using drivers::EliteRobotOptions;

constexpr double kDeg = 3.14159265358979323846 / 180.0;

EcEmulatorOptions emulator_options(bool degrees = false) {
  EcEmulatorOptions o = ec66_home_emulator();
  o.speed.delay_s = 0.02;
  o.speed.acc_limit_m_s2 = 2.0;
  o.speed.arot_limit_rad_s2 = 10.0;
  o.speed.rotation_in_degrees = degrees;
  return o;
}

EliteRobotOptions robot_options(const EcControllerEmulator& emu, bool degrees = false) {
  EliteRobotOptions o;
  o.command_port = emu.command_port();
  o.monitor_port = emu.monitor_port();
  o.urdf = ec66_urdf();
  o.period_s = kPeriod;
  o.monitor_stale_s = 0.04;
  o.command_channel = CommandChannel::kSpeed;
  o.speed_t_s = 0.06;
  o.speed_acc_m_s2 = 1.5;
  o.speed_arot_rad_s2 = 4.0;
  o.speed_rotation_in_degrees = degrees;
  o.speed_delay_s = 0.02;
  return o;
}

/// Streams `ticks` targets moving at `v` (m/s, RB) and turning at `w` (rad/s, RB) from the
/// pose measured at start, reading the state each tick; false on the first failure.
bool stream(EliteRobot& robot, int ticks, const Vec3& v, const Vec3& w, Pose& start, std::string& error) {
  RobotState s;
  if (!robot.read_state(s)) return error = robot.last_error(), false;
  start = s.tcp_RB;
  Pose target = start;
  bool ok = true;
  run_loop(ticks, [&](int) {
    if (!robot.read_state(s)) return ok = false;
    target.p += v * kPeriod;
    const double a = w.norm() * kPeriod;
    if (a > 0.0) target.q = (Quat(Eigen::AngleAxisd(a, w.normalized())) * target.q).normalized();
    if (!robot.send_target(target)) return ok = false;
    return true;
  });
  if (!ok) error = robot.last_error();
  return ok;
}

class SpeedChannelUnits : public ::testing::TestWithParam<bool> {};

TEST_P(SpeedChannelUnits, WireUnitsSignsAndTheArmFollows) {
  const bool degrees = GetParam();
  EcControllerEmulator emu(emulator_options(degrees));
  EliteRobot robot(robot_options(emu, degrees));
  ASSERT_NO_THROW(robot.connect());
  // No TT on the speed channel.
  EXPECT_EQ(emu.calls("transparent_transmission_init"), 0);
  const Vec3 v(0.01, -0.005, 0.008);  // m/s, each axis its own sign
  const Vec3 w(0.0, 0.0, -0.05);      // rad/s about −z of RB
  Pose start;
  std::string error;
  ASSERT_TRUE(stream(robot, 50, v, w, start, error)) << error;
  const nlohmann::json p = emu.last_params("moveBySpeedl");
  ASSERT_TRUE(p.is_object());
  // On the wire: mm/s; the rotation in rad/s or deg/s; acc in mm/s²; arot in rad/s² or deg/s²; t in s.
  const double r = degrees ? 1.0 / kDeg : 1.0;
  EXPECT_NEAR(p["v"][0].get<double>(), 10.0, 1e-3);
  EXPECT_NEAR(p["v"][1].get<double>(), -5.0, 1e-3);
  EXPECT_NEAR(p["v"][2].get<double>(), 8.0, 1e-3);
  EXPECT_NEAR(p["v"][3].get<double>(), 0.0, 1e-6);
  EXPECT_NEAR(p["v"][4].get<double>(), 0.0, 1e-6);
  EXPECT_NEAR(p["v"][5].get<double>(), -0.05 * r, 1e-6 * r);
  EXPECT_NEAR(p["acc"].get<double>(), 1500.0, 1e-6);
  EXPECT_NEAR(p["arot"].get<double>(), 4.0 * r, 1e-6 * r);
  EXPECT_NEAR(p["t"].get<double>(), 0.06, 1e-9);
  // The emulator read the same twist in SI.
  const auto commands = emu.speed_commands();
  ASSERT_GE(commands.size(), 49u);
  EXPECT_NEAR((commands.back().second.head<3>() - v).norm(), 0.0, 1e-8);
  EXPECT_NEAR((commands.back().second.tail<3>() - w).norm(), 0.0, 1e-8);
  // The arm moved with them: 1 s at v (less the delay and the ramp), each axis' sign.
  RobotState s;
  ASSERT_TRUE(robot.read_state(s)) << robot.last_error();
  const Vec3 moved = s.tcp_RB.p - start.p;
  for (int i = 0; i < 3; ++i) {
    EXPECT_GT(moved[i] * v[i], 0.0) << "axis " << i;
    EXPECT_NEAR(moved[i], v[i] * 50 * kPeriod, std::fabs(v[i]) * 0.08) << "axis " << i;
  }
  const Eigen::AngleAxisd turned(s.tcp_RB.q * start.q.conjugate());
  EXPECT_NEAR(turned.angle(), 0.05 * 50 * kPeriod, 0.05 * 0.08);
  EXPECT_LT(turned.axis().z(), -0.999);  // about −z
  // hold: stopl with the configured acc (mm/s²), then stop; the arm comes to rest.
  robot.hold();
  const auto calls = emu.methods();
  ASSERT_GE(calls.size(), 2u);
  EXPECT_EQ(calls[calls.size() - 2], "stopl");
  EXPECT_EQ(calls.back(), "stop");
  EXPECT_NEAR(emu.last_params("stopl")["acc"].get<double>(), 1500.0, 1e-6);
  EXPECT_NE(robot.hold_report().find("stopl: ok; stop: ok"), std::string::npos) << robot.hold_report();
  EXPECT_TRUE(wait_until([&] { return !emu.speed_moving(); }, 1.0));
  EXPECT_EQ(emu.robot_state(), 0);
}

INSTANTIATE_TEST_SUITE_P(RotationUnit, SpeedChannelUnits, ::testing::Values(false, true),
                         [](const ::testing::TestParamInfo<bool>& i) { return i.param ? "deg" : "rad"; });

TEST(SpeedChannel, ARotationUnitMismatchIsCaughtByTheTrackingReflex) {
  // The driver sends deg/s, the controller reads rad/s: the arm turns 57 times too fast.
  EcControllerEmulator emu(emulator_options(false));
  EliteRobot robot(robot_options(emu, true));
  ASSERT_NO_THROW(robot.connect());
  Pose start;
  std::string error;
  EXPECT_FALSE(stream(robot, 50, Vec3::Zero(), Vec3(0.0, 0.0, 0.01), start, error));
  EXPECT_NE(error.find("does not turn as its speed commands say"), std::string::npos) << error;
}

TEST(SpeedChannel, AStalledArmIsCaughtByTheTrackingReflex) {
  // An arm that lags: its acceleration limit far below what the model assumes.
  EcEmulatorOptions eo = emulator_options();
  eo.speed.acc_limit_m_s2 = 0.02;
  EcControllerEmulator emu(eo);
  EliteRobot robot(robot_options(emu));
  ASSERT_NO_THROW(robot.connect());
  Pose start;
  std::string error;
  EXPECT_FALSE(stream(robot, 50, Vec3(0.0, 0.0, 0.05), Vec3::Zero(), start, error));
  EXPECT_NE(error.find("the TCP does not follow its speed commands"), std::string::npos) << error;
}

TEST(SpeedChannel, ARefusedCommandStopsNamingIt) {
  EcControllerEmulator emu(emulator_options());
  EliteRobot robot(robot_options(emu));
  ASSERT_NO_THROW(robot.connect());
  Pose start;
  std::string error;
  ASSERT_TRUE(stream(robot, 5, Vec3(0.0, 0.0, 0.005), Vec3::Zero(), start, error)) << error;
  emu.inject(EcFault::kRejectTargets);
  EXPECT_FALSE(stream(robot, 10, Vec3(0.0, 0.0, 0.005), Vec3::Zero(), start, error));
  EXPECT_NE(error.find("controller error reply to moveBySpeedl"), std::string::npos) << error;
}

TEST(SpeedChannel, TheArmStopsByItselfWhenCommandsStop) {
  EcControllerEmulator emu(emulator_options());
  EliteRobot robot(robot_options(emu));
  ASSERT_NO_THROW(robot.connect());
  Pose start;
  std::string error;
  ASSERT_TRUE(stream(robot, 25, Vec3(0.02, 0.0, 0.0), Vec3::Zero(), start, error)) << error;
  const auto last = emu.speed_commands().back().first;
  // No hold, no more commands: the emulator's arm holds the twist for t after it takes effect
  // (delay 20 ms), then decelerates at 1.5 m/s² (20 mm/s: 13 ms).
  ASSERT_TRUE(wait_until([&] { return !emu.speed_moving(); }, 1.0));
  const double rest_s = seconds_between(last, *emu.speed_rest_time());
  EXPECT_GT(rest_s, 0.02 + 0.06);
  EXPECT_LT(rest_s, 0.02 + 0.06 + 0.0134 + 0.008 + kSlack);  // + one monitor frame (the update's grain)
  EXPECT_EQ(emu.robot_state(), 0);
}

}  // namespace
}  // namespace hrcscan::emulator
