#pragma once
// A RunJob written down for another process (a cluster task): the scenario's
// file and what the tuner and the comparisons change on a loaded scenario —
// its seed, the robot's timing, the stiffness variant, the start height, the
// duration — and the gains that replace its own. job_from_recipe() loads the
// file again and applies them, which gives the same Scenario as the one the
// job was built from as long as nothing else was changed on it after loading
// (what expand_conditions() and the seeds loops do). Doubles go through JSON,
// which round-trips them exactly.

#include <nlohmann/json.hpp>

#include "experiments/exec/parallel_runs.hpp"

namespace hrcscan::experiments {

/// Throws std::invalid_argument if the job's scenario has no file (parsed text).
nlohmann::json run_recipe(const RunJob& job);

/// Throws InputError naming the key of a malformed recipe, or the scenario
/// file's error.
RunJob job_from_recipe(const nlohmann::json& recipe);

}  // namespace hrcscan::experiments
