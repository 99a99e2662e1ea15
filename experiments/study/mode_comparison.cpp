#include "experiments/study/mode_comparison.hpp"

#include <sstream>

#include "core/config/parameters_file.hpp"
#include "core/io/csv_table.hpp"
#include "core/io/input_error.hpp"
#include "experiments/exec/parallel_runs.hpp"
#include "sim/operator_profile.hpp"

namespace hrcscan::experiments {

std::vector<ComparisonPair> compare_modes(const ComparisonSpec& spec, int threads) {
  std::vector<RunJob> jobs;
  std::vector<ComparisonPair> pairs;
  for (const auto& phantom : spec.phantoms) {
    for (const char* mode : {"hrc", "teleop_only"}) {
      const auto path = spec.scenario_dir / (phantom + "_" + mode + ".yaml");
      if (!std::filesystem::exists(path)) throw InputError(path.string(), "scenario file not found");
    }
    const Scenario hrc_base = load_scenario(spec.scenario_dir / (phantom + "_hrc.yaml"));
    const Scenario teleop_base = load_scenario(spec.scenario_dir / (phantom + "_teleop_only.yaml"));
    for (const auto& op : spec.operators) {
      const sim::OperatorProfile profile = sim::load_shipped_operator(op);
      for (const Scenario* base : {&hrc_base, &teleop_base}) {
        RunJob job{*base, false, {}};
        job.scenario.operator_name = op;
        job.scenario.world.operator_profile = profile;
        if (spec.seed >= 0) job.scenario.world.seed = static_cast<std::uint64_t>(spec.seed);
        for (const auto& p : spec.params) merge_parameters(p, job.scenario.params);
        jobs.push_back(std::move(job));
      }
      pairs.push_back({phantom, op, {}, {}});
    }
  }
  std::vector<RunOutcome> outcomes = run_jobs(jobs, threads);
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    pairs[i].hrc = std::move(outcomes[2 * i]);
    pairs[i].teleop = std::move(outcomes[2 * i + 1]);
  }
  return pairs;
}

std::string comparison_table_csv(const std::vector<ComparisonPair>& pairs) {
  std::ostringstream out;
  const char* keys[] = {"scan_force_std_n", "scan_force_mean_n",     "steady_rms_error_n", "within_1n_fraction",
                        "peak_force_n",     "mean_normal_angle_deg", "settling_time_s",    "safety_stops"};
  out << "phantom,operator";
  for (const char* mode : {"hrc", "teleop"})
    for (const char* k : keys) out << "," << mode << "_" << k;
  out << ",std_ratio\n";
  for (const auto& p : pairs) {
    out << p.phantom << "," << p.operator_name;
    for (const RunSummary* s : {&p.hrc.summary, &p.teleop.summary})
      for (const char* k : keys) out << "," << format_double(summary_value(*s, k));
    out << "," << format_double(p.std_ratio()) << "\n";
  }
  return out.str();
}

std::string comparison_traces_csv(const std::vector<ComparisonPair>& pairs) {
  std::string text = "phantom,operator,mode,t,fez,fd,py,ok\n";
  for (const auto& p : pairs) {
    for (const auto* o : {&p.hrc, &p.teleop}) {
      const RunTrace& tr = o->trace;
      const std::string prefix = p.phantom + "," + p.operator_name + "," + (o == &p.hrc ? "hrc" : "teleop") + ",";
      for (std::size_t i = 0; i < tr.size(); ++i) {
        text += prefix;
        text += format_double(tr.t_s[i]) + "," + format_double(tr.f_ez_n[i]) + "," + format_double(tr.f_d_n[i]) + "," +
                format_double(i < tr.y_m.size() ? tr.y_m[i] : 0.0) + "," + (tr.safety_ok[i] ? "1" : "0") + "\n";
      }
    }
  }
  return text;
}

}  // namespace hrcscan::experiments
