// hrcscan report: HRC vs teleoperation only for each phantom and operator, as the paper's Fig. 12.

#include <iomanip>
#include <iostream>

#include "core/io/atomic_file.hpp"
#include "core/io/input_error.hpp"
#include "experiments/cli/common_options.hpp"
#include "experiments/cli/verb.hpp"
#include "experiments/study/mode_comparison.hpp"
#include "experiments/report/plot_script.hpp"

namespace hrcscan::cli {

class ReportVerb final : public Verb {
 public:
  void setup(CLI::App& app) override {
    app.add_option("--phantoms", spec_.phantoms, "phantoms (data/scenarios/<p>_hrc.yaml and <p>_teleop_only.yaml)")
        ->delimiter(',');
    app.add_option("--operators", spec_.operators, "operator profiles")->delimiter(',');
    app.add_option("--scenarios", scenario_dir_, "folder of the scenario files (default: data/scenarios)");
    app.add_option("--params", params_, "parameters YAML merged over the scenarios' (e.g. tuned gains)")
        ->check(CLI::ExistingFile);
    app.add_option("--seed", spec_.seed, "replaces the scenarios' seed");
    app.add_option("-j,--jobs", jobs_, "parallel runs (default: all cores)");
    app.add_option("--out", out_, "output folder: comparison.csv, traces.csv, fig12.png")->required();
  }
  int run() override {
    spec_.scenario_dir = scenario_dir_.empty() ? data_dir() + "/scenarios" : scenario_dir_;
    for (const auto& p : params_) spec_.params.emplace_back(p);
    const auto pairs = experiments::compare_modes(spec_, jobs_);
    std::filesystem::create_directories(out_);
    const std::filesystem::path dir(out_);
    write_file_atomically(dir / "comparison.csv", experiments::comparison_table_csv(pairs));
    write_file_atomically(dir / "traces.csv", experiments::comparison_traces_csv(pairs));
    std::cout << std::left << std::setw(8) << "phantom" << std::setw(13) << "operator" << std::right << std::setw(12)
              << "std HRC (N)" << std::setw(15) << "std teleop (N)" << std::setw(8) << "ratio" << std::setw(10)
              << "stops H/T"
              << "\n";
    for (const auto& p : pairs)
      std::cout << std::left << std::setw(8) << p.phantom << std::setw(13) << p.operator_name << std::right
                << std::fixed << std::setprecision(3) << std::setw(12) << p.hrc.summary.scan_force_std_n
                << std::setw(15) << p.teleop.summary.scan_force_std_n << std::setw(8) << std::setprecision(2)
                << p.std_ratio() << std::setw(7) << p.hrc.summary.safety_stops << "/" << p.teleop.summary.safety_stops
                << "\n";
    std::cout << std::flush;
    std::string error;
    const auto png = dir / "fig12.png";
    if (experiments::run_plot_script("plot_comparison.py",
                                     {(dir / "traces.csv").string(), (dir / "comparison.csv").string(), png.string()},
                                     error))
      std::cerr << "plot: " << png.string() << "\n";
    else
      std::cerr << "plot: not drawn: " << error << "\n";
    return 0;
  }

 private:
  experiments::ComparisonSpec spec_;
  std::string scenario_dir_, out_;
  std::vector<std::string> params_;
  int jobs_ = 0;
};

HRCSCAN_REGISTER_VERB(ReportVerb, "report", "HRC vs teleoperation only for each operator (the paper's Fig. 12)")

}  // namespace hrcscan::cli
