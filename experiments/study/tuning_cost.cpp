#include "experiments/study/tuning_cost.hpp"

#include <algorithm>
#include <cmath>

namespace hrcscan::experiments {

double run_cost(const RunOutcome& run, const TuningCostWeights& w) {
  const RunTrace& tr = run.trace;
  const RunSummary& s = run.summary;
  if (std::isnan(s.first_contact_s)) return w.never_touched;
  double sq = 0.0;
  long count = 0;
  for (std::size_t i = 0; i < tr.size(); ++i) {
    if (tr.t_s[i] < s.first_contact_s) continue;
    const double e = tr.f_ez_n[i] - tr.f_d_n[i];
    sq += e * e;
    ++count;
  }
  const double rms = count > 0 ? std::sqrt(sq / static_cast<double>(count)) : 0.0;
  const double fd = tr.size() > 0 ? std::abs(tr.f_d_n[0]) : 0.0;
  const double overshoot = std::max(0.0, s.first_contact_peak_n - fd);
  const double settling = std::isnan(s.settling_time_s) ? s.sim_time_s : s.settling_time_s;
  return rms + w.overshoot * overshoot + w.settling * settling + w.stop * static_cast<double>(s.safety_stops);
}

namespace {
std::vector<RunOutcome> run_all(const ForceGains& gains, const std::vector<ConditionedScenario>& variants,
                                const std::vector<std::uint64_t>& seeds, RunExecutor& executor) {
  std::vector<RunJob> jobs;
  for (const auto& v : variants)
    for (const auto seed : seeds) {
      RunJob job{v.scenario, true, gains};
      job.scenario.world.seed = seed;
      jobs.push_back(std::move(job));
    }
  return executor.run(jobs);
}
}  // namespace

identification::GainEvaluation evaluate_gains(const ForceGains& gains, const std::vector<ConditionedScenario>& variants,
                                              const std::vector<std::uint64_t>& seeds, int threads,
                                              const TuningCostWeights& w) {
  LocalExecutor local(threads);
  return evaluate_gains(gains, variants, seeds, local, w);
}

identification::GainEvaluation evaluate_gains(const ForceGains& gains, const std::vector<ConditionedScenario>& variants,
                                              const std::vector<std::uint64_t>& seeds, RunExecutor& executor,
                                              const TuningCostWeights& w) {
  const std::vector<RunOutcome> runs = run_all(gains, variants, seeds, executor);
  identification::GainEvaluation e;
  double worst = 0.0, sum = 0.0;
  for (const auto& r : runs) {
    const double j = run_cost(r, w);
    worst = std::max(worst, j);
    sum += j;
    e.peak_force_n = std::max(e.peak_force_n, r.summary.first_contact_peak_n);
  }
  e.cost = worst + sum / static_cast<double>(std::max<std::size_t>(1, runs.size()));
  return e;
}

bool run_is_stable(const RunSummary& s) {
  return s.safety_stops == 0 && !std::isnan(s.settling_time_s) && s.steady_rms_error_n < 1.0;
}

double stability_boundary(const ForceGains& gains, const std::vector<ConditionedScenario>& variants,
                          const std::vector<std::uint64_t>& seeds, double lo, double hi, int steps, int threads) {
  LocalExecutor local(threads);
  return stability_boundary(gains, variants, seeds, lo, hi, steps, local);
}

double stability_boundary(const ForceGains& gains, const std::vector<ConditionedScenario>& variants,
                          const std::vector<std::uint64_t>& seeds, double lo, double hi, int steps,
                          RunExecutor& executor) {
  auto stable_at = [&](double lookahead) {
    std::vector<ConditionedScenario> at = variants;
    for (auto& v : at) set_command_latency(v, lookahead);
    for (const auto& r : run_all(gains, at, seeds, executor))
      if (!run_is_stable(r.summary)) return false;
    return true;
  };
  if (!stable_at(lo)) return lo;
  if (stable_at(hi)) return hi;
  for (int i = 0; i < steps; ++i) {
    const double mid = std::sqrt(lo * hi);
    (stable_at(mid) ? lo : hi) = mid;
  }
  return lo;
}

}  // namespace hrcscan::experiments
