#pragma once
// Gain sets side by side on the same runs: each gain set on every scenario ×
// condition (stiffness, start height) × seed, one column per command latency —
// the table `hrcscan compare-gains` and `hrcscan tune` print, with the targets
// of a gain set fit to deploy checked on every run.

#include <cstdint>
#include <string>
#include <vector>

#include "experiments/exec/parallel_runs.hpp"
#include "experiments/exec/run_executor.hpp"
#include "experiments/study/run_conditions.hpp"

namespace hrcscan::experiments {

struct NamedGains {
  std::string name;
  ForceGains gains;
};

/// The targets a run must meet (issue 10's, for f_d = −5 N): no protective stop;
/// the approach no faster than the limit; a first-contact peak of at most
/// peak_factor·|f_d|; settled within settling_s of first contact and within ±1 N
/// for within_1n of the rest; a steady RMS error within the soft/stiff budget.
struct GainTargets {
  double settling_s = 1.5;
  double peak_factor = 1.5;
  double within_1n = 0.9;
  double approach_speed_m_s = 0.02;
  /// The steady RMS budget (N) at latencies up to short_latency_s, on a surface of
  /// the belly's kind (below rough_stiffness) ...
  double steady_rms_n = 0.15;
  double short_latency_s = 0.04;
  /// ... multiplied by this beyond short_latency_s (0.3 N on the belly at 120 ms) ...
  double long_latency_factor = 2.0;
  /// ... and by this on the chest (rib ridges, a scenario whose name contains "chest").
  double chest_factor = 2.0;
};

struct GainComparisonRow {
  std::string scenario;  ///< the variant's label (stiffness, start height)
  std::uint64_t seed = 0;
  std::vector<double> lookahead_s;  ///< the columns' latencies
  std::vector<RunSummary> per_run;  ///< gain set g, latency l at [g·L + l]
  std::vector<bool> meets;          ///< the targets met, alike
};

/// Runs every gain set on the scenarios × conditions × seeds.
std::vector<GainComparisonRow> compare_gains(const std::vector<NamedGains>& gains,
                                             const std::vector<Scenario>& scenarios,
                                             const std::vector<std::uint64_t>& seeds, const RunConditions& conditions,
                                             int threads = 0, const GainTargets& targets = {});
/// The same, its runs by `executor` (run_executor.hpp).
std::vector<GainComparisonRow> compare_gains(const std::vector<NamedGains>& gains,
                                             const std::vector<Scenario>& scenarios,
                                             const std::vector<std::uint64_t>& seeds, const RunConditions& conditions,
                                             RunExecutor& executor, const GainTargets& targets = {});

/// Whether a run meets the targets.
bool meets_targets(const RunSummary& s, const std::string& scenario_name, double lookahead_s, double desired_force_n,
                   const GainTargets& t = {});
/// Its steady RMS budget (N).
double steady_rms_budget(const std::string& scenario_name, double lookahead_s, const GainTargets& t = {});

/// The table as aligned text: per row, gain set and latency settling, RMS,
/// first-contact peak, within ±1 N, stops, targets met; then a count per gain set.
std::string gain_comparison_table(const std::vector<NamedGains>& gains, const std::vector<GainComparisonRow>& rows);

}  // namespace hrcscan::experiments
