#pragma once
// The replay oracle of a deploy run: `hrcscan replay` of the deploy's tick log, with the deploy
// file's timing (`--deploy`), gives every tick's outputs as deployed — the commands, the brake,
// f_e, k_v, k̂_e and the stop columns, within 1e-9 — so a log from the robot can be re-run
// through the controller and trusted. Shared by the TT and the speed channel's deploy tests.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/log/tick_log.hpp"
#include "tests/emulator/deploy_process.hpp"
#include "tests/emulator/deploy_rig.hpp"

namespace hrcscan::emulator::testing {

/// One column of a tick log (or a replay's output), by name, as numbers (NaN where not a
/// number); empty if the column is absent.
inline std::vector<double> log_column(const std::filesystem::path& path, const std::string& name) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  std::stringstream hs(line);
  for (std::string cell; std::getline(hs, cell, ',');) names.push_back(cell);
  const auto col = static_cast<std::size_t>(std::find(names.begin(), names.end(), name) - names.begin());
  std::vector<double> out;
  if (col == names.size()) return out;
  while (std::getline(in, line)) {
    std::stringstream ls(line);
    std::string cell;
    for (std::size_t i = 0; i <= col && std::getline(ls, cell, ','); ++i) {
    }
    out.push_back(std::strtod(cell.c_str(), nullptr));
  }
  return out;
}

/// Replays the rig's deploy log (log.csv) with the shipped controller, `params` and `timing`
/// (e.g. {"--deploy", deploy.yaml}) into the rig's folder as `name`; returns its path.
inline std::filesystem::path replay_deploy_log(const DeployRig& rig, const std::vector<std::string>& params,
                                               const std::vector<std::string>& timing, const std::string& name) {
  std::vector<std::string> args = {"--config", std::string(HRCSCAN_DATA_DIR) + "/config/controller.yaml"};
  for (const std::string& p : params) args.insert(args.end(), {"--params", p});
  args.insert(args.end(), {"--input", (rig.dir() / "log.csv").string(), "--output", (rig.dir() / name).string()});
  args.insert(args.end(), timing.begin(), timing.end());
  HrcscanProcess p("replay", args, rig.dir());
  EXPECT_EQ(p.wait(60.0), 0) << p.stderr_text();
  return rig.dir() / name;
}

/// Every output column of `replayed` equals the deploy log's on every row (within 1e-9; NaN
/// where the log has none).
inline void expect_replays_as_deployed(const DeployRig& rig, const std::filesystem::path& replayed_csv) {
  const std::filesystem::path log = rig.dir() / "log.csv";
  for (const std::string& column : tick_log_output_columns()) {
    const std::vector<double> deployed = log_column(log, column), replayed = log_column(replayed_csv, column);
    ASSERT_GT(deployed.size(), 150u) << column;
    ASSERT_EQ(replayed.size(), deployed.size()) << column;
    for (std::size_t i = 0; i < deployed.size(); ++i) {
      if (std::isnan(deployed[i])) {
        ASSERT_TRUE(std::isnan(replayed[i])) << column << " row " << i;  // no figure (safety_value)
      } else {
        ASSERT_NEAR(replayed[i], deployed[i], 1e-9) << column << " row " << i;
      }
    }
  }
}

}  // namespace hrcscan::emulator::testing
