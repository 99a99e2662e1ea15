#pragma once
// The real drivers of a DeployRig's deploy.yaml in this process — EliteRobot,
// NetFtSensor and the haptic UDP receiver against the three emulators — ready for
// a Session, as `hrcscan deploy` opens them; and a robot wrapper that stalls the
// control thread once (the test hook for the watchdog and skip tests).

#include <atomic>
#include <chrono>
#include <memory>
#include <thread>

#include "core/control/hybrid_controller.hpp"
#include "core/drivers/haptic_udp.hpp"
#include "core/deploy/deploy_config.hpp"
#include "core/deploy/deploy_devices.hpp"
#include "tests/emulator/deploy_rig.hpp"

namespace hrcscan::emulator::testing {

struct InProcessDeploy {
  explicit InProcessDeploy(const std::filesystem::path& config) : cfg(deploy::load_deploy_config(config)) {
    devices = std::make_unique<deploy::DeployDevices>(cfg);  // stamps the haptic epoch in cfg too
    haptic = std::make_unique<drivers::HapticUdpDevice>(cfg.haptic);
    haptic->wait_for_first();
    devices->connect();
    controller = std::make_unique<HybridController>(cfg.controller, cfg.params);
  }
  ~InProcessDeploy() { devices->close(); }

  deploy::DeployConfig cfg;
  std::unique_ptr<deploy::DeployDevices> devices;
  std::unique_ptr<drivers::HapticUdpDevice> haptic;
  std::unique_ptr<HybridController> controller;
};

/// `robot`, except that the `stall_at`-th read_state (1-based) first sleeps `stall_s`.
class StallingRobot final : public RobotInterface {
 public:
  using Clock = std::chrono::steady_clock;
  StallingRobot(RobotInterface& robot, int stall_at, double stall_s)
      : robot_(robot), stall_at_(stall_at), stall_s_(stall_s) {}
  bool read_state(RobotState& state) override {
    if (++reads_ == stall_at_) {
      stall_start = Clock::now();
      std::this_thread::sleep_for(std::chrono::duration<double>(stall_s_));
      stall_end = Clock::now();
    }
    return robot_.read_state(state);
  }
  bool send_target(const Pose& tcp_RB) override { return robot_.send_target(tcp_RB); }
  void hold() override { robot_.hold(); }
  bool brake() override { return robot_.brake(); }
  bool taking_targets() const override { return robot_.taking_targets(); }
  bool can_relieve() const override { return robot_.can_relieve(); }
  bool relieve(const Pose& tcp_RB, double speed_m_s) override { return robot_.relieve(tcp_RB, speed_m_s); }
  const std::string& last_error() const override { return robot_.last_error(); }

  Clock::time_point stall_start{}, stall_end{};

 private:
  RobotInterface& robot_;
  int stall_at_;
  double stall_s_;
  int reads_ = 0;
};

}  // namespace hrcscan::emulator::testing
