#include "experiments/study/tune_study.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/config/parameters_file.hpp"
#include "core/control/force_loop_margin.hpp"
#include "core/io/csv_table.hpp"
#include "core/io/input_error.hpp"
#include "experiments/study/tuning_cost.hpp"

namespace hrcscan::experiments {
namespace {

void say(const TuneObserver& observer, const std::string& line) {
  if (observer.log) observer.log(line);
}

/// The contact dampings a set's margin is computed on: undamped, and each phantom's own.
std::vector<double> margin_dampings(const std::vector<Scenario>& scenarios) {
  std::vector<double> dampings = {0.0};
  for (const auto& sc : scenarios)
    if (std::find(dampings.begin(), dampings.end(), sc.world.phantom.damping_ns_per_m) == dampings.end())
      dampings.push_back(sc.world.phantom.damping_ns_per_m);
  return dampings;
}

/// One tuned set: over `own` (the variants at its latencies), for `latency_reference`; its
/// computed margin over [k_lo, k_hi] behind `margin_latency` (s, equivalent TT lookahead) at
/// least o.min_gain_margin.
TunedSet tune_set(const TuneStudyOptions& o, const std::vector<ConditionedScenario>& own, double latency_lo,
                  double latency_reference, double margin_latency, double stiffness_reference, double k_lo, double k_hi,
                  double peak_limit_n, const std::string& label, RunExecutor& executor, const TuneObserver& observer) {
  identification::GainTuningOptions options;
  options.budget = o.budget;
  options.global_fraction = o.global_fraction;
  options.global = o.global;
  options.local = o.local;
  // b up to 4000 N·s/m: behind 120 ms the contact loop gain k_e·(k_p + 1)/b must stay
  // near 2 s⁻¹, i.e. b ≈ 500·(k_p + 1) N·s/m per 1000 N/m (DESIGN.md). With b scheduled on
  // the stiffness the box is the band of loop gains 0.25–10 s⁻¹ at the reference, and
  // k_d small (a derivative at the 25 Hz Nyquist rate only rings through the probe's m·a).
  options.bounds.hi.damping_ns_per_m = 4000.0;
  if (stiffness_reference > 0.0) {
    options.bounds.lo = ForceGains{{0.0, 0.5, 0.0, 100.0}};
    options.bounds.hi = ForceGains{{3.0, 20.0, 0.05, 4000.0}};
  }
  options.seed = o.seed;
  options.start = o.start;
  options.peak_limit_n = peak_limit_n;
  const std::vector<double> dampings = margin_dampings(o.scenarios);
  const ControllerConfig& controller = o.scenarios.front().controller;
  const double ft_period_s = o.scenarios.front().world.timing.ft_period_s;
  const auto cost = [&](ForceGains g) {
    g.reference_stiffness_n_per_m = stiffness_reference;
    g.reference_latency_s = latency_reference;
    if (o.min_gain_margin > 0.0) {
      // The computed requirement first: a set that misses it is not simulated (a loop that is
      // expected to ring costs the search nothing but this check).
      const WorstMargin w = worst_force_loop_margin(g, controller, margin_latency, ft_period_s,
                                                    {std::max(k_lo, 1.0), k_hi}, dampings, 0.0);
      const double gm = w.margins.stable ? w.margins.gain_margin : 0.0;
      if (!(gm >= o.min_gain_margin))
        return identification::GainEvaluation{identification::kInfeasiblePenalty, 0.0,
                                              o.min_gain_margin - (std::isfinite(gm) ? gm : 0.0)};
    }
    return evaluate_gains(g, own, o.seeds, executor);
  };
  if (observer.set_started) observer.set_started(label);
  TunedSet t;
  t.result = identification::tune_gains(cost, options, [&](const identification::TuningStep& s) {
    if (observer.step) observer.step(label, s);
  });
  if (observer.set_finished) observer.set_finished(label);
  if (!t.result.feasible) say(observer, "warning: " + label + "no evaluated gain set met the peak-force constraint");
  t.result.best.reference_stiffness_n_per_m = stiffness_reference;
  t.result.best.reference_latency_s = latency_reference;
  t.latency_lo = latency_lo;
  t.margin_latency_s = margin_latency;
  // The stability boundary: the largest lookahead at which the tuned gains stay
  // stable on the stiffest variants, from the short start, with the operator's hand
  // still — under the stroke the surface's own disturbance (the chest's ribs) leaves more
  // than the criterion's 1 N RMS behind a long latency whether or not the loop is stable.
  if (o.boundary) {
    std::vector<ConditionedScenario> stiffest;
    for (const auto& v : own)
      if (v.stiffness_n_per_m >= k_hi && v.lookahead_s == t.latency_lo &&
          v.scenario.world.start_height_m == o.conditions.start_height_m.front()) {
        stiffest.push_back(v);
        stiffest.back().scenario.world.stroke_start_s = 1e9;
      }
    say(observer, label + "stability boundary: bisecting the lookahead on " + std::to_string(stiffest.size()) +
                      " stiffest variant(s)...");
    t.boundary = stability_boundary(t.result.best, stiffest, {o.seeds.front()}, t.latency_lo, 1.0, 6, executor);
    char line[160];
    std::snprintf(line, sizeof line, "%sstability boundary: stable up to a lookahead of %g s at %g N/m", label.c_str(),
                  t.boundary, k_hi);
    say(observer, line);
  }
  return t;
}

}  // namespace

std::size_t validated_latency_count(const std::vector<double>& lookahead_s, const std::vector<GainComparisonRow>& rows,
                                    std::string& stopped_at) {
  const std::size_t L = lookahead_s.size();
  stopped_at.clear();
  for (std::size_t l = 0; l < L; ++l)
    for (const auto& row : rows)
      if (row.per_run[L + l].safety_stops > 0) {
        char b[96];
        std::snprintf(b, sizeof b, "%.0f ms (%s, seed %llu)", lookahead_s[l] * 1000, row.scenario.c_str(),
                      static_cast<unsigned long long>(row.seed));
        stopped_at = b;
        return l;
      }
  return L;
}

TuneStudyResult run_tune_study(const TuneStudyOptions& o, RunExecutor& executor, const TuneObserver& observer) {
  const std::vector<double>& points = o.latency_points;
  const std::size_t n_sets = points.empty() ? 1 : points.size();
  if (o.schedule_reference.size() != n_sets)
    throw InputError("--schedule-reference", "expected one value per set (" + std::to_string(n_sets) + ")");
  const std::vector<ConditionedScenario> variants = expand_conditions(o.scenarios, o.conditions);
  double k_lo = 1e300, k_hi = 0.0;
  for (const auto& v : variants) {
    k_lo = std::min(k_lo, v.stiffness_n_per_m);
    k_hi = std::max(k_hi, v.stiffness_n_per_m);
  }
  const double l_lo = o.conditions.lookahead_s.front(), l_hi = o.conditions.lookahead_s.back();
  const double period_s = o.scenarios.front().controller.period_s;
  const CommandChannel channel = o.conditions.channel.value_or(o.scenarios.front().world.timing.command_channel);
  const double peak_limit_n = 1.5 * std::abs(o.scenarios.front().controller.force.desired_force_n);
  {
    char line[320];
    std::snprintf(line, sizeof line,
                  "tuning %zu gain set(s) on %zu variant(s) (%zu scenario(s) x %zu stiffness x %zu damping x %zu start "
                  "height x %zu latency) x %zu seed(s), budget %d evaluations each, first-contact peak <= %g N",
                  n_sets, variants.size() / n_sets, o.scenarios.size(), o.conditions.stiffness_n_per_m.size(),
                  std::max<std::size_t>(1, o.conditions.contact_damping_ns_per_m.size()),
                  o.conditions.start_height_m.size(), points.empty() ? o.conditions.lookahead_s.size() : 1,
                  o.seeds.size(), o.budget, peak_limit_n);
    say(observer, line);
  }

  TuneStudyResult out;
  std::vector<TunedSet>& sets = out.sets;
  if (points.empty()) {
    sets.push_back(tune_set(o, variants, l_lo, o.latency_reference, equivalent_latency(channel, l_hi, period_s),
                            o.schedule_reference.front(), k_lo, k_hi, peak_limit_n, "", executor, observer));
  } else {
    for (std::size_t i = 0; i < points.size(); ++i) {
      std::vector<ConditionedScenario> own;
      for (const auto& v : variants)
        if (v.lookahead_s == points[i]) own.push_back(v);
      char label[64];
      std::snprintf(label, sizeof label, "set %zu/%zu (%.0f ms): ", i + 1, points.size(), points[i] * 1000);
      const double latency = equivalent_latency(channel, points[i], period_s);
      sets.push_back(tune_set(o, own, points[i], latency, latency, o.schedule_reference[i], k_lo, k_hi, peak_limit_n,
                              label, executor, observer));
    }
  }
  // The schedule: the first set, and each further one for its latency.
  ForceGains tuned = sets.front().result.best;
  for (std::size_t i = 1; i < sets.size(); ++i)
    tuned.by_latency[static_cast<std::size_t>(tuned.by_latency_count++)] = sets[i].result.best;

  // The paper's gains and the tuned gains side by side on seeds not used for tuning and on
  // stiff variants; with latency points also halfway between the points (whole ms), where
  // the set above is sped up to the robot's latency.
  RunConditions validation = o.conditions;
  if (!points.empty()) {
    validation.lookahead_s.clear();
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (i > 0) validation.lookahead_s.push_back(std::round(500.0 * (points[i - 1] + points[i])) / 1000.0);
      validation.lookahead_s.push_back(points[i]);
    }
    validation.lookahead_s.erase(std::unique(validation.lookahead_s.begin(), validation.lookahead_s.end()),
                                 validation.lookahead_s.end());
  }
  say(observer, "validating on " + std::to_string(o.validate_seeds.size()) + " unused seed(s) at " +
                    std::to_string(validation.lookahead_s.size()) + " latency(ies)...");
  out.named = {{"paper", ForceGains{}}, {"tuned", tuned}};
  out.rows = compare_gains(out.named, o.scenarios, o.validate_seeds, validation, executor);
  out.validation_lookahead_s = validation.lookahead_s;
  // Validated for the latencies from the first up to the one before the first where a
  // validation run stopped (none, if that is the first): what `deploy` then accepts.
  const std::size_t L = validation.lookahead_s.size();
  const std::size_t clean = validated_latency_count(validation.lookahead_s, out.rows, out.stopped_at);
  if (!out.stopped_at.empty())
    say(observer, "warning: a validation run stopped at " + out.stopped_at + ": " +
                      (clean > 0 ? "validated only up to " + format_double(validation.lookahead_s[clean - 1]) + " s"
                                 : std::string("validated for no latency")));

