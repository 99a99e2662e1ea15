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

}  // namespace hrcscan::cli
