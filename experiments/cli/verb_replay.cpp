// hrcscan replay: feed a tick log through the controller, write inputs + outputs.

#include <iostream>

#include "core/config/robot_timing_file.hpp"
#include "core/io/input_error.hpp"
#include "core/robot/robot_timing.hpp"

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
    auto* latency = app.add_option("--latency", latency_s_,
                                   "the recorded robot's TT command latency (s; RobotTiming::command_latency_s)")
                        ->check(CLI::Range(0.0, 1.0));
    auto* deploy = app.add_option("--deploy", deploy_,
                                  "the recorded robot's timing from the deploy YAML it ran with (its channel, "
                                  "lookahead or speed-channel keys), as deploy applies it")
                       ->check(CLI::ExistingFile);
    auto* timing = app.add_option("--timing", timing_, "the recorded robot's timing file (hrcscan identify-latency)")
                       ->check(CLI::ExistingFile);
    latency->excludes(deploy)->excludes(timing);
    deploy->excludes(timing);
  }
  int run() override {
    ControllerConfig config = options_.load_config();
    const Parameters params = options_.load_params();
    if (!deploy_.empty() || !timing_.empty()) {
      // As deploy does: the gains' latency and the brake's coast (and with it the approach's
      // speed) from the robot's timing. A speed-channel log replays as deployed only so.
      const RobotTiming t = !deploy_.empty() ? load_deploy_timing(deploy_) : load_robot_timing(timing_);
      apply_robot_timing(config, t, config.period_s);
    } else {
      if (params.gains.reference_latency_s > 0.0 && !(latency_s_ > 0.0))
        throw InputError("--latency",
                         "required: the gains are scheduled on the command latency (gains.reference_latency_s); "
                         "give the recorded robot's (or --deploy / --timing)");
      config.command_latency_s = latency_s_;
    }
    const std::size_t rows = replay_file(input_, output_, config, params);
    std::cerr << "replayed " << rows << " ticks -> " << output_ << "\n";
    return 0;
  }

 private:
  ControllerOptions options_;
  std::string input_, output_, deploy_, timing_;
  double latency_s_ = 0.0;
};

HRCSCAN_REGISTER_VERB(ReplayVerb, "replay", "Feed a recorded tick log through the controller")

}  // namespace hrcscan::cli
