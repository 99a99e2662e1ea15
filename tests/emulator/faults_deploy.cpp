// `hrcscan deploy` as a process against the emulators, one fault at a time
// (ctest labels `emulator` and `faults`). For each fault injected while
// streaming: exit 1 naming it, at most the tick in flight streams a target
// after it, `stop` reaches the EC emulator after it, and the tick log is
// complete (rows = the ticks deploy reports, ok rows then one driver_fault
// row). Each prints a row: fault | reaction (ticks) | stop received | log.
// At start: a collision latched by an earlier run refuses and is named;
// --clear-alarm clears it, logged; F/T counts that disagree with the sensor's
// configuration page, a malformed page, or a wrong scale seen by the
// free-space check with the calibrated load refuse, naming what to check.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "tests/emulator/deploy_rig.hpp"

namespace hrcscan::emulator {
namespace {

using namespace testing;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using FaultTime = std::function<std::optional<Clock::time_point>(DeployRig&)>;

std::optional<Clock::time_point> ec_fault(DeployRig& r) { return r.ec().fault_time(); }
std::optional<Clock::time_point> ft_fault(DeployRig& r) { return r.ft().fault_time(); }

struct FaultCase {
  std::string name;
  std::function<void(DeployRig&)> inject;
  FaultTime fault_time;
  std::string reason;
  std::string robot_extra;
  long max_targets_after = 1;
};

void expect_deploy_reflex(const std::string& name, const std::function<void(DeployRig&)>& inject,
                          const FaultTime& fault_time, const std::string& reason, const std::string& robot_extra = "",
                          long max_targets_after = 1) {
  const FaultCase c{name, inject, fault_time, reason, robot_extra, max_targets_after};
  DeployRig rig(c.name);
  const fs::path config = rig.write_config(0.05, c.robot_extra);
  DeployProcess deploy({"--config", config.string(), kUnvalidated}, rig.dir());
  ASSERT_TRUE(deploy.started());
  ASSERT_TRUE(rig.wait_streaming(deploy, 25)) << deploy.stderr_text();
  c.inject(rig);
  const int code = deploy.wait(15.0);
  const std::string err = deploy.stderr_text();
  EXPECT_EQ(code, 1) << err;
  EXPECT_NE(err.find("stopped: "), std::string::npos) << err;
  EXPECT_NE(err.find(c.reason), std::string::npos) << err;
  const auto t_fault = c.fault_time(rig);
  ASSERT_TRUE(t_fault.has_value());
  const auto times = rig.ec().tt_target_times();
  const auto after = std::count_if(times.begin(), times.end(), [&](auto t) { return t > *t_fault; });
  const auto t_stop = rig.ec().last_call_time("stop");
  const bool stop_received = t_stop.has_value() && *t_stop > *t_fault;
  const LogSummary log = summarize_log(rig.dir() / "log.csv");
  const long ticks = reported_ticks(err);
  // Ok rows, then the stop's rows (one, or the retract's while the probe was in contact).
  const bool log_complete = static_cast<long>(log.rows) == ticks && log.ok_rows < log.rows &&
                            static_cast<long>(log.rows - log.ok_rows) <= 1 + c.max_targets_after &&
                            log.last_safety == "driver_fault";
  const double reaction_ticks = stop_received ? seconds_between(*t_fault, *t_stop) / kPeriod : -1.0;
  EXPECT_TRUE(stop_received) << err;
  EXPECT_TRUE(log_complete) << "rows " << log.rows << " (" << log.ok_rows << " ok, last " << log.last_safety
                            << "), ticks " << ticks << "\n"
                            << err;
  EXPECT_LE(after, c.max_targets_after) << err;
  const std::size_t at = err.find("stopped: ");
  std::printf("| %-30s | reaction %5.1f ticks | stop received %-3s | log complete %-3s (%zu rows = %ld ticks) | %s",
              c.name.c_str(), reaction_ticks, stop_received ? "yes" : "no", log_complete ? "yes" : "no", log.rows,
              ticks, at == std::string::npos ? "\n" : err.substr(at, err.find('\n', at) - at + 1).c_str());
}

TEST(DeployReflexes, EmergencyStop) {
  expect_deploy_reflex(
      "estop", [](DeployRig& r) { r.ec().inject(EcFault::kEstop); }, ec_fault, "emergency stop");
}
TEST(DeployReflexes, Collision) {
  expect_deploy_reflex(
      "collision", [](DeployRig& r) { r.ec().inject(EcFault::kCollision); }, ec_fault, "reports a collision");
}
TEST(DeployReflexes, Alarm) {
  expect_deploy_reflex(
      "alarm", [](DeployRig& r) { r.ec().inject(EcFault::kAlarm); }, ec_fault, "state 4 (error)");
}
TEST(DeployReflexes, Pause) {
  expect_deploy_reflex(
      "pause", [](DeployRig& r) { r.ec().inject(EcFault::kPause); }, ec_fault, "state 1 (pause)");
}
TEST(DeployReflexes, StoppedByTheController) {
  expect_deploy_reflex(
      "stopped", [](DeployRig& r) { r.ec().inject(EcFault::kStopped); }, ec_fault, "state 0 (stop)");
}
TEST(DeployReflexes, ServoOff) {
  expect_deploy_reflex(
      "servo_off", [](DeployRig& r) { r.ec().inject(EcFault::kServoOff); }, ec_fault, "servo is off");
}
TEST(DeployReflexes, ModeChange) {
  expect_deploy_reflex(
      "mode_change", [](DeployRig& r) { r.ec().inject(EcFault::kModeChange); }, ec_fault, "left remote mode");
}
TEST(DeployReflexes, MotorsUnsynchronised) {
  expect_deploy_reflex(
      "motor_unsync", [](DeployRig& r) { r.ec().inject(EcFault::kMotorUnsync); }, ec_fault, "encoder synchronisation");
}
TEST(DeployReflexes, FrozenMonitorTimestamp) {
  // Seen once monitor_stale_s (2 periods) passed: up to 3 targets after it.
  expect_deploy_reflex(
      "frozen_timestamp", [](DeployRig& r) { r.ec().inject(EcFault::kFrozenTimestamp); }, ec_fault,
      "frozen monitor timestamp", "", 3);
}
TEST(DeployReflexes, RejectedTargetAnswered) {
  expect_deploy_reflex(
      "rejected_target", [](DeployRig& r) { r.ec().inject(EcFault::kRejectTargets); }, ec_fault, "target #");
}
TEST(DeployReflexes, RejectedTargetWithoutResponses) {
  // response_enable 0: no reply at all; the arm stops following the (slow, free-space)
  // approach and a tight tracking limit sees it — or, where underflow ends TT (the strict
  // model), the buffer running dry ends TT first and the state whitelist sees that.
  expect_deploy_reflex(
      "rejected_silent", [](DeployRig& r) { r.ec().inject(EcFault::kRejectTargets); }, ec_fault,
      ec_tt_model_from_env().underflow_ends_tt ? "state 0 (stop) while streaming" : "does not follow its command",
      "  tt_response: false\n  max_tracking_error_deg: 0.05\n");
}
TEST(DeployReflexes, NoReply) {
  // Seen once stream_reply_timeout_s (5 periods) passed: up to 7 targets after it.
  expect_deploy_reflex(
      "no_reply", [](DeployRig& r) { r.ec().inject(EcFault::kNoReply); }, ec_fault,
      "no reply to tt_put_servo_joint_to_buf", "", 7);
}
TEST(DeployReflexes, FtDataFrozen) {
  expect_deploy_reflex(
      "ft_frozen", [](DeployRig& r) { r.ft().freeze_data(); }, ft_fault, "frozen F/T data", "", kRetractTargets);
}
TEST(DeployReflexes, FtSequenceRestart) {
  expect_deploy_reflex(
      "ft_restart", [](DeployRig& r) { r.ft().restart_sequence(); }, ft_fault, "F/T sequence restarted", "",
      kRetractTargets);
}
TEST(DeployReflexes, FtErrorStatus) {
  expect_deploy_reflex(
      "ft_status", [](DeployRig& r) { r.ft().set_status(0x80000000u); }, ft_fault,
      "the sensor reports an error (status 0x80000000", "", kRetractTargets);
}

TEST(DeployStartUp, ALatchedCollisionRefusesUntilTheOperatorClearsIt) {
  DeployRig rig("latched");
  {
    // An earlier run ends in a collision, which the controller latches.
    DeployProcess deploy({"--config", rig.write_config().string(), kUnvalidated}, rig.dir());
    // A few targets: the guarded approach (0.02 m/s) stays clear of the rig's surface, so
    // the later run's free-space check passes.
    ASSERT_TRUE(rig.wait_streaming(deploy, 5)) << deploy.stderr_text();
    rig.ec().inject(EcFault::kCollision);
    EXPECT_EQ(deploy.wait(15.0), 1) << deploy.stderr_text();
  }
  ASSERT_EQ(rig.ec().robot_state(), 5);
  const std::size_t targets = rig.ec().tt_targets_deg().size();
  {
    // Starting deploy again does not clear it: it refuses and names it.
    DeployProcess deploy({"--config", rig.write_config().string(), kUnvalidated}, rig.dir());
    EXPECT_EQ(deploy.wait(15.0), 1) << deploy.stderr_text();
    const std::string err = deploy.stderr_text();
    EXPECT_NE(err.find("latched collision"), std::string::npos) << err;
    EXPECT_NE(err.find("--clear-alarm"), std::string::npos) << err;
    EXPECT_EQ(rig.ec().calls("clearAlarm"), 0);
    EXPECT_EQ(rig.ec().robot_state(), 5);
    EXPECT_EQ(rig.ec().tt_targets_deg().size(), targets);
  }
  {
    // The operator's explicit decision: cleared, logged (even with --quiet), and it runs.
    DeployProcess deploy(
        {"--config", rig.write_config().string(), "--clear-alarm", "--duration", "0.5", "--quiet", kUnvalidated},
        rig.dir());
    EXPECT_EQ(deploy.wait(15.0), 0) << deploy.stderr_text();
    const std::string err = deploy.stderr_text();
    EXPECT_NE(err.find("--clear-alarm: the operator cleared the latched collision (state 5"), std::string::npos) << err;
    EXPECT_EQ(rig.ec().calls("clearAlarm"), 1);
    EXPECT_GT(rig.ec().tt_targets_deg().size(), targets);
  }
}

TEST(DeployStartUp, CountsThatDisagreeWithTheSensorsPageRefuse) {
  DeployRig rig("cpf_page");
  DeployProcess deploy({"--config", rig.write_config(0.05, "", "  counts_per_force: 2000000\n").string(), kUnvalidated},
                       rig.dir());
  EXPECT_EQ(deploy.wait(15.0), 1);
  const std::string err = deploy.stderr_text();
  EXPECT_NE(err.find("counts_per_force 2000000 here vs cfgcpf 1000000 there"), std::string::npos) << err;
  EXPECT_TRUE(rig.ec().tt_targets_deg().empty());
}

TEST(DeployStartUp, AMalformedConfigurationPageIsNamed) {
  DeployRigOptions o;
  o.ft.config_reply = "HTTP/1.0 200 OK\r\n\r\n<netft><cfgcpf></cfgcpf></netft>";
  DeployRig rig("page_bad", o);
  DeployProcess deploy({"--config", rig.write_config().string(), kUnvalidated}, rig.dir());
  EXPECT_EQ(deploy.wait(15.0), 1);
  const std::string err = deploy.stderr_text();
  EXPECT_NE(err.find("malformed configuration page"), std::string::npos) << err;
  EXPECT_NE(err.find("<cfgcpf>"), std::string::npos) << err;
}

std::string load_params(DeployRig& rig, double gravity_n) {
  const fs::path p = rig.dir() / "load.yaml";
  std::ofstream(p) << "load: {gravity_n: " << gravity_n
                   << ", com_m: [0, 0, 0], force_bias_n: [0, 0, 0], torque_bias_nm: [0, 0, 0]}\n"
                   << "friction: {mu_k: 0}\n";
  return "params: [" + p.string() + "]\n";
}

TEST(DeployStartUp, FreeSpaceCheckPassesWithTheRightScaleAndLoad) {
  DeployRigOptions o;
  o.load_gravity_n = 5.0;
  DeployRig rig("free_ok", o);
  const fs::path config = rig.write_config(0.05, "", "", load_params(rig, 5.0));
  DeployProcess deploy({"--config", config.string(), "--duration", "0.5", kUnvalidated}, rig.dir());
  EXPECT_EQ(deploy.wait(15.0), 0) << deploy.stderr_text();
}

TEST(DeployStartUp, FreeSpaceCheckCatchesAWrongScaleTheSensorDoesNotReport) {
  // No configuration page (config_port 0), counts_per_force half the sensor's: every force
  // reads double, 10 N of a 5 N probe.
  DeployRigOptions o;
  o.load_gravity_n = 5.0;
  DeployRig rig("free_scale", o);
  const fs::path config =
      rig.write_config(0.05, "", "  counts_per_force: 500000\n  config_port: 0\n", load_params(rig, 5.0));
  DeployProcess deploy({"--config", config.string(), kUnvalidated}, rig.dir());
  EXPECT_EQ(deploy.wait(15.0), 1);
  const std::string err = deploy.stderr_text();
  EXPECT_NE(err.find("start-up check: in free space the compensated force is 5.00 N (limit 1.00 N)"), std::string::npos)
      << err;
  EXPECT_NE(err.find("counts_per_force (500000 counts/N)"), std::string::npos) << err;
  EXPECT_NE(err.find("gravity_n 5.000 N"), std::string::npos) << err;
  EXPECT_TRUE(rig.ec().tt_targets_deg().empty());
  EXPECT_GE(rig.ec().calls("stop"), 1);  // connected, then held
}

TEST(DeployStartUp, FreeSpaceCheckCatchesAWrongLoad) {
  DeployRig rig("free_load");  // no probe on the sensor, but the parameters say 3 N
  const fs::path config = rig.write_config(0.05, "", "", load_params(rig, 3.0));
  DeployProcess deploy({"--config", config.string(), kUnvalidated}, rig.dir());
  EXPECT_EQ(deploy.wait(15.0), 1);
  const std::string err = deploy.stderr_text();
  EXPECT_NE(err.find("compensated force is 3.00 N"), std::string::npos) << err;
}

TEST(DeployStartUp, NewKeysAreValidated) {
  DeployRig rig("keys");
  const auto expect_bad = [&](const std::string& robot, const std::string& ft, const std::string& key) {
    const fs::path config = rig.write_config(0.05, robot, ft);
    DeployProcess deploy({"--config", config.string(), kUnvalidated}, rig.dir());
    EXPECT_EQ(deploy.wait(15.0), 2) << key;
    const std::string err = deploy.stderr_text();
    EXPECT_NE(err.find(key), std::string::npos) << err;
    EXPECT_NE(err.find("deploy.yaml"), std::string::npos) << err;
  };
  expect_bad("  max_tracking_error_deg: 0\n", "", "robot.max_tracking_error_deg");
  expect_bad("  max_tracking_error_deg: [1, 1, 1]\n", "", "robot.max_tracking_error_deg");
  expect_bad("  stream_reply_timeout_s: 5\n", "", "robot.stream_reply_timeout_s");
  expect_bad("  hold_reply_timeout_s: -1\n", "", "robot.hold_reply_timeout_s");
  expect_bad("  tt_response: maybe\n", "", "robot.tt_response");
  expect_bad("", "  config_port: 70000\n", "ft.config_port");
  expect_bad("", "  free_space_limit_n: 0\n", "ft.free_space_limit_n");
}

}  // namespace
}  // namespace hrcscan::emulator
