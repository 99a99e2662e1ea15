#pragma once
// The timing block (core/robot/robot_timing.hpp) in YAML, as scenarios, timing
// files written by `hrcscan identify-latency` and deploy files carry it:
//
//   timing:
//     lookahead_s: 0.1         # TT lookahead, 0.01–1.0
//     monitor_period_s: 0.008  # state frames
//     monitor_age_s: 0.0       # transport age of a frame
//     ft_period_s: 0.001       # F/T record period
//     jitter_s: 0.0            # arrival jitter of each target, uniform [0, jitter_s]
//     command_channel: tt      # tt | speed (moveBySpeedl); the keys below are the speed channel's
//     speed_delay_s: 0.02      # a speed command's delay until the twist starts to change
//     speed_acc_m_s2: 1.0      # the acceleration the arm reaches it with (translation)
//     speed_arot_rad_s2: 5.0   # ... and rotation
//     speed_t_s: 0.06          # each command's t: the twist holds this long without a newer one
//
// Every key is optional (absent: the value in `defaults`), validated (finite,
// non-negative, lookahead within the EC's range) and unknown keys are rejected.

#include <filesystem>
#include <string>

#include "core/config/yaml_reader.hpp"
#include "core/robot/robot_timing.hpp"

namespace hrcscan {

/// Reads the keys of a timing mapping over `defaults`. Throws InputError naming file and key.
RobotTiming read_robot_timing(const YamlReader& timing, RobotTiming defaults = {});
/// A timing file: a document with a top-level `timing:` mapping.
RobotTiming load_robot_timing(const std::filesystem::path& path);
/// The timing of a deploy file: its robot.lookahead_s (and robot.command_channel, robot.speed_t_s,
/// robot.speed_delay_s, robot.speed_acc_m_s2, robot.speed_arot_rad_s2), laid under a `timing:` section or
/// the `timing:` of the file its `timing_file:` key names (relative to the deploy file;
/// e.g. the output of `hrcscan identify-latency`), if it has one — not both.
RobotTiming load_deploy_timing(const std::filesystem::path& deploy_yaml);
/// The same from a parsed deploy document; a relative `timing_file` is taken from `base_dir`.
RobotTiming read_deploy_timing(const YamlReader& deploy, const std::filesystem::path& base_dir);
/// YAML text of a timing file (`timing:` and every key).
std::string robot_timing_yaml(const RobotTiming& timing);

}  // namespace hrcscan
