// `hrcscan identify-latency --robot DEPLOY.yaml` as a process against the EC
// emulator (tests/emulator/ec_controller_emulator.hpp), which plays the TT
// buffer at the lookahead the driver gives transparent_transmission_init: the
// fitted delay must be that lookahead (the loopback transports add ~0.1 ms).
// And the usual verb contract: --help, a bad deploy file (exit 2, one line), a
// driver fault (exit 1 naming it, nothing written), Ctrl-C (robot held,
// nothing written, exit 1).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <memory>

#include "core/config/robot_timing_file.hpp"
#include "tests/emulator/deploy_process.hpp"
#include "tests/emulator/ec_controller_emulator.hpp"
#include "tests/emulator/emulator_test_support.hpp"

namespace hrcscan::emulator {
namespace {

using namespace testing;

class LatencyRig {
 public:
  explicit LatencyRig(const std::string& name) {
    dir_ = fresh_test_dir("hrcscan_latency", name);
    ec_ = std::make_unique<EcControllerEmulator>(ec66_home_emulator());
  }
  ~LatencyRig() {
    ec_.reset();
    fs::remove_all(dir_);
  }
  /// deploy.yaml for the EC emulator at TT lookahead `lookahead_s` (no F/T or haptic: not used).
  fs::path write_config(double lookahead_s) const {
    const fs::path path = dir_ / "deploy.yaml";
    std::ofstream(path) << "period_s: 0.02\ncontroller: " << HRCSCAN_DATA_DIR << "/config/controller.yaml\n"
                        << "robot:\n  address: 127.0.0.1\n  command_port: " << ec_->command_port()
                        << "\n  monitor_port: " << ec_->monitor_port() << "\n  urdf: " << ec66_urdf()
                        << "\n  lookahead_s: " << lookahead_s << "\n  monitor_stale_s: 0.5\n  reply_timeout_s: 2.0\n";
    return path;
  }
  int run(const std::vector<std::string>& args, double timeout_s, std::string& err) const {
    HrcscanProcess p("identify-latency", args, dir_);
    if (!p.started()) return -2;
    const int code = p.wait(timeout_s);
    err = p.stderr_text();
    std::printf("hrcscan identify-latency: exit %d\n%s", code, err.c_str());
    return code;
  }
  const fs::path& dir() const { return dir_; }
  EcControllerEmulator& ec() { return *ec_; }

