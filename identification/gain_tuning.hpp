#pragma once
// Offline tuning of the force gains of Eq. (37) (k_p, k_i, k_d, b) against a
// cost the caller computes — in practice simulated scans (experiments wires the
// simulator in; identification never includes Bullet). NLopt runs a global
// search first (CRS2 with local mutation, or DIRECT-L) over the box, then a
// local one (COBYLA, with the force constraint as a true inequality, or
// BOBYQA) from the global optimum.
//
// Search space: kp and kd linear, ki and b logarithmic, each mapped to [0, 1].
// The peak-force constraint peak <= limit: in the global phase (whose
// algorithms take bounds only) an infeasible point costs
// kInfeasiblePenalty + its excess; COBYLA sees it as a constraint. A cost may also report a
// shortfall on a requirement it computes (GainEvaluation::shortfall), a second constraint
// treated the same way.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/control/parameters.hpp"

namespace hrcscan::identification {

/// The box the gains are searched in (inclusive).
struct GainBounds {
  ForceGains lo{0.0, 0.05, 0.0, 10.0};  ///< kp, ki, kd, b (N·s/m)
  ForceGains hi{6.0, 60.0, 0.3, 400.0};
};

/// What one evaluation of a gain set gives (e.g. the mean over scenarios × seeds).
struct GainEvaluation {
  double cost = 0.0;          ///< to be minimised (finite)
  double peak_force_n = 0.0;  ///< the largest |f_ez| over all runs (N), for the constraint
  /// How far a computed requirement (e.g. the loop's gain margin, tune_study) is missed, in its
  /// own units: > 0 makes the point infeasible like a peak above the limit (0: met).
  double shortfall = 0.0;
};

/// Evaluates a gain set. May run in parallel inside; called from one thread.
using GainCost = std::function<GainEvaluation(const ForceGains&)>;

enum class GlobalAlgorithm { kCrs2, kDirectL };
enum class LocalAlgorithm { kCobyla, kBobyqa };

struct GainTuningOptions {
  GainBounds bounds;
  int budget = 120;              ///< total evaluations (global + local)
  double global_fraction = 0.6;  ///< share of the budget for the global phase
  GlobalAlgorithm global = GlobalAlgorithm::kCrs2;
  LocalAlgorithm local = LocalAlgorithm::kCobyla;
  double peak_limit_n = 20.0;  ///< the constraint: peak force <= this (the safety limit)
  std::uint64_t seed = 1;      ///< NLopt's random stream (CRS2's population)
  ForceGains start;            ///< the local phase's fallback start (defaults: the paper's gains)
};

/// One evaluation as it happened, for the convergence plot.
struct TuningStep {
  int index = 0;      ///< 1-based evaluation count
  std::string phase;  ///< "global" or "local"
  ForceGains gains;
  GainEvaluation value;
  double penalised = 0.0;  ///< cost with the infeasibility penalty
  double best = 0.0;       ///< best feasible penalised cost so far
};

struct GainTuningResult {
  ForceGains best;
  GainEvaluation best_value;
  bool feasible = false;  ///< the best point meets the peak constraint (and has no shortfall)
  int evaluations = 0;
  std::vector<TuningStep> history;
};

/// Cost added to an infeasible point in the global phase.
inline constexpr double kInfeasiblePenalty = 1e3;

/// Runs the two phases within options.budget evaluations of `cost`. `progress`
/// (may be empty) is called after every evaluation. Throws std::invalid_argument
/// for empty or inverted bounds or a budget below 8.
GainTuningResult tune_gains(const GainCost& cost, const GainTuningOptions& options,
                            const std::function<void(const TuningStep&)>& progress = {});

/// The normalised coordinates of `g` in `bounds` ([0, 1] each; ki and b logarithmic).
std::vector<double> to_unit(const ForceGains& g, const GainBounds& bounds);
ForceGains from_unit(const std::vector<double>& x, const GainBounds& bounds);

/// The history as CSV (index,phase,kp,ki,kd,b,cost,peak_force_n,shortfall,penalised,best).
std::string tuning_history_csv(const std::vector<TuningStep>& history);

}  // namespace hrcscan::identification
