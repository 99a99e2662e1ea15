#pragma once
// What a real six-axis F/T sensor adds to the true wrench: a constant bias,
// white Gaussian noise per 1 kHz sample and quantisation to the sensor's
// resolution. The defaults are of the order of an ATI mini45 on a Net F/T box
// (resolution 1/16 N and 1/752 N·m at the 1 kHz rate); the bias is what the
// load identification must find.

#include <cstdint>
#include <random>

#include "core/control/types.hpp"

namespace hrcscan::sim {

struct FtSensorConfig {
  Vec3 force_bias_n = Vec3(0.8, -0.5, 1.2);        ///< added to every sample (SS)
  Vec3 torque_bias_nm = Vec3(0.02, -0.01, 0.015);  ///< added to every sample (SS)
  double force_noise_n = 0.05;                     ///< standard deviation per sample, each axis
  double torque_noise_nm = 0.002;                  ///< standard deviation per sample, each axis
  double force_resolution_n = 1.0 / 16.0;          ///< quantisation step; 0: none
  double torque_resolution_nm = 1.0 / 752.0;       ///< quantisation step; 0: none
};

class FtSensorModel {
 public:
  FtSensorModel(const FtSensorConfig& config, std::uint64_t seed);

  /// One 1 kHz sample: (true + bias + noise), rounded to the resolution. SS, N and N·m.
  Wrench sample(const Wrench& true_SS);
  const FtSensorConfig& config() const { return config_; }

 private:
  FtSensorConfig config_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> n01_{0.0, 1.0};
};

}  // namespace hrcscan::sim
