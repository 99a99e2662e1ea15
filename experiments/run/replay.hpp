#pragma once
// Replay: a recorded tick log fed row by row through the same controller that
// runs in the simulator and on the robot.

#include <filesystem>
#include <vector>

#include "core/control/controller_config.hpp"
#include "core/control/controller_io.hpp"
#include "core/control/parameters.hpp"

namespace hrcscan {

/// Runs the controller over `inputs`; dt is the difference of consecutive times
/// (the config's period for the first row).
std::vector<ControllerOutput> replay(const std::vector<ControllerInput>& inputs, const ControllerConfig& config,
                                     const Parameters& params);

/// Reads `input`, replays it and writes `output` (input columns + output columns) atomically.
/// Returns the number of rows.
std::size_t replay_file(const std::filesystem::path& input, const std::filesystem::path& output,
                        const ControllerConfig& config, const Parameters& params);

}  // namespace hrcscan
