#pragma once
// HRC vs teleoperation only (the paper's Fig. 12): for each phantom and
// operator, the same scan run twice — the robot keeping the force and the
// orientation (hybrid), and the operator keeping them by sight
// (teleoperation) — compared by the standard deviation of f_ez over the scan
// window (experiments/run/run_metrics.hpp).

#include <filesystem>
#include <string>
#include <vector>

#include "experiments/run/scenario_run.hpp"

namespace hrcscan::experiments {

struct ComparisonSpec {
  std::vector<std::string> phantoms = {"belly", "chest"};
  std::vector<std::string> operators = {"volunteer_a", "volunteer_b", "volunteer_c", "volunteer_d"};
  std::filesystem::path scenario_dir;         ///< holds <phantom>_hrc.yaml and <phantom>_teleop_only.yaml
  std::vector<std::filesystem::path> params;  ///< merged over both scenarios' parameters (e.g. tuned gains)
  long seed = -1;                             ///< >= 0 replaces the scenarios' seed
};

struct ComparisonPair {
  std::string phantom, operator_name;
  RunOutcome hrc, teleop;
  /// scan_force_std_n (teleoperation) / scan_force_std_n (HRC).
  double std_ratio() const { return teleop.summary.scan_force_std_n / hrc.summary.scan_force_std_n; }
};

/// Runs the 2 × phantoms × operators sessions in parallel (threads <= 0: all cores).
/// Throws InputError for a missing or malformed scenario.
std::vector<ComparisonPair> compare_modes(const ComparisonSpec& spec, int threads = 0);

/// comparison.csv: one row per pair (phantom, operator, both summaries' key figures, ratio).
std::string comparison_table_csv(const std::vector<ComparisonPair>& pairs);
/// traces.csv: phantom, operator, mode, t, fez, fd, py (every tick of every run), for the figure.
std::string comparison_traces_csv(const std::vector<ComparisonPair>& pairs);

}  // namespace hrcscan::experiments
