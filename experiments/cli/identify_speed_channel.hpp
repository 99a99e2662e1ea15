#pragma once
// `hrcscan identify-latency --channel speed`: the speed channel's delay and acceleration limit
// (identification/speed_channel_fit.hpp) from small speed steps of the TCP in free space. The
// plan, the collection, the rule and the timing block are identification/speed_collection.hpp;
// this opens the robot, reports and writes the file.
#include <string>

#include "core/deploy/deploy_config.hpp"
#include "identification/speed_collection.hpp"

namespace hrcscan::cli {

struct SpeedIdentifyOptions {
  std::string robot_option;                ///< --robot (for the file's header)
  std::string out;                         ///< --out
  identification::SpeedStepOptions steps;  ///< period_s: replaced by the deploy file's
};

/// Connects (command_channel speed), runs the steps, fits, writes the timing block; 0 on success.
int identify_speed_channel(deploy::DeployConfig cfg, const SpeedIdentifyOptions& options);

}  // namespace hrcscan::cli
