#pragma once
// Deploy's start-up check of the F/T scale and the load: with the probe in free
// space, the reading compensated with the calibrated load (Eqs. 19–20,
// core/control/load_compensation.hpp) must be near zero. A wrong
// counts_per_force scales every force and every force limit; a wrong load
// offsets them; either shows here as a compensated force of newtons at rest.

#include "core/deploy/deploy_config.hpp"
#include "core/deploy/deploy_devices.hpp"

namespace hrcscan::deploy {

/// What the check saw.
struct FreeSpaceCheck {
  Vec3 raw_SS = Vec3::Zero();          ///< mean raw force over the check (N)
  Vec3 expected_SS = Vec3::Zero();     ///< bias + load gravity at the start orientation (N)
  Vec3 compensated_SS = Vec3::Zero();  ///< raw − expected (N)
  long reads = 0;
};

/// Averages the F/T over `ticks` control periods at the robot's start pose and
/// compensates it with `config.params.load`. Throws drivers::DriverError ("F/T
/// sensor: start-up check: ...", naming the force, the limit, counts_per_force
/// and the load) if |compensated force| >= config.free_space_limit_n, or if a
/// device fails meanwhile.
FreeSpaceCheck check_free_space_force(DeployDevices& devices, const DeployConfig& config, int ticks = 5);

}  // namespace hrcscan::deploy
