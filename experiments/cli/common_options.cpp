#include "experiments/cli/common_options.hpp"

#include <cstdlib>
#include <filesystem>

#include "core/config/controller_config_file.hpp"
#include "core/config/parameters_file.hpp"
#include "sim/phantom_file.hpp"

namespace hrcscan::cli {

std::string data_dir() {
  if (const char* env = std::getenv("HRCSCAN_DATA")) return env;
  return sim::shipped_data_dir().string();
}

void ControllerOptions::add_to(CLI::App& app) {
  app.add_option("--config", config_path, "controller YAML (default: data/config/controller.yaml)")
      ->check(CLI::ExistingFile);
  app.add_option("--params", params_paths, "parameters YAML (load, friction, gains); repeat to merge, later files win")
      ->check(CLI::ExistingFile);
}

ControllerConfig ControllerOptions::load_config() const {
  const std::string path = config_path.empty() ? data_dir() + "/config/controller.yaml" : config_path;
  return load_controller_config(path);
}

Parameters ControllerOptions::load_params() const {
  Parameters p;
  for (const auto& path : params_paths) merge_parameters(path, p);
  return p;
}

void ConditionOptions::add_to(CLI::App& app, const std::string& channel_sources) {
  app.add_option("--damping", damping,
                 "contact dampings, N·s/m, comma-separated; own = the phantom's, 0 = an undamped spring "
                 "(default own)");
  app.add_option("--channel", channel,
                 "the command channel of the runs: tt (TT lookahead) | speed (moveBySpeedl: the latencies are its "
                 "delay; acc, arot and t from " +
                     channel_sources + "). Default: the scenarios' (tt)")
      ->check(CLI::IsMember({"tt", "speed"}));
}

void ConditionOptions::apply(experiments::RunConditions& c) const {
  if (!damping.empty()) c.contact_damping_ns_per_m = experiments::parse_damping_list(damping, "--damping");
  if (!channel.empty()) c.channel = channel == "speed" ? CommandChannel::kSpeed : CommandChannel::kTt;
}

}  // namespace hrcscan::cli
