// hrcscan run: one simulated session of a scenario -> log.csv, summary.json, force.png.

#include <chrono>
#include <iostream>
#include <memory>
#include <thread>

#include "core/config/parameters_file.hpp"
#include "experiments/cli/live_options.hpp"
#include "experiments/cli/verb.hpp"
#include "experiments/run/sim_live_feed.hpp"
#include "experiments/run/run_output.hpp"
#include "experiments/run/scenario.hpp"
#include "sim/physics_engine.hpp"

namespace hrcscan::cli {

class RunVerb final : public Verb {
 public:
  void setup(CLI::App& app) override {
    app.add_option("scenario", scenario_, "scenario YAML (data/scenarios/*.yaml)")
        ->required()
        ->check(CLI::ExistingFile);
    app.add_option("--params", params_, "parameters YAML merged over the scenario's (e.g. tuned gains); repeatable")
        ->check(CLI::ExistingFile);
    app.add_option("--out", out_, "output folder: log.csv, summary.json, force.png")->required();
    app.add_flag("--no-plot", no_plot_, "skip force.png");
    app.add_option("--engine", engine_, "physics engine: bullet (default) or mujoco (where built)")
        ->check(CLI::IsMember({"bullet", "mujoco"}));
    live_.add(app);
    rtf_ = app.add_option("--realtime-factor", realtime_factor_,
                          "pace the simulation at X times real time (default with --live: 1, real time; "
                          "without: as fast as it goes)")
               ->check(CLI::PositiveNumber);
  }
  int run() override {
    experiments::Scenario scenario = experiments::load_scenario(scenario_);
    for (const auto& p : params_) merge_parameters(p, scenario.params);
    scenario.world.engine = sim::parse_engine_kind(engine_);
    experiments::RunOutcome outcome;
    // The live view (and the pacing) read a ring the simulation thread fills; the
    // server is started, and a bad address refused, before the simulation starts.
    std::unique_ptr<live::SimLiveFeed> feed;
    std::unique_ptr<live::LiveServer> server;
    if (live_.enabled() || rtf_->count() > 0) {
      const double factor = rtf_->count() > 0 ? realtime_factor_ : 1.0;
      feed = std::make_unique<live::SimLiveFeed>(8192, factor);
    }
    if (live_.enabled()) {
      server = live_.start("run", scenario.name.empty() ? scenario_ : scenario.name, scenario.world.control_period_s);
      server->attach(feed->ring());
    }
    const auto files = experiments::run_to_directory(scenario, out_, !no_plot_, &outcome, nullptr, feed.get());
    if (server) {
      std::this_thread::sleep_for(std::chrono::milliseconds(200));  // the last ticks' frame goes out
      server->stop();
    }
    std::cout << experiments::summary_document(scenario, outcome) << std::flush;
    std::cerr << "log:     " << files.log.string() << "\nsummary: " << files.summary.string() << "\n";
    if (files.plotted)
      std::cerr << "plot:    " << files.plot.string() << "\n";
    else if (!no_plot_)
      std::cerr << "plot:    not drawn: " << files.plot_error << "\n";
    return 0;
  }

 private:
  std::string scenario_, out_;
  std::string engine_ = "bullet";
  std::vector<std::string> params_;
  bool no_plot_ = false;
  LiveOptions live_;
  CLI::Option* rtf_ = nullptr;
  double realtime_factor_ = 1.0;
};

HRCSCAN_REGISTER_VERB(RunVerb, "run", "Run one simulated scanning session of a scenario")

}  // namespace hrcscan::cli
