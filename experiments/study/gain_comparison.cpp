#include "experiments/study/gain_comparison.hpp"

#include <cmath>
#include <cstdio>

namespace hrcscan::experiments {

double steady_rms_budget(const std::string& name, double lookahead_s, const GainTargets& t) {
  double budget = t.steady_rms_n;
  if (lookahead_s > t.short_latency_s + 1e-9) budget *= t.long_latency_factor;
  if (name.find("chest") != std::string::npos) budget *= t.chest_factor;
  return budget;
}

bool meets_targets(const RunSummary& s, const std::string& name, double lookahead_s, double desired_force_n,
                   const GainTargets& t) {
  const bool approach_ok = std::isnan(s.approach_speed_m_s) || s.approach_speed_m_s <= t.approach_speed_m_s + 1e-3;
  return s.safety_stops == 0 && approach_ok && !std::isnan(s.settling_time_s) && s.settling_time_s <= t.settling_s &&
         s.first_contact_peak_n <= t.peak_factor * std::abs(desired_force_n) && s.within_1n_fraction >= t.within_1n &&
         s.steady_rms_error_n <= steady_rms_budget(name, lookahead_s, t);
}

std::vector<GainComparisonRow> compare_gains(const std::vector<NamedGains>& gains,
                                             const std::vector<Scenario>& scenarios,
                                             const std::vector<std::uint64_t>& seeds, const RunConditions& conditions,
                                             int threads, const GainTargets& targets) {
  LocalExecutor local(threads);
  return compare_gains(gains, scenarios, seeds, conditions, local, targets);
}

std::vector<GainComparisonRow> compare_gains(const std::vector<NamedGains>& gains,
                                             const std::vector<Scenario>& scenarios,
                                             const std::vector<std::uint64_t>& seeds, const RunConditions& conditions,
                                             RunExecutor& executor, const GainTargets& targets) {
  const std::vector<ConditionedScenario> variants = expand_conditions(scenarios, conditions);
  const std::size_t L = std::max<std::size_t>(1, conditions.lookahead_s.size());
  std::vector<RunJob> jobs;
  std::vector<GainComparisonRow> rows;
  for (std::size_t v = 0; v < variants.size(); v += L)
    for (const auto seed : seeds) {
      GainComparisonRow row;
      row.scenario = variants[v].label;
      row.seed = seed;
      for (std::size_t l = 0; l < L; ++l) row.lookahead_s.push_back(variants[v + l].lookahead_s);
      rows.push_back(row);
      for (const auto& g : gains)
        for (std::size_t l = 0; l < L; ++l) {
          RunJob job{variants[v + l].scenario, true, g.gains};
          job.scenario.world.seed = seed;
          jobs.push_back(std::move(job));
        }
    }
  const std::vector<RunOutcome> runs = executor.run(jobs);
  std::size_t k = 0;
  for (auto& row : rows)
    for (std::size_t g = 0; g < gains.size(); ++g)
      for (std::size_t l = 0; l < L; ++l, ++k) {
        row.per_run.push_back(runs[k].summary);
        row.meets.push_back(meets_targets(runs[k].summary, jobs[k].scenario.name, row.lookahead_s[l],
                                          jobs[k].scenario.controller.force.desired_force_n, targets));
      }
  return rows;
}

std::string gain_comparison_table(const std::vector<NamedGains>& gains, const std::vector<GainComparisonRow>& rows) {
  std::string out;
  char buf[256];
  auto fmt = [](double v, const char* f) {
    char b[32];
    if (std::isnan(v)) return std::string("n/a");
    std::snprintf(b, sizeof b, f, v);
    return std::string(b);
  };
  const std::size_t L = rows.empty() ? 1 : rows.front().lookahead_s.size();
  std::snprintf(buf, sizeof buf, "%-34s %5s", "scenario", "seed");
  out += buf;
  for (const auto& g : gains)
    for (std::size_t l = 0; l < L; ++l) {
      const double la = rows.empty() ? 0.0 : rows.front().lookahead_s[l];
      std::snprintf(buf, sizeof buf, " | %-40s",
                    (g.name + " @" + std::to_string(std::lround(la * 1000)) + " ms").c_str());
      out += buf;
    }
  out += "\n";
  std::snprintf(buf, sizeof buf, "%-34s %5s", "", "");
  out += buf;
  for (std::size_t i = 0; i < gains.size() * L; ++i) out += " | settle_s rms_N  peak_N in1N  stops ok ";
  out += "\n";
  std::vector<int> ok(gains.size() * L, 0);
  for (const auto& row : rows) {
    std::snprintf(buf, sizeof buf, "%-34s %5llu", row.scenario.c_str(), static_cast<unsigned long long>(row.seed));
    out += buf;
    for (std::size_t c = 0; c < row.per_run.size(); ++c) {
      const RunSummary& s = row.per_run[c];
      std::snprintf(buf, sizeof buf, " | %8s %6s %6s %5s %5ld  %-3s", fmt(s.settling_time_s, "%.2f").c_str(),
                    fmt(s.steady_rms_error_n, "%.3f").c_str(), fmt(s.first_contact_peak_n, "%.2f").c_str(),
                    fmt(s.within_1n_fraction, "%.2f").c_str(), s.safety_stops, row.meets[c] ? "yes" : "no");
      out += buf;
      ok[c] += row.meets[c] ? 1 : 0;
    }
    out += "\n";
  }
  for (std::size_t g = 0; g < gains.size(); ++g) {
    const ForceGains& gg = gains[g].gains;
    std::string schedule;
    if (gg.reference_stiffness_n_per_m > 0.0)
      schedule += " at " + std::to_string(std::lround(gg.reference_stiffness_n_per_m)) + " N/m";
    if (gg.reference_latency_s > 0.0)
      schedule += " and " + std::to_string(std::lround(gg.reference_latency_s * 1000)) + " ms";
    if (!schedule.empty()) schedule += ", scheduled";
    std::snprintf(buf, sizeof buf, "%s (kp %.4g, ki %.4g, kd %.4g, b %.4g N·s/m%s", gains[g].name.c_str(), gg.kp, gg.ki,
                  gg.kd, gg.damping_ns_per_m, schedule.c_str());
    out += buf;
    // A latency schedule: each further set, by the latency it is for.
    for (int i = 0; i < gg.by_latency_count; ++i) {
      const GainSet& set = gg.by_latency[static_cast<std::size_t>(i)];
      std::snprintf(buf, sizeof buf, "; from %ld ms: kp %.4g, ki %.4g, kd %.4g, b %.4g",
                    std::lround(set.reference_latency_s * 1000), set.kp, set.ki, set.kd, set.damping_ns_per_m);
      out += buf;
    }
    out += "): targets met";
    for (std::size_t l = 0; l < L; ++l) {
      std::snprintf(buf, sizeof buf, "%s %d of %zu @%ld ms", l ? "," : "", ok[g * L + l], rows.size(),
                    std::lround((rows.empty() ? 0.0 : rows.front().lookahead_s[l]) * 1000));
      out += buf;
    }
    out += "\n";
  }
  out +=
      "(peak_N: the first-contact peak |f_ez|; targets: no stop, approach <= 0.02 m/s, peak <= 1.5|f_d|, settled "
      "<= 1.5 s after first contact, within ±1 N >= 0.9, steady RMS <= 0.15 N belly / 0.3 N chest, x2 beyond 40 ms)\n";
  return out;
}

}  // namespace hrcscan::experiments