  std::string& header = out.header;
  char line[512];
  const identification::GainTuningResult& first = sets.front().result;
  std::snprintf(line, sizeof line,
                "# Tuned by `hrcscan tune` (NLopt %s then %s, %d evaluations per set) on %zu variant(s) x %zu "
                "seed(s):\n# latency %.3g-%.3g s%s, stiffness %.0f-%.0f N/m, start heights %s m%s.\n",
                o.global_name.c_str(), o.local_name.c_str(), first.evaluations, variants.size() / n_sets,
                o.seeds.size(), l_lo, l_hi, points.empty() ? "" : " (one set tuned at each)", k_lo, k_hi,
                o.heights_text.c_str(),
                o.schedule_reference.front() > 0.0 ? ", b scheduled on the estimated stiffness" : "");
  header += line;
  if (channel == CommandChannel::kSpeed) {
    const RobotTiming& t = o.scenarios.front().world.timing;
    std::snprintf(line, sizeof line,
                  "# Through the speed channel (moveBySpeedl; acc %g m/s^2, arot %g rad/s^2, t %g s): the latencies "
                  "are its delay; deploy chooses a set by the delay + one period (%g s).\n",
                  t.speed_acc_m_s2, t.speed_arot_rad_s2, t.speed_t_s, period_s);
    header += line;
  }
  if (o.min_gain_margin > 0.0) {
    std::snprintf(line, sizeof line,
                  "# Constraint: a computed gain margin >= %g at each set's latency over the stiffness range "
                  "(undamped and the phantoms' damping).\n",
                  o.min_gain_margin);
    header += line;
  }
  for (const TunedSet& t : sets) {
    const std::string at = points.empty() ? "" : "At " + std::to_string(std::lround(t.latency_lo * 1000)) + " ms: c";
    std::snprintf(line, sizeof line,
                  "# %sost (max + mean over runs of RMS error + overshoot and settling penalties) %.6g, "
                  "first-contact peak %.3f N.\n",
                  at.empty() ? "C" : at.c_str(), t.result.best_value.cost, t.result.best_value.peak_force_n);
    header += line;
    if (!o.boundary)
      std::snprintf(line, sizeof line, "# Stability boundary: not computed (--no-boundary).\n");
    else
      std::snprintf(line, sizeof line,
                    "# Stability boundary: stable up to a lookahead of %.3f s at %.0f N/m (the hand still).\n",
                    t.boundary, k_hi);
    header += line;
    // The computed stability margin at the set's latency over the tuned stiffness range, on
    // undamped contact and the phantoms' own damping (core/control/force_loop_margin.hpp): of a
    // single set over a latency range at its highest, where the search constrained it.
    header += "# Computed: " +
              force_loop_margin_text(t.result.best, o.scenarios.front().controller, t.margin_latency_s,
                                     o.scenarios.front().world.timing.ft_period_s, {std::max(k_lo, 1.0), k_hi},
                                     margin_dampings(o.scenarios)) +
              ".\n";
  }
  header += "# Validation on seeds not used for tuning (targets met of " + std::to_string(out.rows.size()) + " runs):";
  for (std::size_t l = 0; l < L; ++l) {
    int met = 0;
    for (const auto& row : out.rows) met += row.meets[L + l] ? 1 : 0;
    std::snprintf(line, sizeof line, "%s %d @%ld ms", l ? "," : "", met, std::lround(validation.lookahead_s[l] * 1000));
    header += line;
  }
  header += ".\n";
  if (!out.stopped_at.empty()) header += "# A validation run stopped at " + out.stopped_at + ".\n";

  out.params.gains = tuned;
  // In the latency deploy chooses gains by (RobotTiming::equivalent_latency_s).
  if (clean > 0)
    out.params.gains_validated.latency_s =
        ValidatedRange{equivalent_latency(channel, l_lo, period_s),
                       equivalent_latency(channel, validation.lookahead_s[clean - 1], period_s)};
  out.params.gains_validated.stiffness_n_per_m = ValidatedRange{k_lo, k_hi};
  out.params.gains_validated.command_channel = command_channel_name(channel);
  return out;
}

}  // namespace hrcscan::experiments
