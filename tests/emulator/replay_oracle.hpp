#pragma once
// The replay oracle of a deploy run: `hrcscan replay` of the deploy's tick log, with the deploy
// file's timing (`--deploy`), gives every tick's outputs as deployed — the commands, the brake,
// f_e, k_v, k̂_e and the stop columns, within 1e-9 — so a log from the robot can be re-run
// through the controller and trusted. Shared by the TT and the speed channel's deploy tests.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "core/log/tick_log.hpp"
#include "tests/emulator/deploy_process.hpp"
#include "tests/emulator/deploy_rig.hpp"  // log_column, CsvTable

namespace hrcscan::emulator::testing {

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

/// Every output column of `replayed` equals the deploy log's on every row: numbers within 1e-9
/// (NaN where the log has none), words (safety, stop_action) exactly.
inline void expect_replays_as_deployed(const DeployRig& rig, const std::filesystem::path& replayed_csv) {
  const CsvTable deployed = CsvTable::read(rig.dir() / "log.csv"), replayed = CsvTable::read(replayed_csv);
  ASSERT_GT(deployed.rows(), 150u);
  ASSERT_EQ(replayed.rows(), deployed.rows());
  const auto number = [](const std::string& cell, double& x) {
    char* end = nullptr;
    x = std::strtod(cell.c_str(), &end);
    return !cell.empty() && *end == '\0';
  };
  for (const std::string& column : tick_log_output_columns()) {
    const std::size_t d = deployed.index(column), p = replayed.index(column);
    for (std::size_t r = 0; r < deployed.rows(); ++r) {
      double a = 0.0, b = 0.0;
      if (!number(deployed.text(r, d), a)) {
        ASSERT_EQ(replayed.text(r, p), deployed.text(r, d)) << column << " row " << r;
      } else if (std::isnan(a)) {
        ASSERT_TRUE(number(replayed.text(r, p), b) && std::isnan(b)) << column << " row " << r;
      } else {
        ASSERT_TRUE(number(replayed.text(r, p), b)) << column << " row " << r;
        ASSERT_NEAR(b, a, 1e-9) << column << " row " << r;
      }
    }
  }
}

}  // namespace hrcscan::emulator::testing