 private:
  fs::path dir_;
  std::unique_ptr<EcControllerEmulator> ec_;
};

// The emulator's arm is the TT model exactly; the 8 ms frames and the loopback add sub-ms
// errors, scheduling on a loaded machine a few ms: 5 ms bounds them.
TEST(IdentifyLatencyOnEmulator, RecoversTheLookahead) {
  for (const double lookahead : {0.02, 0.06, 0.12, 0.3}) {
    LatencyRig rig("lookahead_" + std::to_string(static_cast<int>(lookahead * 1000)));
    const fs::path config = rig.write_config(lookahead), out = rig.dir() / "timing.yaml";
    std::string err;
    ASSERT_EQ(rig.run({"--robot", config.string(), "--out", out.string(), "--joints", "5,6"}, 120.0, err), 0) << err;
    const RobotTiming t = load_robot_timing(out);
    std::printf("lookahead %.3f s: fitted %.4f s (error %+.2f ms), monitor period %.4f s, send jitter %.4f s\n",
                lookahead, t.lookahead_s, (t.lookahead_s - lookahead) * 1e3, t.monitor_period_s, t.jitter_s);
    EXPECT_NEAR(t.lookahead_s, lookahead, 0.005) << err;
    EXPECT_NEAR(t.monitor_period_s, 0.008, 0.002);
    EXPECT_NE(err.find("command delay"), std::string::npos) << err;
    EXPECT_NE(err.find("ramp lag"), std::string::npos) << err;
    // Issue 21: the TT probe reports what the emulator's model does (HRCSCAN_EC_MODEL).
    const EcTtBehaviour model = ec_tt_model_from_env();
    EXPECT_EQ(t.tt_clear_ends, model.clear_ends_tt) << ec_tt_model_name() << "\n" << err;
    EXPECT_EQ(t.tt_state_after_init, model.idle_until_queued ? 0 : 3) << ec_tt_model_name() << "\n" << err;
    if (model.clear_ends_tt) {
      // The emulator's settle (0.06 s) plus the re-init round trips, at most a few periods.
      EXPECT_GT(t.tt_reinit_s, 0.05);
      EXPECT_LT(t.tt_reinit_s, 0.25);
    }
    EXPECT_NE(err.find("TT behaviour: a clear"), std::string::npos) << err;
    const std::string text = read_text(out);
    EXPECT_NE(text.find("# lookahead_s: the TT-model delay fit"), std::string::npos) << text;
    EXPECT_NE(text.find("residual"), std::string::npos) << text;
    // The arm is back where it started.
    const JointVector q = rig.ec().joints_rad();
    EXPECT_LT((q - ec66_home()).cwiseAbs().maxCoeff(), 1e-6);
  }
}

TEST(IdentifyLatencyOnEmulator, HelpExitsZero) {
  LatencyRig rig("help");
  std::string err;
  HrcscanProcess p("identify-latency", {"--help"}, rig.dir());
  EXPECT_EQ(p.wait(30.0), 0);
  EXPECT_NE(read_text(rig.dir() / "stdout.txt").find("--robot"), std::string::npos);
}

TEST(IdentifyLatencyOnEmulator, BadDeployFileExitsTwoInOneLine) {
  LatencyRig rig("bad");
  const fs::path bad = rig.dir() / "bad.yaml", out = rig.dir() / "timing.yaml";
  std::ofstream(bad) << "period_s: 0.02\ncontroller: " << HRCSCAN_DATA_DIR
                     << "/config/controller.yaml\nrobot:\n  lookahead_s: 0.0005\n";
  std::string err;
  EXPECT_EQ(rig.run({"--robot", bad.string(), "--out", out.string()}, 30.0, err), 2);
  EXPECT_NE(err.find("robot.lookahead_s"), std::string::npos) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(rig.run({"--robot", (rig.dir() / "none.yaml").string(), "--out", out.string()}, 30.0, err), 2);
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  // A step too fast for the joint's speed limit is refused before the robot moves.
  const fs::path config = rig.write_config(0.04);
  EXPECT_EQ(rig.run({"--robot", config.string(), "--out", out.string(), "--step-deg", "8", "--joints", "1"}, 30.0, err),
            2);
  EXPECT_NE(err.find("--step-deg"), std::string::npos) << err;
  EXPECT_TRUE(rig.ec().tt_targets_deg().empty());
  EXPECT_FALSE(fs::exists(out));
}

TEST(IdentifyLatencyOnEmulator, DriverFaultExitsOneNamingItAndWritesNothing) {
  LatencyRig rig("fault");
  const fs::path config = rig.write_config(0.04), out = rig.dir() / "timing.yaml";
  HrcscanProcess p("identify-latency", {"--robot", config.string(), "--out", out.string()}, rig.dir());
  ASSERT_TRUE(p.started());
  const auto deadline = Clock::now() + std::chrono::seconds(30);
  while (rig.ec().tt_targets_deg().size() < 30 && Clock::now() < deadline && p.running())
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  rig.ec().inject(EcFault::kDropConnection);
  const int code = p.wait(30.0);
  const std::string err = p.stderr_text();
  EXPECT_EQ(code, 1) << err;
  const std::string last = err.substr(err.rfind('\n', err.size() - 2) + 1);
  // A fault during the collection: the loop's own error, "error: robot: <the driver's reason>".
  EXPECT_NE(last.find("error: robot: "), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(IdentifyLatencyOnEmulator, CtrlCHoldsTheRobotAndWritesNothing) {
  LatencyRig rig("sigint");
  const fs::path config = rig.write_config(0.04), out = rig.dir() / "timing.yaml";
  HrcscanProcess p("identify-latency", {"--robot", config.string(), "--out", out.string()}, rig.dir());
  ASSERT_TRUE(p.started());
  ASSERT_TRUE(p.wait_for_stderr("targets (", 30.0)) << p.stderr_text();
  std::this_thread::sleep_for(std::chrono::milliseconds(700));
  const auto t_int = Clock::now();
  p.interrupt();
  const int code = p.wait(30.0);
  const std::string err = p.stderr_text();
  EXPECT_EQ(code, 1) << err;
  EXPECT_NE(err.find("interrupted (Ctrl-C): the robot holds; nothing written"), std::string::npos) << err;
  const auto cleared = rig.ec().last_call_time("tt_clear_servo_joint_buf");
  ASSERT_TRUE(cleared.has_value()) << err;
  EXPECT_GT(*cleared, t_int);
  EXPECT_FALSE(rig.ec().tt_active());
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace hrcscan::emulator
