#pragma once
// A tuning study (`hrcscan tune`): NLopt over kp, ki, kd, b on simulated scans under a set
// of conditions (command latency, stiffness, start height, seeds) -> the gains with the range
// they were validated for, their stability boundary and the convergence of each tuned set.
// With latency points, one set tuned at each latency: a latency schedule
// (ForceGains::by_latency), validated at the points and halfway between them.
//
// The verb parses the flags into TuneStudyOptions, picks the executor, and writes what
// run_tune_study returns; the rule of what the gains are validated for
// (validated_latency_count) is here too, beside the preflight that reads it on the robot
// (core/deploy/deploy_preflight.cpp).

#include <cmath>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/control/parameters.hpp"
#include "experiments/exec/run_executor.hpp"
#include "experiments/run/scenario.hpp"
#include "experiments/study/gain_comparison.hpp"
#include "experiments/study/run_conditions.hpp"
#include "identification/gain_tuning.hpp"

namespace hrcscan::experiments {

struct TuneStudyOptions {
  std::vector<Scenario> scenarios;   ///< tuned on (their timing replaced when `timing` is set)
  std::vector<std::uint64_t> seeds;  ///< tuning seeds
  std::vector<std::uint64_t> validate_seeds = {1001, 1002, 1003};  ///< the final table's (unused for tuning)
  RunConditions conditions;  ///< latencies (or the points), stiffnesses, heights, duration
  /// Non-empty: one set tuned at each of these lookaheads (conditions.lookahead_s equals them).
  std::vector<double> latency_points;
  double latency_reference = 0.0;          ///< one set: scheduled on the latency, tuned at this (0: none)
  std::vector<double> schedule_reference;  ///< per set: b scheduled on the stiffness (N/m; 0: fixed b)
  bool boundary = true;                    ///< bisect each set's stability boundary
  /// A set must keep at least this gain margin (core/control/force_loop_margin.hpp) on the
  /// linearised loop at its latency over the tuned stiffness range, on undamped contact and the
  /// phantoms' own damping: a constraint of the search, checked before any run (0: none).
  double min_gain_margin = 0.0;
  ForceGains start;  ///< the search's start
  identification::GlobalAlgorithm global = identification::GlobalAlgorithm::kCrs2;
  identification::LocalAlgorithm local = identification::LocalAlgorithm::kCobyla;
  std::string global_name = "crs2", local_name = "cobyla";  ///< for the header
  std::string heights_text;                                 ///< the start heights as given, for the header
  int budget = 120;                                         ///< cost evaluations per set
  double global_fraction = 0.6;
  std::uint64_t seed = 1;  ///< NLopt's
};

/// One tuned set of the study.
struct TunedSet {
  identification::GainTuningResult result;
  double boundary = std::nan("");  ///< the stability boundary (s of lookahead; NaN: not computed)
  double latency_lo = 0.0;         ///< the lowest latency it was tuned at
  /// The latency its computed margin is taken at (s, equivalent TT lookahead): its highest, the
  /// worst for the margin — where the search constrains it and the header reports it.
  double margin_latency_s = 0.0;
};

struct TuneStudyResult {
  std::vector<TunedSet> sets;                  ///< one, or one per latency point
  Parameters params;                           ///< the gains (the schedule) and what they were validated for
  std::string header;                          ///< the gains file's comment header (how it was tuned and validated)
  std::vector<NamedGains> named;               ///< the paper's and the tuned gains
  std::vector<GainComparisonRow> rows;         ///< the validation table
  std::vector<double> validation_lookahead_s;  ///< the latencies validated at
  std::string stopped_at;                      ///< where a validation run first stopped ("" if none)
};

/// What a study tells as it goes (every member may be empty). `label` is "" for a single
/// set, "set i/n (L ms): " for a schedule's.
struct TuneObserver {
  std::function<void(const std::string& label)> set_started;
  std::function<void(const std::string& label, const identification::TuningStep& step)> step;
  std::function<void(const std::string& label)> set_finished;
  std::function<void(const std::string& line)> log;  ///< one line, no newline
};

/// How many of `lookahead_s` (ascending), from the first, the gains are validated for: the
/// latencies before the first where a run of the tuned gains (`rows`' per_run entries from
/// lookahead_s.size() on) stopped. `stopped_at` names that run. What `deploy` then accepts:
/// gains.validated.latency_s = [first, lookahead_s[count - 1]] (none when count is 0).
std::size_t validated_latency_count(const std::vector<double>& lookahead_s, const std::vector<GainComparisonRow>& rows,
                                    std::string& stopped_at);

/// Runs the study: each set tuned, its stability boundary, then the paper's and the tuned
/// gains compared on the validation seeds; the result carries the gains file's content.
TuneStudyResult run_tune_study(const TuneStudyOptions& options, RunExecutor& executor,
                               const TuneObserver& observer = {});

}  // namespace hrcscan::experiments
