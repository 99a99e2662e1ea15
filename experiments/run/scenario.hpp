#pragma once
// One simulated scan, as a researcher writes it down (data/scenarios/*.yaml):
// which phantom, which operator, who keeps the contact, the controller and its
// gains, how long, the seed, and where the probe starts.
//
//   name: belly_hrc
//   phantom: belly               # shipped name (data/phantoms/) or a path to a phantom YAML
//   operator: volunteer_a        # shipped name (data/operators/) or a path
//   mode: hybrid                 # hybrid (the paper's HRC) | teleoperation (teleoperation only)
//   duration_s: 30               # >= 30
//   seed: 1
//   start: {height_m: 0.004, x_m: 0.45, y_m: 0.12}   # tip above the true skin; x, y optional
//   controller: ../config/controller.yaml             # a path, or a mapping:
//   #controller: {file: ../config/controller.yaml, ft_filter: {cutoff_hz: 2}}  (inline overrides)
//   params: ../params/paper.yaml # a path or an inline mapping (gains, friction, load)
//   load: truth                  # truth: the simulator's true load and sensor bias | params
//   stiffness_scale: 1.0         # optional: a stiffer or softer variant of the phantom
//   stiffness_n_per_m: 0         # optional: > 0 replaces the phantom's k_0
//   timing: {lookahead_s: 0.06}  # optional: the robot's timing (core/config/robot_timing_file.hpp),
//   #timing: {deploy: ../deploy/loopback.yaml}  or {file: timing.yaml, jitter_s: 0.002}, or a path
//   #  (default: the shipped deploy file's: lookahead 0.1 s, 8 ms monitor frames, 1 kHz F/T)
//
// Relative paths are relative to the scenario file. Every key is validated and
// unknown keys are rejected: a malformed scenario is an InputError naming the
// file and the key.

#include <filesystem>
#include <string>

#include "core/control/controller_config.hpp"
#include "core/control/parameters.hpp"
#include "sim/world_config.hpp"

namespace hrcscan::experiments {

/// The shortest scenario accepted (s): long enough for the approach, the
/// settling and several operator strokes.
inline constexpr double kMinScenarioDuration = 30.0;

struct Scenario {
  std::string name;              ///< the `name` key, or the file's stem
  std::filesystem::path source;  ///< the file it came from (empty for parsed text)
  std::string phantom;           ///< as written (a shipped name or a path)
  std::string operator_name;     ///< as written
  sim::WorldConfig world;        ///< phantom, operator, mode, seed, start pose, stiffness variant
  ControllerConfig controller;   ///< mode kept equal to world.mode
  Parameters params;             ///< gains, friction; load unless load_from_truth
  bool load_from_truth = true;   ///< replace params.load by the simulator's true load and bias
  double duration_s = 30.0;      ///< simulated time (s)
};

/// Reads a scenario file. Throws InputError naming the file and key.
Scenario load_scenario(const std::filesystem::path& path);
/// Parses scenario text as if it came from `name`; relative paths resolve against `base_dir`.
Scenario parse_scenario(const std::string& text, const std::string& name, const std::filesystem::path& base_dir);

/// The scan mode's file name: "hybrid" or "teleoperation".
const char* scan_mode_name(sim::ScanMode mode);

}  // namespace hrcscan::experiments
