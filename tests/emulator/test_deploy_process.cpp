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

#include "core/io/tick_log.hpp"
#include "core/robot/kinematics.hpp"
#include "tests/emulator/deploy_process.hpp"
#include "tests/emulator/ec_controller_emulator.hpp"
#include "tests/emulator/emulator_test_support.hpp"
#include "tests/emulator/haptic_emulator.hpp"
#include "tests/emulator/netft_emulator.hpp"

namespace hrcscan::emulator {
namespace {

using namespace testing;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

/// A UDP port that was free a moment ago (the deploy process binds it).
std::uint16_t free_udp_port() {
  drivers::Socket probe = drivers::udp_bind("127.0.0.1", 0);
  return drivers::local_port(probe);
}

/// The three emulators, a spring surface 5 mm under the TCP, and a deploy.yaml for them.
class DeployRig {
 public:
  explicit DeployRig(const std::string& name) : chain_(SerialChain::from_urdf_file(ec66_urdf())) {
    dir_ = fresh_test_dir("hrcscan_deploy", name);
    ec_ = std::make_unique<EcControllerEmulator>(ec66_home_emulator());
    NetFtEmulatorOptions fo;
    fo.wrench = [this](double) { return surface_wrench(); };
    ft_ = std::make_unique<NetFtEmulator>(fo);
  }
  ~DeployRig() {
    haptic_.reset();
    ft_.reset();
    ec_.reset();
    fs::remove_all(dir_);
  }

  /// Writes deploy.yaml and starts the haptic sender (it needs the port).
  fs::path write_config(double haptic_stale_s = 0.05) {
    HapticEmulatorOptions ho;
    ho.port = haptic_port_;
    ho.sample = [](double) { return HapticSample{}; };  // clutch released: no teleoperation motion
    haptic_ = std::make_unique<HapticEmulator>(ho);
    const fs::path path = dir_ / "deploy.yaml";
    std::ofstream out(path);
    out << "period_s: 0.02\nduration_s: 20\nlog: " << (dir_ / "log.csv").string() << "\n"
        << "controller: " << HRCSCAN_DATA_DIR << "/config/controller.yaml\n" << params_line
        << "robot:\n  address: 127.0.0.1\n  command_port: " << ec_->command_port()
        << "\n  monitor_port: " << ec_->monitor_port() << "\n  urdf: " << ec66_urdf()
        << "\n  lookahead_s: 0.04\n  monitor_stale_s: 0.04\n"
        << "ft:\n  address: 127.0.0.1\n  port: " << ft_->port() << "\n  local_address: 127.0.0.1\n  stale_s: 0.02\n"
        << "haptic:\n  bind_address: 127.0.0.1\n  port: " << haptic_port_ << "\n  stale_s: " << haptic_stale_s
        << "\n  start_timeout_s: 5\n";
    return path;
  }

  /// Waits until the deploy has streamed `n` TT targets.
  bool wait_streaming(DeployProcess& p, std::size_t n) {
    const auto deadline = Clock::now() + std::chrono::seconds(15);
    while (Clock::now() < deadline) {
      if (ec_->tt_targets_deg().size() >= n) return true;
      if (!p.running()) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return false;
  }

  EcControllerEmulator& ec() { return *ec_; }
  NetFtEmulator& ft() { return *ft_; }
  HapticEmulator& haptic() { return *haptic_; }
  const fs::path& dir() const { return dir_; }

 private:
  Wrench surface_wrench() {
    // The environment pushes the tool up (+Z in RB) once the tip is below the surface: in SS
    // (tool Z down) that reads as negative Fz.
    const Pose tcp = chain_.fk(Eigen::VectorXd(ec_->joints_rad()));
    const double depth = std::max(0.0, 0.345 - tcp.p.z());
    Wrench w;
    w.force = tcp.q.conjugate() * Vec3(0, 0, 500.0 * depth);
    return w;
  }

  SerialChain chain_;
  fs::path dir_;
  std::unique_ptr<EcControllerEmulator> ec_;
  std::unique_ptr<NetFtEmulator> ft_;
  std::unique_ptr<HapticEmulator> haptic_;
  std::uint16_t haptic_port_ = free_udp_port();

 public:
  /// The deploy.yaml's `params` line: by default the emulators' own load and friction
  /// (data/params/emulator.yaml: weightless, unbiased, frictionless). The gains are the
  /// paper's, validated for nothing: these tests pass --allow-unvalidated-gains.
  std::string params_line = std::string("params: [") + HRCSCAN_DATA_DIR + "/params/emulator.yaml]\n";
};

/// What the fault tests deploy with (they test the drivers, not the gains).
const std::string kUnvalidated = "--allow-unvalidated-gains";

struct LogSummary {
  std::size_t rows = 0;
  std::size_t ok_rows = 0;
  std::string last_safety;
};

LogSummary summarize_log(const fs::path& path) {
  LogSummary s;
  const std::vector<ControllerInput> inputs = read_tick_log_inputs(path);  // readable: throws if not
  s.rows = inputs.size();
  std::ifstream in(path);
  std::string header, line;
  std::getline(in, header);
  std::vector<std::string> names;
  std::stringstream hs(header);
  for (std::string cell; std::getline(hs, cell, ',');) names.push_back(cell);
  const auto col = static_cast<std::size_t>(std::find(names.begin(), names.end(), "safety") - names.begin());
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ls(line);
    for (std::string cell; std::getline(ls, cell, ',');) cells.push_back(cell);
    if (col < cells.size()) {
      s.last_safety = cells[col];
      if (s.last_safety == "ok") ++s.ok_rows;
    }
  }
  return s;
}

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
  // At most the tick in flight streamed a target after the fault.
  const auto t_fault = fault_time(rig);
  ASSERT_TRUE(t_fault.has_value());
  const auto times = rig.ec().tt_target_times();
  const auto after = std::count_if(times.begin(), times.end(), [&](auto t) { return t > *t_fault; });
  EXPECT_LE(after, 1) << err;
  // The log is complete and readable up to the stop: ok rows, then the stop row.
  const LogSummary log = summarize_log(rig.dir() / "log.csv");
  EXPECT_GE(log.rows, 25u);
  EXPECT_EQ(log.ok_rows + 1, log.rows);
  EXPECT_EQ(log.last_safety, "driver_fault");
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
  // The measured timing (identify-latency's output) says 0.07 s: covered, it runs.
  std::ofstream(rig.dir() / "timing.yaml") << "timing:\n  lookahead_s: 0.07\n";
  {
    std::ifstream in(config);
    std::stringstream text;
    text << in.rdbuf() << "timing_file: timing.yaml\n";
    std::ofstream(config) << text.str();
  }
  EXPECT_EQ(run_deploy(rig, {"--config", config.string(), "--duration", "0.5", "--quiet"}, 30.0, err), 0);
  EXPECT_EQ(err.find("ran with"), std::string::npos) << err;
}

}  // namespace
}  // namespace hrcscan::emulator
