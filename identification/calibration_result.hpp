#pragma once
// What a load and bias calibration returns, whichever method produced it.

#include <cstddef>
#include <string>
#include <vector>

#include "core/control/parameters.hpp"
#include "identification/calibration_samples.hpp"

namespace hrcscan::identification {

/// One standard deviation of each estimated parameter (same units as LoadParameters).
struct LoadStdDev {
  double gravity_n = 0.0;
  Vec3 com_SS = Vec3::Zero();
  Vec3 force_bias_SS = Vec3::Zero();
  Vec3 torque_bias_SS = Vec3::Zero();
  Eigen::Vector2d base_tilt_rad = Eigen::Vector2d::Zero();
};

struct CalibrationResult {
  std::string method;                 ///< "ls" (Eqs. 5–16) or "ceres"
  LoadParameters load;                ///< the estimate
  bool has_std = false;               ///< whether `std` holds standard deviations
  LoadStdDev std;                     ///< standard deviations (from the covariance), if has_std
  bool tilt_estimated = false;        ///< whether load.base_tilt_rad was estimated (else held at 0)
  std::size_t samples = 0;            ///< rows used
  std::size_t inliers = 0;            ///< rows the robust loss kept (all rows for "ls")
  double rms_force_n = 0.0;           ///< residual RMS over the three force components of all rows (N)
  double rms_torque_nm = 0.0;         ///< residual RMS over the three torque components of all rows (N·m)
  double inlier_rms_force_n = 0.0;    ///< residual RMS of the force components of the inlier rows (N)
  double inlier_rms_torque_nm = 0.0;  ///< residual RMS of the torque components of the inlier rows (N·m)
  double sigma_force_n = 0.0;         ///< robust noise scale of a force reading, 1.4826·MAD (N)
  double sigma_torque_nm = 0.0;       ///< robust noise scale of a torque reading, 1.4826·MAD (N·m)
  int iterations = 0;                 ///< solver iterations (0 for "ls")
};

/// Residual statistics of `load` on `samples`: fills rms_* and sigma_* of `result`.
void fill_residual_statistics(const CalibrationSamples& samples, const LoadParameters& load, CalibrationResult& result);

/// 1.4826 × the median absolute deviation from zero of `values` (a robust σ of
/// zero-mean residuals); 0 for an empty input. Reorders `values`.
double robust_sigma(std::vector<double>& values);

}  // namespace hrcscan::identification
