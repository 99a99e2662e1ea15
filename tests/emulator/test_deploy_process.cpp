// `hrcscan deploy` as a process against the three emulators on 127.0.0.1:
// the F/T emulator reads a spring surface under the emulated arm's TCP. Each
// fault stops the session safely (no target streamed after the fault's tick,
// the TT buffer cleared and the arm stopped), leaves a readable tick log up
// to the stop, and exits non-zero with the reason; Ctrl-C stops and exits 0;
// a bad deploy.yaml exits 2 and writes nothing.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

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
  DeployProcess deploy({"--config", config.string(), kUnvalidated}, rig.dir());
  ASSERT_TRUE(deploy.started());
  ASSERT_TRUE(rig.wait_streaming(deploy, 25)) << deploy.stderr_text();
  inject(rig);
  const int code = deploy.wait(15.0);
  const std::string err = deploy.stderr_text();
  EXPECT_EQ(code, 1) << err;
  EXPECT_NE(err.find("stopped: "), std::string::npos) << err;
  EXPECT_NE(err.find(reason), std::string::npos) << err;
  // At most the tick in flight streamed a target after the fault, and the retract of a
  // stop in contact (the F/T or haptic device failed; the pose is still trusted).
  const auto t_fault = fault_time(rig);
  ASSERT_TRUE(t_fault.has_value());
  const auto times = rig.ec().tt_target_times();
  const auto after = std::count_if(times.begin(), times.end(), [&](auto t) { return t > *t_fault; });
  EXPECT_LE(after, kRetractTargets) << err;
  // The arm was told to stop after the fault (hold() sends stop whatever became of the clear).
  const auto stopped = rig.ec().last_call_time("stop");
  ASSERT_TRUE(stopped.has_value()) << err;
  EXPECT_GT(*stopped, *t_fault) << err;
  // The log is complete and readable up to the stop: ok rows, then the stop row.
  const LogSummary log = summarize_log(rig.dir() / "log.csv");
  EXPECT_GE(log.rows, 25u);
  EXPECT_LT(log.ok_rows, log.rows);
  EXPECT_LE(static_cast<long>(log.rows - log.ok_rows), 1 + kRetractTargets);
  EXPECT_EQ(log.last_safety, "driver_fault");
  EXPECT_EQ(static_cast<long>(log.rows), reported_ticks(err)) << err;
  std::printf("| %-30s | reaction %5.1f ticks | stop received yes | log complete %s (%zu rows = %ld ticks) |\n",
              name.c_str(), seconds_between(*t_fault, *stopped) / kPeriod,
              static_cast<long>(log.rows) == reported_ticks(err) && log.ok_rows + 1 == log.rows ? "yes" : "no",
              log.rows, reported_ticks(err));
  std::printf(
      "%s: exit %d, %zu log rows, %ld targets after the fault; %s", name.c_str(), code, log.rows,
      static_cast<long>(after),
      err.find("stopped") == std::string::npos ? "\n" : err.substr(err.rfind("hrcscan deploy: stopped")).c_str());
}

std::optional<Clock::time_point> ec_fault(DeployRig& r) { return r.ec().fault_time(); }

TEST(DeployProcess, RobotConnectionDropped) {
  expect_safe_stop(
      "drop", [](DeployRig& r) { r.ec().inject(EcFault::kDropConnection); }, ec_fault, "dropped");
}

TEST(DeployProcess, ErrorReply) {
  expect_safe_stop(
      "error", [](DeployRig& r) { r.ec().inject(EcFault::kErrorReply); }, ec_fault, "controller error reply");
}

TEST(DeployProcess, MalformedJson) {
  expect_safe_stop(
      "malformed", [](DeployRig& r) { r.ec().inject(EcFault::kMalformedJson); }, ec_fault, "malformed JSON");
}

TEST(DeployProcess, TruncatedMonitorFrame) {
  expect_safe_stop(
      "truncated", [](DeployRig& r) { r.ec().inject(EcFault::kTruncatedFrame); }, ec_fault, "truncated monitor frame");
}

TEST(DeployProcess, FtPacketsLostFor50ms) {
  expect_safe_stop(
      "ft", [](DeployRig& r) { r.ft().silence_for(0.05); }, [](DeployRig& r) { return r.ft().silence_start(); },
      "stale F/T data");
}

TEST(DeployProcess, HapticSilent) {
  expect_safe_stop(
      "haptic", [](DeployRig& r) { r.haptic().go_silent(); }, [](DeployRig& r) { return r.haptic().silence_start(); },
      "silent: no packet for", 0.03);
}

