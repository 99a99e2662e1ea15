#include "core/deploy/deploy_devices.hpp"

#include <filesystem>
#include <stdexcept>

#include "core/io/input_error.hpp"

namespace hrcscan::deploy {

namespace {

/// The epochs first (the members after the clock are built from these options).
DeployConfig& stamped(DeployConfig& c, const drivers::WallClock& clock) {
  c.robot.epoch = c.ft.epoch = c.haptic.epoch = clock.epoch();
  return c;
}

}  // namespace

DeployConfig load_robot_option_config(const std::string& robot_option) {
  if (!std::filesystem::is_regular_file(robot_option))
    throw InputError("--robot", "unknown robot '" + robot_option + "': no such deploy YAML file (expected sim or " +
                                    "a deploy YAML such as data/deploy/loopback.yaml)");
  return load_deploy_config(robot_option);
}

DeployDevices::DeployDevices(DeployConfig& config)
    : robot_(stamped(config, clock_).robot),
      ft_(config.ft),
      ft_where_(config.ft.address + ":" + std::to_string(config.ft.port)),
      robot_where_(config.robot.address) {}

void DeployDevices::connect(const Status& status) {
  const char* step = "F/T sensor";
  try {
    if (status) status("starting the Net F/T at " + ft_where_);
    ft_.start();
    if (status && !ft_.config_note().empty()) status("F/T sensor: " + ft_.config_note());
    step = "robot";
    if (status) status("connecting to the Elite controller at " + robot_where_);
    robot_.connect();
    if (status) status(robot_.tt_behaviour_note());
  } catch (const drivers::DriverError& e) {
    throw drivers::DriverError(std::string(step) + ": " + e.what());
  }
}

void DeployDevices::connect_robot(const Status& status) {
  try {
    if (status) status("connecting to the Elite controller at " + robot_where_);
    robot_.connect();
    if (status) status(robot_.tt_behaviour_note());
  } catch (const drivers::DriverError& e) {
    throw drivers::DriverError(std::string("robot: ") + e.what());
  }
}

RobotState DeployDevices::read_robot_state() {
  RobotState state;
  if (!robot_.read_state(state)) throw std::runtime_error("robot: read_state: " + robot_.last_error());
  return state;
}

void DeployDevices::close() {
  robot_.close();  // holds first (clears the TT buffer and stops) if still streaming
  ft_.stop();
}

}  // namespace hrcscan::deploy
