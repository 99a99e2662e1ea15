#pragma once
// Options shared by the verbs that run the controller: --config and --params.

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "core/control/controller_config.hpp"
#include "core/control/parameters.hpp"

namespace hrcscan::cli {

struct ControllerOptions {
  std::string config_path;                ///< empty: data/config/controller.yaml
  std::vector<std::string> params_paths;  ///< merged in order; empty: the paper's defaults, no load

  void add_to(CLI::App& app);
  ControllerConfig load_config() const;
  Parameters load_params() const;
};

/// The shipped data directory (HRCSCAN_DATA env var overrides the build-time path).
std::string data_dir();

}  // namespace hrcscan::cli
