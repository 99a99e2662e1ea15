// validate() on the options that reach the loop (issue 24): the drivers' and the real-time
// options refuse what they cannot run with an InputError naming the key as deploy.yaml spells
// it; the devices' constructors call it; a DeployConfig built in code is checked as a whole.

#include <gtest/gtest.h>

#include <limits>
#include <string>

#include "core/deploy/deploy_config.hpp"
#include "core/drivers/elite_robot.hpp"
#include "core/drivers/haptic_udp.hpp"
#include "core/drivers/netft_sensor.hpp"
#include "core/io/errors.hpp"

namespace hrcscan {
namespace {

template <typename F>
std::string input_error_of(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(accepted)";
}

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(OptionsValidate, NetFtNamesTheKey) {
  EXPECT_NO_THROW(drivers::NetFtOptions{}.validate());
  drivers::NetFtOptions o;
  o.counts_per_force = 0.0;
  EXPECT_EQ(input_error_of([&] { o.validate("deploy.yaml"); }).rfind("deploy.yaml: ft.counts_per_force: expected", 0),
            0u);
  o = {};
  o.counts_per_torque = kNaN;
  EXPECT_NE(input_error_of([&] { o.validate(); }).find("ft.counts_per_torque"), std::string::npos);
  o = {};
  o.stale_s = -0.01;
  EXPECT_NE(input_error_of([&] { o.validate(); }).find("ft.stale_s"), std::string::npos);
  o = {};
  o.address = "sensor.local";
  EXPECT_NE(input_error_of([&] { o.validate(); }).find("ft.address: expected a numeric IPv4 address"),
            std::string::npos);
  o = {};
  o.port = 0;
  EXPECT_NE(input_error_of([&] { o.validate(); }).find("ft.port"), std::string::npos);
  o = {};
  o.config_port = 0;  // the page not read: its timeout does not matter
  o.config_timeout_s = 0.0;
  EXPECT_NO_THROW(o.validate());
  // The constructor refuses before touching a socket.
  o = {};
  o.start_timeout_s = 0.0;
  EXPECT_NE(input_error_of([&] { drivers::NetFtSensor sensor(o); }).find("Net F/T: ft.start_timeout_s"),
            std::string::npos);
}

TEST(OptionsValidate, HapticNamesTheKey) {
  EXPECT_NO_THROW(drivers::HapticUdpOptions{}.validate());
  drivers::HapticUdpOptions o;
  o.stale_s = 0.0;
  EXPECT_NE(input_error_of([&] { o.validate(); }).find("haptic.stale_s: expected a silence limit > 0 s"),
            std::string::npos);
  o = {};
  o.start_timeout_s = kNaN;
  EXPECT_NE(input_error_of([&] { o.validate(); }).find("haptic.start_timeout_s"), std::string::npos);
  o = {};
  o.bind_address = "localhost";
  EXPECT_NE(input_error_of([&] { drivers::HapticUdpDevice device(o); }).find("haptic device: haptic.bind_address"),
            std::string::npos);
  o = {};
  o.sender_address = "master";
  EXPECT_NE(input_error_of([&] { o.validate(); }).find("haptic.sender_address"), std::string::npos);
  o = {};
  o.sender_address = "0.0.0.0";  // a valid address: the device's own security rule refuses it
  EXPECT_NO_THROW(o.validate());
  o.port = 0;
  EXPECT_THROW(drivers::HapticUdpDevice{o}, drivers::DriverError);
}

TEST(OptionsValidate, EliteNamesTheKey) {
  EXPECT_NO_THROW(drivers::EliteRobotOptions{}.validate());
  drivers::EliteRobotOptions o;
  o.lookahead_s = 0.0105;  // the controller takes whole milliseconds
  EXPECT_NE(
      input_error_of([&] { o.validate("d.yaml"); }).find("d.yaml: robot.lookahead_s: expected whole milliseconds"),
      std::string::npos);
  o = {};
  o.period_s = 0.0;
  EXPECT_NE(input_error_of([&] { o.validate(); }).find("period_s: expected whole milliseconds within 2-100 ms"),
            std::string::npos);
  o = {};
  o.reply_timeout_s = kNaN;
  EXPECT_NE(input_error_of([&] { o.validate(); }).find("robot.reply_timeout_s"), std::string::npos);
  o = {};
  o.smoothness = 1.5;
  EXPECT_NE(input_error_of([&] { o.validate(); }).find("robot.smoothness"), std::string::npos);
  o = {};
  o.max_tracking_error_rad[3] = 0.0;
  EXPECT_NE(input_error_of([&] { o.validate(); }).find("for joint 4"), std::string::npos);
  o = {};
  o.address = "ec66";
  EXPECT_NE(input_error_of([&] { o.validate(); }).find("robot.address"), std::string::npos);
  // The speed channel's own keys only matter on it.
  o = {};
  o.speed_t_s = 0.001;
  EXPECT_NO_THROW(o.validate());
  o.command_channel = CommandChannel::kSpeed;
  EXPECT_NE(input_error_of([&] { o.validate(); }).find("robot.speed_t_s: expected at least the period"),
            std::string::npos);
  o.speed_t_s = 0.06;
  o.speed_acc_m_s2 = 0.0;
  EXPECT_NE(input_error_of([&] { o.validate(); }).find("robot.speed_acc_m_s2"), std::string::npos);
  // The constructor refuses before reading the URDF.
  o = {};
  o.hold_reply_timeout_s = 0.0;
  EXPECT_NE(input_error_of([&] { drivers::EliteRobot robot(o); }).find("Elite robot: robot.hold_reply_timeout_s"),
            std::string::npos);
}

TEST(OptionsValidate, RealtimeRanges) {
  EXPECT_NO_THROW(deploy::DeployRealtime{}.validate());
  deploy::DeployRealtime rt;
  rt.priority = 99;  // the watchdog runs one above: 98 is the highest
  EXPECT_NE(input_error_of([&] { rt.validate("d.yaml"); }).find("d.yaml: realtime.priority: expected 1-98, got 99"),
            std::string::npos);
  rt = {};
  rt.watchdog_periods = 1;
  EXPECT_NE(input_error_of([&] { rt.validate(); }).find("realtime.watchdog_periods"), std::string::npos);
  rt = {};
  rt.log_ring_ticks = 8;
  EXPECT_NE(input_error_of([&] { rt.validate(); }).find("realtime.log_ring_ticks"), std::string::npos);
  rt = {};
  rt.cpu = -2;
  EXPECT_NE(input_error_of([&] { rt.validate(); }).find("realtime.cpu"), std::string::npos);
}

// A DeployConfig built in code, not read from a file, is checked as a whole; and the
// error family's exit code for what validate() throws is bad input's.
TEST(OptionsValidate, DeployConfigAsAWhole) {
  deploy::DeployConfig c;
  EXPECT_NO_THROW(deploy::validate(c, "built in code"));
  c.period_s = 0.0;
  const std::string e = input_error_of([&] { deploy::validate(c, "built in code"); });
  EXPECT_EQ(e.rfind("built in code: period_s", 0), 0u) << e;
  EXPECT_EQ(exit_code(InputError("x", "y")), 2);
  c = {};
  c.ft.stale_s = 0.0;
  EXPECT_NE(input_error_of([&] { deploy::validate(c, "built in code"); }).find("ft.stale_s"), std::string::npos);
  const deploy::DeployConfig d;
  const SessionOptions s = deploy::session_options(d);
  EXPECT_EQ(s.period_s, d.period_s);
  EXPECT_EQ(s.watchdog_periods, d.realtime.watchdog_periods);
  EXPECT_EQ(s.max_consecutive_overruns, d.realtime.max_consecutive_overruns);
  EXPECT_TRUE(s.end_on_stop);
}

TEST(ErrorFamily, ExitCodes) {
  EXPECT_EQ(exit_code(InputError("f.yaml", "bad")), 2);
  EXPECT_EQ(exit_code(deploy::RealtimeError("SCHED_FIFO refused")), 2);
  EXPECT_EQ(exit_code(drivers::DriverError("robot: no answer")), 1);
  EXPECT_EQ(exit_code(std::runtime_error("disk full")), 1);
  EXPECT_TRUE(is_named_error(drivers::DriverError("x")));
  EXPECT_FALSE(is_named_error(std::runtime_error("x")));
}

}  // namespace
}  // namespace hrcscan
