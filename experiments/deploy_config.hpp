#pragma once
// deploy.yaml: everything `hrcscan deploy` needs to run the controller on the
// real robot — the three drivers' addresses, ports and settings, the control
// period, the controller configuration and parameters, the tick log path.
// Validated key by key (unknown keys rejected); paths are relative to the file.
// data/deploy/loopback.yaml documents every key with its default.

#include <filesystem>
#include <string>
#include <vector>

#include "core/control/controller_config.hpp"
#include "core/control/parameters.hpp"
#include "core/drivers/elite_robot.hpp"
#include "core/drivers/haptic_udp.hpp"
#include "core/drivers/netft_sensor.hpp"

namespace hrcscan {

struct DeployConfig {
  double period_s = 0.02;    ///< control period = the TT sample time
  double duration_s = 0.0;   ///< 0: until Ctrl-C or a stop
  std::filesystem::path log_path = "deploy_log.csv";  ///< the tick log
  ControllerConfig controller;
  Parameters params;
  drivers::EliteRobotOptions robot;
  drivers::NetFtOptions ft;
  drivers::HapticUdpOptions haptic;
  /// Deploy's start-up F/T check (ft.free_space_limit_n): in free space, with the
  /// calibrated load, |compensated force| must be below this (N).
  double free_space_limit_n = 1.0;
};

/// Reads deploy.yaml; `extra_params` (e.g. --params) are merged after the
/// file's own `params`. Throws InputError naming the file and key.
DeployConfig load_deploy_config(const std::filesystem::path& path, const std::vector<std::string>& extra_params = {});
/// The same from text; relative paths are taken from `base_dir`.
DeployConfig parse_deploy_config(const std::string& text, const std::string& name,
                                 const std::filesystem::path& base_dir,
                                 const std::vector<std::string>& extra_params = {});

}  // namespace hrcscan
