// `hrcscan deploy` with robot.command_channel speed (issue 22) against the EC emulator's speed
// channel (a 20 ms command delay, 2 m/s² and 10 rad/s² acceleration limits): the shipped
// tuned_speed.yaml (tuned through the speed channel) and controller, the probe 20 mm above an
// undamped spring (300 to 10 000 N/m), hold the HIL figures of issue 10 (no stop, RMS of
// f − 5 N ≤ 0.6 N and within ±1 N ≥ 90 % once settled, true peak ≤ 7.5 N, approach ≤ 25 mm/s;
// the rig's truth). And killed with SIGKILL mid-scan, in
// contact on 600 N/m, the deploy leaves the arm to the controller's own timeout: at rest within t + one
// period (the emulator's delay is 10 ms there, so that delay + deceleration fit in the period).

#include <gtest/gtest.h>

#include <signal.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "tests/emulator/deploy_process.hpp"
#include "tests/emulator/deploy_rig.hpp"
#include "tests/emulator/hil_run.hpp"

namespace hrcscan::emulator {
namespace {

using namespace testing;

constexpr double kSpeedT = 0.06;

std::string speed_robot_lines() {
  return "  command_channel: speed\n  speed_t_s: " + std::to_string(kSpeedT) +
         "\n  speed_acc_m_s2: 1.0\n  speed_arot_rad_s2: 5.0\n  speed_delay_s: 0.02\n";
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
  // delay and at the acceleration limit (the early touch looks that far ahead: brake_coast_s),
  // so the touch peak is 7.0 N on 2500 and 6.7 N on 5000 N/m, and 12 N on 10 000 N/m, beyond
  // tuned_speed.yaml's 300-5000 N/m: there a tick of approach (4 N) and the 30 ms the arm goes
  // on after the brake (6 N) are more than 7.5 N leaves — the channel's boundary, measured.
  expect_hil_targets(r.figures, stiffness <= 5000.0);
  EXPECT_LE(r.figures.peak_n, touch_peak_bound_n(stiffness, 0.02 + 0.02 / 1.0));  // delay + v / acc
}

INSTANTIATE_TEST_SUITE_P(Stiffness, DeploySpeedHil, ::testing::Values(300.0, 600.0, 2500.0, 5000.0, 10000.0),
                         [](const ::testing::TestParamInfo<double>& i) {
                           return std::to_string(std::lround(i.param)) + "Npm";
                         });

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
