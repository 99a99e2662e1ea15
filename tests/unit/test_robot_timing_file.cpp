// The timing block (core/config/robot_timing_file.hpp): it round-trips, absent
// keys keep their defaults, and every bad value is an InputError naming the
// file and the key.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <unistd.h>

#include "core/config/robot_timing_file.hpp"
#include "core/deploy/deploy_config.hpp"
#include "core/deploy/deploy_preflight.hpp"
#include "core/io/input_error.hpp"

namespace hrcscan {
namespace {

namespace fs = std::filesystem;

RobotTiming parse(const std::string& yaml, const std::string& name = "t.yaml") {
  return read_robot_timing(YamlReader::parse(yaml, name).child("timing"));
}

std::string error_of(const std::string& yaml) {
  try {
    parse(yaml);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

/// A fresh directory for one test's files.
fs::path test_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("hrcscan_timing_" + std::to_string(getpid()) + "_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(RobotTimingFile, RoundTrips) {
  RobotTiming t;
  t.lookahead_s = 0.0637;
  t.monitor_period_s = 0.004;
  t.monitor_age_s = 0.0015;
  t.ft_period_s = 0.000143;
  t.jitter_s = 0.003;
  const RobotTiming u = parse(robot_timing_yaml(t));
  EXPECT_EQ(u.lookahead_s, t.lookahead_s);
  EXPECT_EQ(u.monitor_period_s, t.monitor_period_s);
  EXPECT_EQ(u.monitor_age_s, t.monitor_age_s);
  EXPECT_EQ(u.ft_period_s, t.ft_period_s);
  EXPECT_EQ(u.jitter_s, t.jitter_s);
  EXPECT_DOUBLE_EQ(u.command_latency_s(), 0.0637 + 0.0015);

  const fs::path dir = test_dir("roundtrip");
  std::ofstream(dir / "timing.yaml") << "# a comment\n" << robot_timing_yaml(t);
  EXPECT_EQ(load_robot_timing(dir / "timing.yaml").lookahead_s, 0.0637);
  fs::remove_all(dir);
}

TEST(RobotTimingFile, AbsentKeysKeepTheDefaults) {
  const RobotTiming d;
  EXPECT_EQ(d.lookahead_s, 0.1);
  EXPECT_EQ(d.monitor_period_s, 0.008);
  EXPECT_EQ(d.monitor_age_s, 0.0);
  EXPECT_EQ(d.ft_period_s, 0.001);
  EXPECT_EQ(d.jitter_s, 0.0);
  const RobotTiming t = parse("timing: {jitter_s: 0.002}\n");
  EXPECT_EQ(t.jitter_s, 0.002);
  EXPECT_EQ(t.lookahead_s, d.lookahead_s);
  EXPECT_EQ(t.monitor_period_s, d.monitor_period_s);
  EXPECT_EQ(t.ft_period_s, d.ft_period_s);
  // Over given defaults (a deploy file's lookahead), not the compiled-in ones.
  RobotTiming base;
  base.lookahead_s = 0.25;
  EXPECT_EQ(read_robot_timing(YamlReader::parse("timing: {}\n", "t.yaml").child("timing"), base).lookahead_s, 0.25);
}

TEST(RobotTimingFile, EachBadValueNamesFileAndKey) {
  for (const char* key : {"lookahead_s", "monitor_period_s", "monitor_age_s", "ft_period_s", "jitter_s"}) {
    for (const char* value : {"-0.01", ".nan", "abc", ".inf"}) {
      const std::string err = error_of(std::string("timing: {") + key + ": " + value + "}\n");
      EXPECT_NE(err.find(std::string("t.yaml: key timing.") + key + ":"), std::string::npos)
          << key << " = " << value << ": " << err;
    }
  }
  EXPECT_NE(error_of("timing: {lookahead_s: 0.005}\n").find("key timing.lookahead_s: expected a number in [0.01, 1]"),
            std::string::npos)
      << error_of("timing: {lookahead_s: 0.005}\n");
  EXPECT_NE(error_of("timing: {lookahead_s: 1.5}\n").find("key timing.lookahead_s"), std::string::npos);
  EXPECT_EQ(error_of("timing: {lookahead_s: 0.01}\n"), "");
  EXPECT_EQ(error_of("timing: {lookahead_s: 1.0}\n"), "");
  EXPECT_NE(error_of("timing: {lookahead: 0.1}\n").find("t.yaml: key timing.lookahead: unknown key"), std::string::npos)
      << error_of("timing: {lookahead: 0.1}\n");
  EXPECT_NE(error_of("nottiming: {}\n").find("t.yaml: key timing"), std::string::npos) << error_of("nottiming: {}\n");
}

TEST(RobotTimingFile, TheSpeedChannelsKeysRoundTripAndOldFilesReadAsTt) {
  RobotTiming t;
  t.command_channel = CommandChannel::kSpeed;
  t.speed_delay_s = 0.037;
  t.speed_acc_m_s2 = 0.45;
  t.speed_arot_rad_s2 = 2.5;
  t.speed_t_s = 0.08;
  t.jitter_s = 0.004;
  const RobotTiming u = parse(robot_timing_yaml(t));
  EXPECT_EQ(u.command_channel, CommandChannel::kSpeed);
  EXPECT_EQ(u.speed_delay_s, 0.037);
  EXPECT_EQ(u.speed_acc_m_s2, 0.45);
  EXPECT_EQ(u.speed_arot_rad_s2, 2.5);
  EXPECT_EQ(u.speed_t_s, 0.08);
  // The speed channel's latency is its delay (+ half the jitter), not the TT lookahead.
  EXPECT_DOUBLE_EQ(u.command_latency_s(), 0.037 + 0.002);
  // Gains are chosen for one period more (a tick's twist moves the arm during the period after it).
  EXPECT_DOUBLE_EQ(u.equivalent_latency_s(0.02), 0.037 + 0.002 + 0.02);
  // A timing file written before the speed channel: TT, its latency the lookahead.
  const RobotTiming old = parse(
      "timing: {lookahead_s: 0.2, monitor_period_s: 0.008, monitor_age_s: 0, "
      "ft_period_s: 0.001, jitter_s: 0, tt_clear_ends: true}\n");
  EXPECT_EQ(old.command_channel, CommandChannel::kTt);
  EXPECT_DOUBLE_EQ(old.command_latency_s(), 0.2);
  EXPECT_DOUBLE_EQ(old.equivalent_latency_s(0.02), 0.2);
  EXPECT_EQ(old.speed_delay_s, RobotTiming{}.speed_delay_s);
  for (const char* key : {"speed_delay_s", "speed_acc_m_s2", "speed_arot_rad_s2", "speed_t_s"}) {
    const std::string err = error_of(std::string("timing: {") + key + ": -1}\n");
    EXPECT_NE(err.find(std::string("t.yaml: key timing.") + key + ":"), std::string::npos) << err;
  }
  EXPECT_NE(error_of("timing: {command_channel: velocity}\n").find("t.yaml: key timing.command_channel"),
            std::string::npos)
      << error_of("timing: {command_channel: velocity}\n");
}

// After a brake: TT stops where it is (the queue dropped); the speed channel goes on for its
// delay, half the jitter and half the deceleration's time.
TEST(RobotTiming, TheBrakesCoastIsTheSpeedChannelsDelayAndDeceleration) {
  RobotTiming t;
  t.lookahead_s = 0.2;
  t.jitter_s = 0.004;
  EXPECT_EQ(t.brake_coast_s(0.02), 0.0);
  t.command_channel = CommandChannel::kSpeed;
  t.speed_delay_s = 0.02;
  t.speed_acc_m_s2 = 0.5;
  EXPECT_DOUBLE_EQ(t.brake_coast_s(0.02), 0.02 + 0.002 + 0.5 * 0.02 / 0.5);
  EXPECT_DOUBLE_EQ(t.brake_coast_s(0.0), 0.022);
}

TEST(RobotTimingFile, DeployTimingTakesTheRobotsChannel) {
  const fs::path dir = test_dir("deploy_channel");
  std::ofstream(dir / "a.yaml") << "robot: {command_channel: speed, speed_t_s: 0.1}\ntiming: {speed_delay_s: 0.03}\n";
  const RobotTiming a = load_deploy_timing(dir / "a.yaml");
  EXPECT_EQ(a.command_channel, CommandChannel::kSpeed);
  EXPECT_EQ(a.speed_t_s, 0.1);
  EXPECT_EQ(a.speed_delay_s, 0.03);
  std::ofstream(dir / "b.yaml") << "robot: {lookahead_s: 0.05}\n";
  EXPECT_EQ(load_deploy_timing(dir / "b.yaml").command_channel, CommandChannel::kTt);
  fs::remove_all(dir);
}

// The speed channel is one channel for the driver and the controller: the driver's delay and
// acc (robot.speed_delay_s, speed_acc_m_s2) reach the timing the controller's gains and touch
// take, deploy's preflight gives the timing's delay to the driver's tracking model and refuses a
// disagreement, and whether the delay was given at all is recorded (deploy refuses the default).
// Reading the deploy file loads no timing file: identify-latency may be about to write it.
TEST(RobotTimingFile, TheDriversSpeedModelAndTheTimingAreOneChannel) {
  const fs::path dir = test_dir("speed_one");
  const std::string head = std::string("controller: ") + HRCSCAN_DATA_DIR +
                           "/config/controller.yaml\nrobot:\n  urdf: " + HRCSCAN_DATA_DIR +
                           "/robots/elite_ec66.urdf\n  command_channel: speed\n";
  // As deploy runs it: its config, its timing, the preflight (load, friction and gains waived).
  const auto preflight = [&](const std::string& name) {
    deploy::DeployConfig c = deploy::load_deploy_config(dir / name);
    deploy::apply_deploy_preflight(
        c, load_deploy_timing(dir / name),
        {.no_load_compensation = true, .no_friction_compensation = true, .allow_unvalidated_gains = true}, name);
    return c;
  };
  std::ofstream(dir / "a.yaml") << head << "  speed_delay_s: 0.03\n  speed_acc_m_s2: 0.5\n";
  const RobotTiming a = load_deploy_timing(dir / "a.yaml");
  EXPECT_EQ(a.speed_delay_s, 0.03);
  EXPECT_EQ(a.speed_acc_m_s2, 0.5);
  const deploy::DeployConfig ca = preflight("a.yaml");
  EXPECT_EQ(ca.robot.speed_delay_s, 0.03);
  EXPECT_TRUE(ca.speed_delay_given);
  // The timing's own delay reaches the driver.
  std::ofstream(dir / "b.yaml") << head << "timing: {speed_delay_s: 0.04}\n";
  const deploy::DeployConfig cb = preflight("b.yaml");
  EXPECT_EQ(cb.robot.speed_delay_s, 0.04);
  EXPECT_TRUE(cb.speed_delay_given);
  // Two delays that disagree: refused, naming both.
  std::ofstream(dir / "c.yaml") << head << "  speed_delay_s: 0.03\ntiming: {speed_delay_s: 0.04}\n";
  try {
    (void)preflight("c.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("robot.speed_delay_s: is 0.03 s but the timing's speed_delay_s is 0.04 s"),
              std::string::npos)
        << e.what();
  }
  // None: the default, recorded as not given.
  std::ofstream(dir / "d.yaml") << head;
  EXPECT_FALSE(deploy::load_deploy_config(dir / "d.yaml").speed_delay_given);
  // A timing file yet to be written (identify-latency's --out): the deploy file still reads.
  std::ofstream(dir / "e.yaml") << head << "timing_file: not_yet.yaml\n";
  EXPECT_TRUE(deploy::load_deploy_config(dir / "e.yaml").speed_delay_given);
  fs::remove_all(dir);
}

TEST(RobotTimingFile, DeployTimingLaysTheSectionOrTheFileOverTheRobotsLookahead) {
  const fs::path dir = test_dir("deploy");
  std::ofstream(dir / "a.yaml") << "robot: {lookahead_s: 0.04}\n";
  EXPECT_EQ(load_deploy_timing(dir / "a.yaml").lookahead_s, 0.04);
  std::ofstream(dir / "b.yaml") << "robot: {lookahead_s: 0.04}\ntiming: {jitter_s: 0.004}\n";
  EXPECT_EQ(load_deploy_timing(dir / "b.yaml").lookahead_s, 0.04);
  EXPECT_DOUBLE_EQ(load_deploy_timing(dir / "b.yaml").command_latency_s(), 0.042);
  RobotTiming measured;
  measured.lookahead_s = 0.0712;
  std::ofstream(dir / "timing.yaml") << robot_timing_yaml(measured);
  std::ofstream(dir / "c.yaml") << "robot: {lookahead_s: 0.04}\ntiming_file: timing.yaml\n";
  EXPECT_EQ(load_deploy_timing(dir / "c.yaml").lookahead_s, 0.0712);
  std::ofstream(dir / "d.yaml") << "timing_file: timing.yaml\ntiming: {jitter_s: 0}\n";
  EXPECT_THROW(load_deploy_timing(dir / "d.yaml"), InputError);
  std::ofstream(dir / "e.yaml") << "timing_file: missing.yaml\n";
  try {
    load_deploy_timing(dir / "e.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("missing.yaml"), std::string::npos) << e.what();
  }
  std::ofstream(dir / "f.yaml") << "timing: {monitor_age_s: -1}\n";
  try {
    load_deploy_timing(dir / "f.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find((dir / "f.yaml").string() + ": key timing.monitor_age_s"), std::string::npos)
        << e.what();
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace hrcscan
