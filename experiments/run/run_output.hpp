#pragma once
// What `hrcscan run` leaves in its output folder: log.csv (tick log + truth),
// summary.json (the run summary) and force.png (the paper's Fig. 10 layout).
// Every file is written atomically (temp file, then rename).

#include <filesystem>
#include <string>

#include "experiments/run/scenario.hpp"
#include "experiments/run/scenario_run.hpp"

namespace hrcscan::experiments {

struct RunFiles {
  std::filesystem::path log, summary, plot;
  bool plotted = false;
  std::string plot_error;  ///< why force.png is missing
};

/// Runs `scenario` and writes `dir`/log.csv and `dir`/summary.json (the
/// summary plus the scenario's name, mode, phantom, operator, seed and gains);
/// draws `dir`/force.png if `plot`. Creates `dir`. `tap` (may be null) sees every tick.
RunFiles run_to_directory(const Scenario& scenario, const std::filesystem::path& dir, bool plot,
                          RunOutcome* outcome = nullptr, const ForceGains* gains = nullptr, TickTap* tap = nullptr);

/// The summary.json document: the run summary keys plus a "scenario" object.
std::string summary_document(const Scenario& scenario, const RunOutcome& outcome);

}  // namespace hrcscan::experiments
