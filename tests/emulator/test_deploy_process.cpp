// `hrcscan deploy` as a process against the three emulators on 127.0.0.1:
// the F/T emulator reads a spring surface under the emulated arm's TCP. Each
// fault stops the session safely (no target streamed after the fault's tick,
// the TT buffer cleared and the arm stopped), leaves a readable tick log up
// to the stop, and exits non-zero with the reason; Ctrl-C stops and exits 0;
// a bad deploy.yaml exits 2 and writes nothing.

#include <gtest/gtest.h>


#include <algorithm>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/emulator/deploy_rig.hpp"

namespace hrcscan::emulator {
namespace {

using namespace testing;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

/// Runs deploy, injects a fault once streaming, and checks the safe stop.
void expect_safe_stop(const std::string& name, const std::function<void(DeployRig&)>& inject,
                      const std::function<std::optional<Clock::time_point>(DeployRig&)>& fault_time,
                      const std::string& reason, double haptic_stale_s = 0.05) {
  DeployRig rig(name);
  const fs::path config = rig.write_config(haptic_stale_s);
  DeployProcess deploy({"--config", config.string()}, rig.dir());
  ASSERT_TRUE(deploy.started());
  ASSERT_TRUE(rig.wait_streaming(deploy, 25)) << deploy.stderr_text();
  inject(rig);
  const int code = deploy.wait(15.0);
  const std::string err = deploy.stderr_text();
  EXPECT_EQ(code, 1) << err;
  EXPECT_NE(err.find("stopped: "), std::string::npos) << err;
  EXPECT_NE(err.find(reason), std::string::npos) << err;
  // At most the tick in flight streamed a target after the fault.
  const auto t_fault = fault_time(rig);
  ASSERT_TRUE(t_fault.has_value());
  const auto times = rig.ec().tt_target_times();
  const auto after = std::count_if(times.begin(), times.end(), [&](auto t) { return t > *t_fault; });
  EXPECT_LE(after, 1) << err;
  // The arm was told to stop after the fault (hold() sends stop whatever became of the clear).
  const auto stopped = rig.ec().last_call_time("stop");
  ASSERT_TRUE(stopped.has_value()) << err;
  EXPECT_GT(*stopped, *t_fault) << err;
  // The log is complete and readable up to the stop: ok rows, then the stop row.
  const LogSummary log = summarize_log(rig.dir() / "log.csv");
  EXPECT_GE(log.rows, 25u);
  EXPECT_EQ(log.ok_rows + 1, log.rows);
  EXPECT_EQ(log.last_safety, "driver_fault");
  EXPECT_EQ(static_cast<long>(log.rows), reported_ticks(err)) << err;
  std::printf("| %-30s | reaction %5.1f ticks | stop received yes | log complete %s (%zu rows = %ld ticks) |\n",
              name.c_str(), seconds_between(*t_fault, *stopped) / kPeriod,
              static_cast<long>(log.rows) == reported_ticks(err) && log.ok_rows + 1 == log.rows ? "yes" : "no",
              log.rows, reported_ticks(err));
  std::printf("%s: exit %d, %zu log rows, %ld targets after the fault; %s", name.c_str(), code, log.rows,
              static_cast<long>(after), err.find("stopped") == std::string::npos ? "\n" : err.substr(err.rfind("hrcscan deploy: stopped")).c_str());
}

std::optional<Clock::time_point> ec_fault(DeployRig& r) { return r.ec().fault_time(); }

TEST(DeployProcess, RobotConnectionDropped) {
  expect_safe_stop("drop", [](DeployRig& r) { r.ec().inject(EcFault::kDropConnection); }, ec_fault, "dropped");
}

TEST(DeployProcess, ErrorReply) {
  expect_safe_stop("error", [](DeployRig& r) { r.ec().inject(EcFault::kErrorReply); }, ec_fault,
                   "controller error reply");
}

TEST(DeployProcess, MalformedJson) {
  expect_safe_stop("malformed", [](DeployRig& r) { r.ec().inject(EcFault::kMalformedJson); }, ec_fault,
                   "malformed JSON");
}

TEST(DeployProcess, TruncatedMonitorFrame) {
  expect_safe_stop("truncated", [](DeployRig& r) { r.ec().inject(EcFault::kTruncatedFrame); }, ec_fault,
                   "truncated monitor frame");
}

TEST(DeployProcess, FtPacketsLostFor50ms) {
  expect_safe_stop("ft", [](DeployRig& r) { r.ft().silence_for(0.05); },
                   [](DeployRig& r) { return r.ft().silence_start(); }, "stale F/T data");
}

TEST(DeployProcess, HapticSilent) {
  expect_safe_stop("haptic", [](DeployRig& r) { r.haptic().go_silent(); },
                   [](DeployRig& r) { return r.haptic().silence_start(); }, "silent: no packet for", 0.03);
}

TEST(DeployProcess, CtrlCStopsSafelyAndExitsZero) {
  DeployRig rig("sigint");
  const fs::path config = rig.write_config();
  DeployProcess deploy({"--config", config.string()}, rig.dir());
  ASSERT_TRUE(rig.wait_streaming(deploy, 25)) << deploy.stderr_text();
  const auto t_int = Clock::now();
  deploy.interrupt();
  const int code = deploy.wait(15.0);
  const std::string err = deploy.stderr_text();
  EXPECT_EQ(code, 0) << err;
  EXPECT_NE(err.find("interrupted"), std::string::npos) << err;
  // The arm was told to stop: TT buffer cleared, then stop.
  const auto cleared = rig.ec().last_call_time("tt_clear_servo_joint_buf");
  ASSERT_TRUE(cleared.has_value()) << err;
  EXPECT_GT(*cleared, t_int);
  EXPECT_TRUE(rig.ec().last_call_time("stop").has_value());
  EXPECT_FALSE(rig.ec().tt_active());
  const LogSummary log = summarize_log(rig.dir() / "log.csv");
  EXPECT_GE(log.rows, 25u);
  EXPECT_EQ(log.ok_rows, log.rows);
}

TEST(DeployProcess, BadConfigExitsTwoAndWritesNothing) {
  DeployRig rig("bad");
  const fs::path config = rig.dir() / "bad.yaml";
  std::ofstream(config) << "period_s: 0.02\nlog: " << (rig.dir() / "log.csv").string()
                        << "\ncontroller: " << HRCSCAN_DATA_DIR << "/config/controller.yaml"
                        << "\nrobot:\n  address: robot.local\n";
  DeployProcess deploy({"--config", config.string()}, rig.dir());
  EXPECT_EQ(deploy.wait(15.0), 2);
  const std::string err = deploy.stderr_text();
  EXPECT_NE(err.find("robot.address"), std::string::npos) << err;
  EXPECT_NE(err.find("numeric IPv4"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(rig.dir() / "log.csv"));
}

}  // namespace
}  // namespace hrcscan::emulator
