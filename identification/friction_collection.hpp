#pragma once
// Collecting friction samples on a robot through the core interfaces (the
// paper's Fig. 3): press the probe on the surface at a constant normal force,
// keep the tool normal to it, and slide at a constant velocity in the XY plane
// of RE, heading by heading, recording every control tick.

#include <functional>
#include <string>
#include <vector>

#include "core/control/parameters.hpp"
#include "core/control/types.hpp"
#include "core/robot/interfaces.hpp"
#include "identification/friction_samples.hpp"

namespace hrcscan::identification {

/// The inward surface normal (unit, RB) under the tool at `tcp_RB`: where the
/// tool Z should point. The simulator knows it; on a real robot the operator
/// keeps the tool normal (the paper's teleoperation).
using SurfaceNormalSource = std::function<Vec3(const Pose& tcp_RB)>;

struct FrictionCollectionOptions {
  double control_period_s = 0.02;
  double desired_force_n = -5.0;        ///< normal force to hold (pressing reads negative F_z)
  double force_gain_m_per_ns = 0.002;   ///< Z admittance: tool-Z speed per newton of force error (m/(N·s))
  double max_normal_speed_mps = 0.02;   ///< clamp of that speed
  double orientation_rate_rad_s = 0.5;  ///< how fast the tool turns to the surface normal
  double speed_mps = 0.01;              ///< sliding speed in the XY plane of RE
  /// Headings of the slides in RE (rad), alternating so the probe comes back.
  std::vector<double> headings_rad = {0.0,
                                      3.14159265358979,
                                      1.5707963267949,
                                      -1.5707963267949,
                                      0.785398163397448,
                                      -2.35619449019234,
                                      2.35619449019234,
                                      -0.785398163397448};
  double slide_s = 2.0;             ///< per heading
  double dwell_s = 0.4;             ///< at rest between slides (recorded: static rows)
  double contact_timeout_s = 10.0;  ///< to reach the force from the start height
};

/// Approaches the surface along tool Z until |F_ez − f_d| ≤ 1 N has held for
/// 0.5 s, then slides along each heading with the force held and the tool
/// turned to the surface normal, recording one row per tick during dwell and
/// slide: measured orientation, velocity in RE (from successive positions) and
/// the raw F/T reading. Throws std::runtime_error if a device call fails or the
/// contact is not reached in time.
/// \param[in] load  load and bias for the force loop (Eqs. 17–20); the rows stay raw
FrictionSamples collect_friction(RobotInterface& robot, ForceTorqueSensor& sensor, Clock& clock,
                                 const LoadParameters& load, const SurfaceNormalSource& normal,
                                 const FrictionCollectionOptions& options = {}, const std::string& name = "collected");

}  // namespace hrcscan::identification
