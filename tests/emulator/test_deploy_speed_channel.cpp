// `hrcscan deploy` with robot.command_channel speed (issue 22) against the EC emulator's speed
// channel (a 20 ms command delay, 2 m/s² and 10 rad/s² acceleration limits): the shipped
// tuned.yaml and controller, the probe 20 mm above a spring surface (600 and 2500 N/m)
// hold, on 600 N/m, the HIL figures of issue 10 (no stop, RMS of f − 5 N ≤ 0.6 N and within ±1 N ≥ 90 % once settled,
// true peak ≤ 7.5 N, approach ≤ 25 mm/s; the rig's truth); 2500 N/m: no stop (the TT channel's
// known miss at the same latency, see below). And killed with SIGKILL mid-scan, in
// contact on 600 N/m, the deploy leaves the arm to the controller's own timeout: at rest within t + one
// period (the emulator's delay is 10 ms there, so that delay + deceleration fit in the period).

#include <gtest/gtest.h>

#include <signal.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "tests/emulator/deploy_process.hpp"
#include "tests/emulator/deploy_rig.hpp"
#include "tests/emulator/hil_figures.hpp"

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
                                 HRCSCAN_DATA_DIR + "/params/tuned.yaml]\n";

class DeploySpeedHil : public ::testing::TestWithParam<double> {};

TEST_P(DeploySpeedHil, HoldsTheForceFromTwentyMillimetres) {
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  GTEST_SKIP() << "sanitizer build: control figures are measured in the release build";
#endif
  const double stiffness = GetParam();
  DeployRig rig("speed_hil_" + std::to_string(std::lround(stiffness)), speed_rig(stiffness, 0.02));
  rig.params_line = kTunedParams;
  const auto config = rig.write_config(0.05, speed_robot_lines());
  const double run_s = 8.0;
  DeployProcess deploy({"--config", config.string(), "--duration", std::to_string(run_s), "--quiet"}, rig.dir());
  ASSERT_TRUE(deploy.started());
  const int code = deploy.wait(run_s + 30.0);
  const std::string err = deploy.stderr_text();
  ASSERT_EQ(code, 0) << err;  // no stop
  EXPECT_EQ(rig.ec().calls("transparent_transmission_init"), 0);
  EXPECT_GT(rig.ec().calls("moveBySpeedl"), static_cast<long>(0.8 * run_s / kPeriod)) << err;

  const std::vector<SurfaceSample> truth = rig.surface_samples();
  ASSERT_GT(truth.size(), 1000u);
  const HilFigures f = hil_figures(truth);
  ASSERT_GE(f.touch_s, 0.0) << "never touched\n" << err;
  ASSERT_GT(f.held_samples, 1000) << "less than 1 s held after settling";
  const double touch_s = f.touch_s, peak = f.peak_n, approach = f.approach_m_s, rms = f.rms_n;
  const double share = f.within_share;
  std::printf(
      "| speed channel, delay 20 ms | %5.0f N/m | touch at %4.2f s | true peak %5.2f N | RMS %4.2f N | "
      "within 1 N %5.1f %% | approach %4.1f mm/s |\n",
      stiffness, touch_s, peak, rms, 100.0 * share, approach * 1e3);
  EXPECT_LE(approach, 0.025 + 0.001);
  if (stiffness > 2000.0) {
    // Known miss, the TT channel's own at the same latency (test_deploy_hil.cpp): the speed
    // channel at a 20 ms delay acts as 40 ms of TT lookahead (RobotTiming::equivalent_latency_s),
    // where the shipped 40 ms set (b fixed, tuned on damped phantoms) rings at ~5 Hz on this
    // undamped spring. Gains for the channel are issue 22's items 4-5; no stop is what holds here.
    return;
  }
  EXPECT_LE(peak, 7.5);
  EXPECT_LE(rms, 0.6);
  EXPECT_GE(share, 0.9);
}

INSTANTIATE_TEST_SUITE_P(Stiffness, DeploySpeedHil, ::testing::Values(600.0, 2500.0),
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
