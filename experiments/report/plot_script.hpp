#pragma once
// Figures are drawn by the python scripts in scripts/ (Debian's matplotlib,
// /usr/bin/python3, Agg backend); each script writes its PNG atomically.

#include <filesystem>
#include <string>
#include <vector>

namespace hrcscan::experiments {

/// scripts/ of the source tree (HRCSCAN_SCRIPTS env var overrides it).
std::filesystem::path scripts_dir();

/// Runs `/usr/bin/python3 scripts/<script> args...`. Returns false (and sets
/// `error`) if python or matplotlib is missing or the script fails: the caller
/// keeps its other outputs and reports the missing figure.
bool run_plot_script(const std::string& script, const std::vector<std::string>& args, std::string& error);

}  // namespace hrcscan::experiments