TEST(DeployProcess, CtrlCStopsSafelyAndExitsZero) {
  DeployRig rig("sigint");
  const fs::path config = rig.write_config();
  DeployProcess deploy({"--config", config.string(), kUnvalidated}, rig.dir());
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
  DeployProcess deploy({"--config", config.string(), kUnvalidated}, rig.dir());
  EXPECT_EQ(deploy.wait(15.0), 2);
  const std::string err = deploy.stderr_text();
  EXPECT_NE(err.find("robot.address"), std::string::npos) << err;
  EXPECT_NE(err.find("numeric IPv4"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(rig.dir() / "log.csv"));
}

/// Runs a deploy to completion (exit code; -1 if it did not end within `timeout_s`).
int run_deploy(DeployRig& rig, const std::vector<std::string>& args, double timeout_s, std::string& err) {
  DeployProcess deploy(args, rig.dir());
  const int code = deploy.wait(timeout_s);
  err = deploy.stderr_text();
  std::printf("hrcscan deploy: exit %d\n%s", code, err.c_str());
  return code;
}

// No silent defaults: without a load and a friction coefficient from a file the deploy names
// both and the verbs that identify them, and the robot is never touched.
TEST(DeployProcess, RefusesWithoutLoadAndFrictionNamingTheVerbs) {
  DeployRig rig("no_params");
  rig.params_line = "";
  const fs::path config = rig.write_config();
  std::string err;
  EXPECT_EQ(run_deploy(rig, {"--config", config.string(), kUnvalidated}, 15.0, err), 2);
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  EXPECT_NE(err.find(config.string()), std::string::npos) << err;
  EXPECT_NE(err.find("no load section"), std::string::npos) << err;
  EXPECT_NE(err.find("hrcscan calibrate"), std::string::npos) << err;
  EXPECT_NE(err.find("no friction section"), std::string::npos) << err;
  EXPECT_NE(err.find("hrcscan identify-friction"), std::string::npos) << err;
  EXPECT_TRUE(rig.ec().methods().empty());
  EXPECT_FALSE(fs::exists(rig.dir() / "log.csv"));
}

// The user's explicit choice runs, and says so at the start and in the final summary.
TEST(DeployProcess, ExplicitNoCompensationFlagsRunAndAreLogged) {
  DeployRig rig("no_comp");
  rig.params_line = "";
  const fs::path config = rig.write_config();
  std::string err;
  EXPECT_EQ(run_deploy(rig,
                       {"--config", config.string(), "--duration", "0.5", "--quiet", "--no-load-compensation",
                        "--no-friction-compensation", kUnvalidated},
                       30.0, err),
            0);
  EXPECT_NE(err.find("hrcscan deploy: no load compensation (--no-load-compensation)"), std::string::npos) << err;
  EXPECT_NE(err.find("hrcscan deploy: no friction compensation (--no-friction-compensation)"), std::string::npos)
      << err;
  EXPECT_NE(err.find("hrcscan deploy: unvalidated gains (--allow-unvalidated-gains)"), std::string::npos) << err;
  EXPECT_NE(err.find("; ran with no load compensation"), std::string::npos) << err;  // the summary line
  EXPECT_TRUE(fs::exists(rig.dir() / "log.csv"));
}

// Gains carry the latency range they were validated for; the deploy's own command latency
// (robot.lookahead_s 0.04 here, or a timing file from identify-latency) must lie in it.
TEST(DeployProcess, GainsMustBeValidatedForTheDeploysLatency) {
  DeployRig rig("validated");
  const fs::path gains = rig.dir() / "gains.yaml";
  std::ofstream(gains) << "gains: {kp: 0.08, ki: 0.1, kd: 0.3, damping_ns_per_m: 100}\n";
  rig.params_line = std::string("params: [") + HRCSCAN_DATA_DIR + "/params/emulator.yaml, " + gains.string() + "]\n";
  fs::path config = rig.write_config();
  std::string err;
  // No validated range.
  EXPECT_EQ(run_deploy(rig, {"--config", config.string()}, 15.0, err), 2);
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  EXPECT_NE(err.find(gains.string() + " state no validated latency range"), std::string::npos) << err;
  EXPECT_NE(err.find("--allow-unvalidated-gains"), std::string::npos) << err;
  // A range that does not cover 0.04 s.
  std::ofstream(gains) << "gains: {kp: 0.08, ki: 0.1, kd: 0.3, damping_ns_per_m: 100,\n"
                       << "        validated: {latency_s: [0.06, 0.12], stiffness_n_per_m: [300, 3000]}}\n";
  EXPECT_EQ(run_deploy(rig, {"--config", config.string()}, 15.0, err), 2);
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  EXPECT_NE(err.find(gains.string() + " were validated for a command latency of [0.06, 0.12] s"), std::string::npos)
      << err;
  EXPECT_NE(err.find("its command latency is 0.04 s"), std::string::npos) << err;
  EXPECT_TRUE(rig.ec().methods().empty());
  // The measured timing (identify-latency's output) says 0.07 s: covered, it runs — gains
  // with a latency schedule, of which it runs the 0.12 s set sped up to 0.07 s and says so
  // (α = (0.07 + 0.02)/(0.12 + 0.02), b = 300·α), --quiet or not.
  std::ofstream(gains) << "gains: {kp: 0.08, ki: 0.1, kd: 0.3, damping_ns_per_m: 100, reference_latency_s: 0.06,\n"
                       << "        by_latency: [{reference_latency_s: 0.12, kp: 0.1, ki: 0.2, kd: 0.01,\n"
                       << "                      damping_ns_per_m: 300}],\n"
                       << "        validated: {latency_s: [0.06, 0.12], stiffness_n_per_m: [300, 3000]}}\n";
  std::ofstream(rig.dir() / "timing.yaml") << "timing:\n  lookahead_s: 0.07\n";
  {
    std::ifstream in(config);
    std::stringstream text;
    text << in.rdbuf() << "timing_file: timing.yaml\n";
    std::ofstream(config) << text.str();
  }
  EXPECT_EQ(run_deploy(rig, {"--config", config.string(), "--duration", "0.5", "--quiet"}, 30.0, err), 0);
  EXPECT_EQ(err.find("ran with"), std::string::npos) << err;
  EXPECT_NE(err.find("the set for 0.12 s of the 2 in the latency schedule of " + gains.string() +
                     " at a command latency of 0.07 s: kp 0.1, ki 0.3111, kd 0.006429, b 192.9 N·s/m"),
            std::string::npos)
      << err;
  // The run's summary says so too.
  std::ifstream in(rig.dir() / "log.summary.json");
  const nlohmann::json summary = nlohmann::json::parse(in, nullptr, false);
  ASSERT_FALSE(summary.is_discarded());
  EXPECT_NE(summary["gains"].get<std::string>().find("the set for 0.12 s of the 2"), std::string::npos) << summary;
}

}  // namespace
}  // namespace hrcscan::emulator
