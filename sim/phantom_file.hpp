#pragma once
// data/phantoms/*.yaml <-> PhantomSpec. Every key is validated (type and range)
// and unknown keys are rejected; errors are InputError naming the file and key.
//
//   name: belly
//   pose:        {position_m: [x, y, z], yaw_deg: 0}          # nominal PH in RB
//   skin:
//     half_length_u_m: 0.15    half_length_v_m: 0.12
//     radius_u_m: 0.35         radius_v_m: 0.25               # 0: flat along that axis
//     bumps: [{u_m: 0.04, v_m: 0.03, amplitude_m: 0.006, sigma_m: 0.025}, ...]
//     ribs:  {amplitude_m: 0.004, spacing_m: 0.028, width_m: 0.014, phase_m: 0}
//   contact:
//     stiffness_n_per_m: 600   stiffness_variation: 0.2   stiffness_wavelength_m: 0.12
//     damping_ns_per_m: 60     friction_mu: 0.6
//     contact_law: linear      # or hertz, with elastic_modulus_pa (E*) instead of stiffness_n_per_m
//   uncertainty: {position_sigma_m: [sx, sy, sz], tilt_sigma_deg: 1, yaw_sigma_deg: 2}

#include <filesystem>
#include <string>

#include "sim/phantom.hpp"

namespace hrcscan::sim {

PhantomSpec load_phantom_spec(const std::filesystem::path& path);
PhantomSpec parse_phantom_spec(const std::string& text, const std::string& name);

/// The shipped phantom `name` ("belly", "chest"): data/phantoms/<name>.yaml.
PhantomSpec load_shipped_phantom(const std::string& name);

/// The source tree's data/ directory (compiled in), for the shipped files.
std::filesystem::path shipped_data_dir();

}  // namespace hrcscan::sim
