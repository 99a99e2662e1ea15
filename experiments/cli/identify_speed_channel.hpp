#pragma once
// `hrcscan identify-latency --channel speed`: the speed channel's delay and acceleration limit
// (identification/speed_channel_fit.hpp) from small speed steps of the TCP in free space.
#include <string>

#include "core/deploy/deploy_config.hpp"

namespace hrcscan::cli {

struct SpeedIdentifyOptions {
  std::string robot_option;  ///< --robot (for the file's header)
  std::string out;           ///< --out
  double speed_m_s = 0.02;   ///< the step's speed along the axis
  double hold_s = 0.4;       ///< each speed and each rest lasts this long
  int axis = 2;              ///< 0 x, 1 y, 2 z of RB
  int repeats = 2;
};

/// Connects (command_channel speed), runs the steps, fits, writes the timing block; 0 on success.
int identify_speed_channel(deploy::DeployConfig cfg, const SpeedIdentifyOptions& options);

}  // namespace hrcscan::cli
