#pragma once
// The real drivers of a DeployRig's deploy.yaml in this process — EliteRobot,
// NetFtSensor and the haptic UDP receiver against the three emulators — ready for
// a Session, opened by deploy::DeployRun as `hrcscan deploy` opens them; and a robot
// wrapper that stalls the control thread once (the test hook for the watchdog and skip tests).

#include <atomic>
#include <chrono>
#include <memory>
#include <thread>

#include "core/deploy/deploy_run.hpp"
#include "tests/emulator/deploy_rig.hpp"

namespace hrcscan::emulator::testing {

/// `hrcscan deploy`'s stages 1 and 2 (deploy::DeployRun: config, preflight with the driver
/// tests' --allow-unvalidated-gains, devices, haptic, connect, free-space check) in this
/// process; the test drives its own Session on them.
inline deploy::DeployRequest in_process_request(const std::filesystem::path& config) {
  deploy::DeployRequest request;
  request.config = config;
  request.quiet = true;
  request.choices.allow_unvalidated_gains = true;  // kUnvalidated: the driver tests test the drivers
  return request;
}

struct InProcessDeploy {
  explicit InProcessDeploy(const std::filesystem::path& config) : run(in_process_request(config)) {}

  deploy::DeployRun run;
  bool opened = (run.open(), true);  // before the members below, which read the opened run
  const deploy::DeployConfig& cfg = run.config();
  deploy::DeployDevices* devices = &run.devices();
  drivers::HapticUdpDevice* haptic = &run.haptic();
  HybridController* controller = &run.controller();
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
