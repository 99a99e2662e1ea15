#pragma once
// Replay: a recorded tick log fed row by row through the same controller that
// runs in the simulator and on the robot.

#include <filesystem>
#include <vector>

#include "core/control/controller_config.hpp"
#include "core/control/controller_io.hpp"
#include "core/control/parameters.hpp"

namespace hrcscan {

/// The dt replay steps the controller with between rows at `t_prev` and `t` (s): the whole
/// periods between them, as the real-time loop steps it (a deploy log's `t` is each tick's
/// measured start, off its deadline by the tick's lateness), or the difference itself where it
/// is no whole number of periods (a log of another rate).
double replay_dt(double t_prev, double t, double period_s);

/// Runs the controller over `inputs`; dt is replay_dt of consecutive times (the config's period
/// for the first row). Where `unplayed` (empty: none) marks a row, the robot took no target
/// that tick and the controller continued from the row's measured pose, as the session did
/// (the tick log's tick_unplayed).
std::vector<ControllerOutput> replay(const std::vector<ControllerInput>& inputs, const ControllerConfig& config,
                                     const Parameters& params, const std::vector<bool>& unplayed = {});

/// Reads `input` (with its tick_unplayed column where it has one), replays it and writes
/// `output` (input columns + output columns) atomically.
/// Returns the number of rows.
std::size_t replay_file(const std::filesystem::path& input, const std::filesystem::path& output,
                        const ControllerConfig& config, const Parameters& params);

}  // namespace hrcscan
