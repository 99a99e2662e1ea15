#pragma once
// Synthetic calibration and friction rows with a known truth, for tests and
// benchmarks. Every draw comes from one seeded generator: the same options give
// bit-identical rows.

#include <cstddef>
#include <cstdint>
#include <numbers>
#include <vector>

#include "core/control/parameters.hpp"
#include "identification/calibration_samples.hpp"
#include "identification/friction_samples.hpp"

namespace hrcscan::identification {

/// A plausible ultrasound probe on an F/T mount: 0.5 kg, CoG 6 cm below the sensor.
LoadParameters example_load();

struct CalibrationSynthesis {
  LoadParameters truth = example_load();
  std::size_t samples = 200;
  double sigma_force_n = 0.05;     ///< Gaussian noise on each force reading (N)
  double sigma_torque_nm = 0.002;  ///< Gaussian noise on each torque reading (N·m)
  /// Fraction of rows disturbed by an external push (contact, cable tug): a
  /// force of random direction and magnitude in [outlier_force_min_n, _max_n]
  /// acting at a random point within outlier_lever_m of the sensor origin.
  double outlier_fraction = 0.05;
  double outlier_force_min_n = 1.0;
  double outlier_force_max_n = 5.0;
  double outlier_lever_m = 0.15;
  /// Orientations: uniform over SO(3), kept if tool Z is within this angle of
  /// −Z_RB (π: every orientation).
  double max_angle_from_down_rad = std::numbers::pi;
  std::uint64_t seed = 1;
};

struct SyntheticCalibration {
  CalibrationSamples samples;
  std::vector<bool> outlier;  ///< per row: whether it was disturbed
};

/// Static rows: reading = static_reading_SS(truth, q) + noise (+ a push on outlier rows).
SyntheticCalibration synthesize_calibration(const CalibrationSynthesis& options);

struct FrictionSynthesis {
  LoadParameters load = example_load();
  double mu_k = 0.6;  ///< true kinetic friction coefficient (the paper's phantom)
  std::size_t samples = 400;
  double static_fraction = 0.1;     ///< rows at rest (v = 0), static friction below μ·F_N
  double normal_force_min_n = 2.0;  ///< normal pressing force range (N)
  double normal_force_max_n = 8.0;
  double speed_min_mps = 0.005;  ///< sliding speed range in the XY plane of RE (m/s)
  double speed_max_mps = 0.03;
  double tip_offset_m = 0.12;         ///< contact point on the SS Z axis (m)
  double max_surface_tilt_rad = 0.5;  ///< surface normal within this angle of +Z_RB
  double sigma_force_n = 0.05;
  double sigma_torque_nm = 0.002;
  /// Fraction of sliding rows with a stick–slip spike: an extra tangential
  /// force of random direction, magnitude in [1, 4] N.
  double outlier_fraction = 0.05;
  std::uint64_t seed = 1;
};

struct SyntheticFriction {
  FrictionSamples samples;
  std::vector<bool> outlier;
};

/// Rows sliding with the tool normal to a tilted plane: the external force in SS
/// is (−μ·F_N·v̂_x, −μ·F_N·v̂_y, −F_N) (pressing reads negative F_z, friction opposes
/// the motion), applied at the tip; the reading adds load gravity, bias and noise.
SyntheticFriction synthesize_friction(const FrictionSynthesis& options);

}  // namespace hrcscan::identification
