// hrcscan compare-gains: gain sets side by side on the same runs (seeds, stiffness
// variants, start heights), one column per command latency.

#include <iostream>

#include "core/config/parameters_file.hpp"
#include "experiments/cli/common_options.hpp"
#include "experiments/cli/verb.hpp"
#include "experiments/study/gain_comparison.hpp"
#include "sim/physics_engine.hpp"

namespace hrcscan::cli {

class CompareGainsVerb final : public Verb {
 public:
  void setup(CLI::App& app) override {
    app.add_option("--scenarios", scenarios_, "scenario YAMLs, comma-separated")
        ->required()
        ->delimiter(',')
        ->check(CLI::ExistingFile);
    app.add_option("--gains", gains_, "parameters YAMLs whose gains are compared, comma-separated")
        ->required()
        ->delimiter(',')
        ->check(CLI::ExistingFile);
    app.add_option("--seeds", seeds_, "seeds, comma-separated")->delimiter(',');
    app.add_option("--stiff", stiff_,
                   "phantom stiffnesses to run, N/m, comma-separated; 0 = the phantom's own (default 0,3000)");
    app.add_option("--latency", latency_,
                   "command latencies, s, comma-separated: one column each (TT lookaheads, or the speed channel's "
                   "delays with --channel speed; default: the scenario's)");
    conditions_.add_to(app);
    app.add_option("--heights", heights_, "start heights above the skin, m, comma-separated (default: the scenario's)");
    app.add_option("--duration", duration_,
                   "simulated seconds after the expected first contact (default: the scenario's duration)")
        ->check(CLI::Range(5.0, 3600.0));
    app.add_option("-j,--jobs", jobs_, "parallel runs (default: all cores)");
    app.add_option("--engine", engine_, "physics engine: bullet (default) or mujoco (where built)")
        ->check(CLI::IsMember({"bullet", "mujoco"}));
  }
  int run() override {
    std::vector<experiments::Scenario> scenarios;
    for (const auto& p : scenarios_) scenarios.push_back(experiments::load_scenario(p));
    for (auto& s : scenarios) s.world.engine = sim::parse_engine_kind(engine_);
    std::vector<experiments::NamedGains> sets;
    for (const auto& g : gains_) sets.push_back({std::filesystem::path(g).stem().string(), load_parameters(g).gains});
    std::vector<std::uint64_t> seeds(seeds_.begin(), seeds_.end());
    experiments::RunConditions c;
    c.stiffness_n_per_m = experiments::parse_number_list(stiff_, "--stiff");
    if (!latency_.empty()) c.lookahead_s = experiments::parse_number_list(latency_, "--latency");
    if (!heights_.empty()) c.start_height_m = experiments::parse_number_list(heights_, "--heights");
    conditions_.apply(c);
    c.duration_after_contact_s = duration_;
    const auto rows = experiments::compare_gains(sets, scenarios, seeds, c, jobs_);
    std::cout << experiments::gain_comparison_table(sets, rows) << std::flush;
    return 0;
  }

 private:
  std::vector<std::string> scenarios_, gains_;
  std::vector<unsigned long> seeds_ = {1001, 1002, 1003};
  std::string stiff_ = "0,3000", latency_, heights_;
  ConditionOptions conditions_;
  double duration_ = 0.0;
  int jobs_ = 0;
  std::string engine_ = "bullet";
};

HRCSCAN_REGISTER_VERB(CompareGainsVerb, "compare-gains", "Gain sets side by side on the same simulated runs")

}  // namespace hrcscan::cli
