#pragma once
// The robot and the F/T sensor of a deploy.yaml on the drivers' wall clock:
// what `hrcscan deploy` and the collection verbs (`collect-calibration`,
// `collect-friction` with --robot DEPLOY.yaml) open in the same way. The
// haptic device is deploy's own business and stays out of here.

#include <functional>
#include <string>

#include "core/drivers/elite_robot.hpp"
#include "core/drivers/netft_sensor.hpp"
#include "core/drivers/wall_clock.hpp"
#include "core/deploy/deploy_config.hpp"

namespace hrcscan::deploy {

/// The deploy.yaml a collection verb's `--robot` names (any value but `sim`).
/// Throws InputError naming it if there is no such file, or naming its key if it is malformed.
DeployConfig load_robot_option_config(const std::string& robot_option);

class DeployDevices {
 public:
  using Status = std::function<void(const std::string& text)>;

  /// Starts the clock, stamps the drivers' epochs in `config` with it (the
  /// haptic one too, for deploy) and reads the URDF (InputError on a bad file).
  /// Connects nothing.
  explicit DeployDevices(DeployConfig& config);
  DeployDevices(const DeployDevices&) = delete;
  DeployDevices& operator=(const DeployDevices&) = delete;

  /// Starts the Net F/T, then runs the Elite start-up sequence; `status` (may
  /// be empty) hears of each step. Throws drivers::DriverError whose message
  /// names the device ("F/T sensor: …", "robot: …").
  void connect(const Status& status = {});
  /// The Elite start-up sequence only (the F/T stays off): for verbs that only move the arm
  /// (`identify-latency`). Throws drivers::DriverError "robot: …".
  void connect_robot(const Status& status = {});
  /// The robot's state now (after connect()); throws std::runtime_error with the reason.
  RobotState read_robot_state();
  /// Holds and disconnects the robot, stops the F/T stream. Idempotent.
  void close();

  drivers::WallClock& clock() { return clock_; }
  drivers::EliteRobot& robot() { return robot_; }
  drivers::NetFtSensor& ft() { return ft_; }

 private:
  drivers::WallClock clock_;
  drivers::EliteRobot robot_;
  drivers::NetFtSensor ft_;
  std::string ft_where_, robot_where_;
};

}  // namespace hrcscan::deploy
