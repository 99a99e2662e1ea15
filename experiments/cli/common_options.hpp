#pragma once
// Options shared by the verbs that run the controller (--config and --params), and by those
// that run studies over conditions (--damping and --channel: tune, compare-gains).

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "core/control/controller_config.hpp"
#include "core/control/parameters.hpp"
#include "experiments/study/run_conditions.hpp"

namespace hrcscan::cli {

struct ControllerOptions {
  std::string config_path;                ///< empty: data/config/controller.yaml
  std::vector<std::string> params_paths;  ///< merged in order; empty: the paper's defaults, no load

  void add_to(CLI::App& app);
  ControllerConfig load_config() const;
  Parameters load_params() const;
};

/// --damping (contact-damping variants) and --channel (the command channel of the runs).
struct ConditionOptions {
  std::string damping;  ///< as given; empty: the phantoms' own
  std::string channel;  ///< tt | speed; empty: the scenarios'

  /// `channel_sources`: where the speed channel's other keys come from, for the help text.
  void add_to(CLI::App& app, const std::string& channel_sources = "the scenarios' timing");
  /// Sets the conditions' damping list and channel (InputError naming --damping).
  void apply(experiments::RunConditions& c) const;
};

/// The shipped data directory (HRCSCAN_DATA env var overrides the build-time path).
std::string data_dir();

}  // namespace hrcscan::cli
