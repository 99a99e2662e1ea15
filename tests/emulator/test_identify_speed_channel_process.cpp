// `hrcscan identify-latency --channel speed` as a process against the EC emulator's speed
// channel (issue 22): the fitted delay and acceleration limit must be the emulator's within
// 5 ms and 10 %, for two different settings; the timing block says command_channel speed.

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <memory>

#include "core/config/robot_timing_file.hpp"
#include "tests/emulator/deploy_process.hpp"
#include "tests/emulator/ec_controller_emulator.hpp"
#include "tests/emulator/emulator_test_support.hpp"

namespace hrcscan::emulator {
namespace {

using namespace testing;

TEST(IdentifyLatencySpeedChannel, RecoversTheEmulatorsDelayAndAccelerationLimit) {
  struct Setting {
    double delay_s, acc_m_s2;
  };
  for (const Setting s : {Setting{0.03, 0.3}, Setting{0.07, 0.8}}) {
    EcEmulatorOptions eo = ec66_home_emulator();
    eo.speed.delay_s = s.delay_s;
    eo.speed.acc_limit_m_s2 = s.acc_m_s2;
    EcControllerEmulator ec(eo);
    const fs::path dir = fresh_test_dir("hrcscan_speed_latency", std::to_string(std::lround(s.delay_s * 1e3)));
    const fs::path config = dir / "deploy.yaml", out = dir / "timing.yaml";
    // The commanded acc (5 m/s²) above the arm's limit, so the fit sees the limit.
    std::ofstream(config) << "period_s: 0.02\ncontroller: " << HRCSCAN_DATA_DIR << "/config/controller.yaml\n"
                          << "robot:\n  address: 127.0.0.1\n  command_port: " << ec.command_port()
                          << "\n  monitor_port: " << ec.monitor_port() << "\n  urdf: " << ec66_urdf()
                          << "\n  monitor_stale_s: 0.5\n  reply_timeout_s: 2.0\n  command_channel: speed\n"
                          << "  speed_acc_m_s2: 5.0\n  speed_t_s: 0.06\n  speed_delay_s: " << s.delay_s << "\n";
    HrcscanProcess p("identify-latency", {"--robot", config.string(), "--out", out.string(), "--channel", "speed"},
                     dir);
    ASSERT_TRUE(p.started());
    const int code = p.wait(120.0);
    const std::string err = p.stderr_text();
    ASSERT_EQ(code, 0) << err;
    EXPECT_GT(ec.calls("moveBySpeedl"), 100);
    EXPECT_EQ(ec.calls("transparent_transmission_init"), 0);
    const RobotTiming t = load_robot_timing(out);
    std::printf(
        "| speed channel, emulator delay %.0f ms, acc limit %.2f m/s^2 | fitted %.2f ms (%+.2f ms), %.3f m/s^2 "
        "(%+.1f %%) |\n",
        s.delay_s * 1e3, s.acc_m_s2, t.speed_delay_s * 1e3, (t.speed_delay_s - s.delay_s) * 1e3, t.speed_acc_m_s2,
        100.0 * (t.speed_acc_m_s2 / s.acc_m_s2 - 1.0));
    EXPECT_EQ(t.command_channel, CommandChannel::kSpeed);
    EXPECT_NEAR(t.speed_delay_s, s.delay_s, 0.005) << err;
    EXPECT_NEAR(t.speed_acc_m_s2, s.acc_m_s2, 0.1 * s.acc_m_s2) << err;
    EXPECT_EQ(t.speed_t_s, 0.06);
    EXPECT_NE(err.find("speed channel delay"), std::string::npos) << err;
    // The arm ends where it started (equal steps up and down) and at rest.
    EXPECT_FALSE(ec.speed_moving());
    EXPECT_LT((ec.joints_rad() - eo.q0_rad).norm(), 1e-3);
    fs::remove_all(dir);
  }
}

}  // namespace
}  // namespace hrcscan::emulator
