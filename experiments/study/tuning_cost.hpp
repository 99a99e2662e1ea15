#pragma once
// The cost `hrcscan tune` minimises, from simulated scans: for each run
//   J = RMS(f_ez − f_d) from first contact to the end              (integral force error)
//     + w_overshoot · max(0, first-contact peak − |f_d|)            (overshoot, N)
//     + w_settling · settling time (the run's length if it never settles)
//     + w_stop · protective stops
// over scenarios × conditions (latency, stiffness, start height) × seeds. A gain
// set's cost is  max J + mean J: the worst run, because the gains must hold under
// every condition a deploy meets (a mean lets a fast soft run buy off a stiff one
// that rings), plus the mean so every run still pulls. Its peak, the largest
// first-contact peak of any run, goes to the optimiser's constraint.

#include <cstdint>
#include <vector>

#include "experiments/exec/parallel_runs.hpp"
#include "experiments/exec/run_executor.hpp"
#include "experiments/study/run_conditions.hpp"
#include "identification/gain_tuning.hpp"

namespace hrcscan::experiments {

struct TuningCostWeights {
  double overshoot = 0.2;        ///< per N above |f_d|
  double settling = 0.5;         ///< per s
  double stop = 20.0;            ///< per protective stop
  double never_touched = 100.0;  ///< a run with no contact at all
};

/// J of one run (see above).
double run_cost(const RunOutcome& run, const TuningCostWeights& w = {});

/// The cost of a gain set over the variants × seeds, each run on its own World,
/// by `executor` (this process's cores, or a cluster: run_executor.hpp).
identification::GainEvaluation evaluate_gains(const ForceGains& gains, const std::vector<ConditionedScenario>& variants,
                                              const std::vector<std::uint64_t>& seeds, RunExecutor& executor,
                                              const TuningCostWeights& w = {});
/// The same on this process's cores, `threads` in parallel (<= 0: all cores).
identification::GainEvaluation evaluate_gains(const ForceGains& gains, const std::vector<ConditionedScenario>& variants,
                                              const std::vector<std::uint64_t>& seeds, int threads = 0,
                                              const TuningCostWeights& w = {});

/// Whether a run is stable: no protective stop, settled, steady RMS below 1 N.
bool run_is_stable(const RunSummary& s);

/// The largest TT lookahead (s) in [lo, hi] at which `gains` stay stable on
/// every variant × seed (bisection on log(lookahead), `steps` halvings): the
/// gain set's stability boundary. Returns lo if unstable there, hi if stable there.
double stability_boundary(const ForceGains& gains, const std::vector<ConditionedScenario>& variants,
                          const std::vector<std::uint64_t>& seeds, double lo = 0.01, double hi = 1.0, int steps = 7,
                          int threads = 0);
/// The same, its runs by `executor`.
double stability_boundary(const ForceGains& gains, const std::vector<ConditionedScenario>& variants,
                          const std::vector<std::uint64_t>& seeds, double lo, double hi, int steps,
                          RunExecutor& executor);

}  // namespace hrcscan::experiments
