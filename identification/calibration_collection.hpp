#pragma once
// Collecting calibration samples on a robot through the core interfaces (the
// simulator and the real drivers alike): for each orientation, turn the tool
// there about the sensor origin, wait for the reading to settle, and average it.

#include <string>
#include <vector>

#include "core/control/types.hpp"
#include "core/robot/interfaces.hpp"
#include "identification/calibration_samples.hpp"

namespace hrcscan::identification {

struct CollectionOptions {
  double control_period_s = 0.02;        ///< one target per period
  double max_angular_speed_rad_s = 0.8;  ///< slerp speed between orientations
  double min_move_s = 0.4;               ///< shortest move
  double settle_s = 0.6;                 ///< held still before averaging (servo and sensor transients)
  double average_s = 0.4;                ///< F/T readings averaged over this window
  /// Return to the start orientation between poses. The planner checks each
  /// pose reachable from the start, so the path start → pose stays on one IK
  /// branch; a direct move between two far poses may not.
  bool via_start = true;
};

/// Visits `orientations_RB_SS` in order with the sensor origin held at
/// `p_SS_RB`, and returns one sample per orientation: the measured orientation
/// (robot state, RE = SS axes) and the mean F/T reading over the averaging window.
/// Throws std::runtime_error with the device's last_error() if a call fails.
/// \param[in] tcp_in_SS  TCP origin in SS (m)
CalibrationSamples collect_calibration(RobotInterface& robot, ForceTorqueSensor& sensor, Clock& clock,
                                       const std::vector<Quat>& orientations_RB_SS, const Vec3& p_SS_RB,
                                       const Vec3& tcp_in_SS, const CollectionOptions& options = {},
                                       const std::string& name = "collected");

}  // namespace hrcscan::identification
