#pragma once
// Shared helpers of the identification tests: parameter errors against a truth.

#include <cmath>
#include <filesystem>
#include <string>
#include <unistd.h>

#include "core/control/parameters.hpp"

namespace hrcscan::identification::testing {

/// Absolute errors of an estimate (max over components).
struct LoadErrors {
  double gravity_rel = 0.0;  ///< |ΔG|/G
  double com_m = 0.0;
  double force_bias_n = 0.0;
  double torque_bias_nm = 0.0;
};

inline LoadErrors load_errors(const LoadParameters& est, const LoadParameters& truth) {
  return {std::abs(est.gravity_n - truth.gravity_n) / truth.gravity_n,
          (est.com_SS - truth.com_SS).cwiseAbs().maxCoeff(),
          (est.force_bias_SS - truth.force_bias_SS).cwiseAbs().maxCoeff(),
          (est.torque_bias_SS - truth.torque_bias_SS).cwiseAbs().maxCoeff()};
}

/// The accuracy targets: G within 0.5 %, CoG within 1 mm, force biases
/// within 0.03 N, torque biases within 0.003 N·m.
inline bool within_targets(const LoadErrors& e) {
  return e.gravity_rel < 0.005 && e.com_m < 1e-3 && e.force_bias_n < 0.03 && e.torque_bias_nm < 0.003;
}

/// A fresh empty directory for one test's files.
inline std::filesystem::path scratch_dir(const std::string& name) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("hrcscan_identification_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace hrcscan::identification::testing
