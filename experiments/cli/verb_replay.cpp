// hrcscan replay: feed a tick log through the controller, write inputs + outputs.

#include <iostream>

#include "core/io/input_error.hpp"

#include "experiments/cli/common_options.hpp"
#include "experiments/cli/verb.hpp"
#include "experiments/run/replay.hpp"

namespace hrcscan::cli {

class ReplayVerb final : public Verb {
 public:
  void setup(CLI::App& app) override {
    options_.add_to(app);
    app.add_option("--input", input_, "tick log (DESIGN.md input columns)")->required()->check(CLI::ExistingFile);
    app.add_option("--output", output_, "output CSV: the input columns plus the controller's outputs")->required();
    app.add_option("--latency", latency_s_,
                   "the recorded robot's command latency (s; RobotTiming::command_latency_s): required when the "
                   "gains name gains.reference_latency_s")
        ->check(CLI::Range(0.0, 1.0));
  }
  int run() override {
    ControllerConfig config = options_.load_config();
    const Parameters params = options_.load_params();
    if (params.gains.reference_latency_s > 0.0 && !(latency_s_ > 0.0))
      throw InputError("--latency",
                       "required: the gains are scheduled on the command latency (gains.reference_latency_s); "
                       "give the recorded robot's");
    config.command_latency_s = latency_s_;
    const std::size_t rows = replay_file(input_, output_, config, params);
    std::cerr << "replayed " << rows << " ticks -> " << output_ << "\n";
    return 0;
  }

 private:
  ControllerOptions options_;
  std::string input_, output_;
  double latency_s_ = 0.0;
};

HRCSCAN_REGISTER_VERB(ReplayVerb, "replay", "Feed a recorded tick log through the controller")

}  // namespace hrcscan::cli
