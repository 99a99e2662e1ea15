// `hrcscan deploy` with robot.command_channel speed (issue 22) against the EC emulator's speed
// channel (a 20 ms command delay, 2 m/s² and 10 rad/s² acceleration limits): the shipped
// tuned_speed.yaml (tuned through the speed channel) and controller, the probe 20 mm above an
// undamped spring (300 to 10 000 N/m), hold the HIL figures of issue 10 (no stop, RMS of
// f − 5 N ≤ 0.6 N and within ±1 N ≥ 90 % once settled, true peak ≤ 7.5 N, approach ≤ 25 mm/s;
// the rig's truth). And killed with SIGKILL mid-scan, in
// contact on 600 N/m, the deploy leaves the arm to the controller's own timeout: at rest within t + one
// period (the emulator's delay is 10 ms there, so that delay + deceleration fit in the period).

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <signal.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <tuple>
#include <vector>

#include "tests/emulator/deploy_process.hpp"
#include "tests/emulator/deploy_rig.hpp"
#include "tests/emulator/hil_run.hpp"
#include "tests/emulator/replay_oracle.hpp"

namespace hrcscan::emulator {
namespace {

using namespace testing;

constexpr double kSpeedT = 0.06;

std::string speed_robot_lines(double delay_s = 0.02) {
  return "  command_channel: speed\n  speed_t_s: " + std::to_string(kSpeedT) +
         "\n  speed_acc_m_s2: 1.0\n  speed_arot_rad_s2: 5.0\n  speed_delay_s: " + std::to_string(delay_s) + "\n";
}

DeployRigOptions speed_rig(double stiffness, double delay_s) {
  DeployRigOptions o;
  o.surface_stiffness_n_per_m = stiffness;
  o.surface_gap_m = 0.02;
  o.ec.speed.delay_s = delay_s;
  o.ec.speed.acc_limit_m_s2 = 2.0;
  o.ec.speed.arot_limit_rad_s2 = 10.0;
  return o;
}

const std::string kTunedParams = std::string("params: [") + HRCSCAN_DATA_DIR + "/params/emulator.yaml, " +
                                 HRCSCAN_DATA_DIR + "/params/tuned_speed.yaml]\n";

class DeploySpeedHil : public ::testing::TestWithParam<double> {};

TEST_P(DeploySpeedHil, HoldsTheForceFromTwentyMillimetres) {
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  GTEST_SKIP() << "sanitizer build: control figures are measured in the release build";
#endif
  const double stiffness = GetParam();
  DeployRig rig("speed_hil_" + std::to_string(std::lround(stiffness)), speed_rig(stiffness, 0.02));
  rig.params_line = kTunedParams;
  const double run_s = 8.0;
  const HilRun r = run_hil(rig, {"--config", rig.write_config(0.05, speed_robot_lines()).string()}, run_s);
  assert_held(r);
  EXPECT_EQ(rig.ec().calls("transparent_transmission_init"), 0);
  EXPECT_GT(rig.ec().calls("moveBySpeedl"), static_cast<long>(0.8 * run_s / kPeriod)) << r.err;
  char what[64];
  std::snprintf(what, sizeof what, "speed channel, delay 20 ms | %5.0f N/m", stiffness);
  print_hil_row(what, r.figures);
  // The touch: the speed channel has no queue for a brake to drop; the twist changes after the
  // delay and at the acceleration limit, 30 ms of coast at 20 mm/s. The early touch looks that
  // far ahead (brake_coast_s) and the approach slows to 11 mm/s for it (the controller's touch
  // bound: 7.5 N on 10 000 N/m): at 20 mm/s a tick of approach (4 N) and the coast (6 N) had
  // made a 12 N touch on 10 000 N/m.
  expect_hil_targets(r.figures);
  EXPECT_LE(r.figures.approach_m_s, 0.011 + 0.001);  // + the 50 ms window's rounding
}

INSTANTIATE_TEST_SUITE_P(Stiffness, DeploySpeedHil, ::testing::Values(300.0, 600.0, 2500.0, 5000.0, 10000.0),
                         [](const ::testing::TestParamInfo<double>& i) {
                           return std::to_string(std::lround(i.param)) + "Npm";
                         });

// A speed-channel deploy log replays as deployed with its deploy file (`hrcscan replay
// --deploy`): the touch takes the robot's timing (the brake's coast looks ahead and slows the
// approach to 11 mm/s), which replay reads from the same file, so every tick's command and brake
// are the deployed ones. Given only a latency, replay takes TT's timing (no coast), approaches
// at 20 mm/s, and differs from the first tick.
TEST(DeploySpeed, ItsTickLogReplaysAsDeployedWithTheDeployFile) {
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  GTEST_SKIP() << "sanitizer build: a tick overrun would hold where the replay does not";
#endif
  DeployRig rig("speed_replay", speed_rig(5000.0, 0.02));
  rig.params_line = kTunedParams;
  const std::filesystem::path deploy_yaml = rig.write_config(0.05, speed_robot_lines());
  const HilRun r = run_hil(rig, {"--config", deploy_yaml.string()}, 5.0);
  assert_held(r);
  // Nothing silent: the approach's speed and why it is slowed, on stderr and in the summary.
  EXPECT_NE(r.err.find("guarded approach at 11 mm/s"), std::string::npos) << r.err;
  std::ifstream summary_file(rig.dir() / "log.summary.json");
  const nlohmann::json summary = nlohmann::json::parse(summary_file, nullptr, false);
  ASSERT_TRUE(summary.contains("approach")) << summary;
  EXPECT_NE(summary["approach"].get<std::string>().find("slowed so that a touch on 10000 N/m stays within 7.5 N"),
            std::string::npos)
      << summary;
  const std::vector<std::string> params = {std::string(HRCSCAN_DATA_DIR) + "/params/emulator.yaml",
                                           std::string(HRCSCAN_DATA_DIR) + "/params/tuned_speed.yaml"};
  expect_replays_as_deployed(rig, replay_deploy_log(rig, params, {"--deploy", deploy_yaml.string()}, "replay.csv"));
  const std::filesystem::path log = rig.dir() / "log.csv";
  const std::filesystem::path as_tt = replay_deploy_log(rig, params, {"--latency", "0.02"}, "replay_tt.csv");
  const std::vector<double> deployed = log_column(log, "cmd_pz"), tt = log_column(as_tt, "cmd_pz");
  ASSERT_EQ(tt.size(), deployed.size());
  EXPECT_GT(std::abs(tt[1] - deployed[1]), 1e-4);  // a tick of 20 against 11 mm/s: 0.18 mm
}

// The ends of tuned_speed.yaml's validated delays, 10 and 30 ms (equivalent latency 30-50 ms),
// on the softest and the stiffest spring: the same figures. The coast and with it the approach
// speed follow the delay (30 ms: 40 ms of coast, 9.6 mm/s; 10 ms: 20 ms, 12.9 mm/s).
class DeploySpeedHilDelay : public ::testing::TestWithParam<std::tuple<double, double>> {};

TEST_P(DeploySpeedHilDelay, HoldsTheForceFromTwentyMillimetres) {
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  GTEST_SKIP() << "sanitizer build: control figures are measured in the release build";
#endif
  const auto [delay, stiffness] = GetParam();
  DeployRig rig(
      "speed_hil_" + std::to_string(std::lround(delay * 1e3)) + "ms_" + std::to_string(std::lround(stiffness)),
      speed_rig(stiffness, delay));
  rig.params_line = kTunedParams;
  const HilRun r = run_hil(rig, {"--config", rig.write_config(0.05, speed_robot_lines(delay)).string()}, 8.0);
  char what[64];
  std::snprintf(what, sizeof what, "speed channel, delay %2.0f ms | %5.0f N/m", delay * 1e3, stiffness);
  expect_held_to_targets(r, what);
}

INSTANTIATE_TEST_SUITE_P(DelayStiffness, DeploySpeedHilDelay,
                         ::testing::Combine(::testing::Values(0.01, 0.03), ::testing::Values(300.0, 10000.0)),
                         latency_stiffness_name);

TEST(DeploySpeed, SigkillLeavesTheArmAtRestWithinTPlusOnePeriod) {
  DeployRig rig("speed_sigkill", speed_rig(600.0, 0.01));
  rig.params_line = kTunedParams;
  const auto config = rig.write_config(0.05, speed_robot_lines());
  DeployProcess deploy({"--config", config.string(), "--duration", "20", "--quiet"}, rig.dir());
  ASSERT_TRUE(deploy.started());
  // In contact and holding: 1 s after the first touch.
  ASSERT_TRUE(wait_until(
      [&] {
        const auto s = rig.surface_samples();
        return !s.empty() && std::any_of(s.begin(), s.end(), [&](const SurfaceSample& x) {
          return x.force_n > 0.0 && std::chrono::duration<double>(s.back().t - x.t).count() > 1.0;
        });
      },
      15.0))
      << deploy.stderr_text();
  ASSERT_TRUE(deploy.running());
  const auto killed = std::chrono::steady_clock::now();
  deploy.signal(SIGKILL);
  // The arm's joints sampled every millisecond (joints_rad() plays the model to now): at rest
  // once they stop changing and stay so.
  JointVector last = rig.ec().joints_rad();
  auto still_since = std::chrono::steady_clock::now();
  while (seconds_between(killed, std::chrono::steady_clock::now()) < 1.0) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    const JointVector q = rig.ec().joints_rad();
    if ((q - last).cwiseAbs().maxCoeff() > 1e-12) still_since = std::chrono::steady_clock::now();
    last = q;
  }
  EXPECT_FALSE(rig.ec().speed_moving());
  EXPECT_EQ(rig.ec().robot_state(), 0);
  const double rest_s = seconds_between(killed, still_since);
  std::printf(
      "| speed channel SIGKILL | delay 10 ms, t %.0f ms | at rest %.1f ms after the kill (bound t + one "
      "period = %.0f ms) |\n",
      kSpeedT * 1e3, rest_s * 1e3, (kSpeedT + kPeriod) * 1e3);
  EXPECT_LE(rest_s, kSpeedT + kPeriod);
  // Nobody sent stop: the controller's own timeout stopped it.
  EXPECT_EQ(rig.ec().calls("stop"), 0);
}

}  // namespace
}  // namespace hrcscan::emulator
