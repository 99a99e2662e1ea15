#pragma once
// Friction samples (DESIGN.md): rows recorded while sliding on the surface with
// the tool kept normal, columns qw,qx,qy,qz,vx,vy,fx,fy,fz,tx,ty,tz —
// orientation R_RB_SS, tool velocity in RE (m/s), raw F/T reading in SS.

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "core/control/types.hpp"

namespace hrcscan::identification {

/// One row recorded while sliding (or resting) on the surface.
struct FrictionSample {
  Quat q_RB_SS = Quat::Identity();                 ///< sensor orientation in the robot base (unit)
  Eigen::Vector2d v_RE = Eigen::Vector2d::Zero();  ///< tool velocity in the XY plane of RE (m/s)
  Wrench ft_SS;                                    ///< raw reading in SS (N, N·m)
};

struct FrictionSamples {
  std::string name;
  std::vector<FrictionSample> samples;
};

/// Reads a friction samples CSV. Errors as for read_calibration_samples().
FrictionSamples read_friction_samples(const std::filesystem::path& path);
FrictionSamples parse_friction_samples(std::string_view text, const std::string& name);

/// CSV text (header and one row per sample) that reads back bit-identically.
std::string friction_samples_csv(const std::vector<FrictionSample>& samples);

}  // namespace hrcscan::identification
