// `hrcscan run`'s outputs: the tick log with the truth columns, the summary, the plot.

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "core/io/csv_table.hpp"
#include "core/log/tick_log.hpp"
#include "experiments/run/run_output.hpp"
#include "sim/physics_engine.hpp"

namespace hrcscan::experiments {
namespace {

TEST(RunOutput, LogSummaryAndPlot) {
  const Scenario s = load_scenario(std::string(HRCSCAN_DATA_DIR) + "/scenarios/belly_hrc.yaml");
  const auto dir = std::filesystem::path(HRCSCAN_BINARY_DIR) / "test_run_output";
  std::filesystem::remove_all(dir);
  const bool can_plot = std::filesystem::exists("/usr/bin/python3");
  RunOutcome outcome;
  const RunFiles files = run_to_directory(s, dir, can_plot, &outcome);

  // The log: one row per tick, the DESIGN.md columns, then the truth columns.
  const std::vector<ControllerInput> inputs = read_tick_log_inputs(files.log);
  EXPECT_EQ(inputs.size(), outcome.trace.size());
  EXPECT_EQ(static_cast<long>(inputs.size()), std::lround(s.duration_s / s.controller.period_s));
  std::ifstream log(files.log);
  std::string header;
  std::getline(log, header);
  for (const auto& c : tick_log_output_columns()) EXPECT_NE(header.find(c), std::string::npos) << c;
  for (const auto& c : truth_columns()) EXPECT_NE(header.find(c), std::string::npos) << c;
  // The replayable inputs are what the controller saw.
  EXPECT_EQ(inputs.back().t, outcome.trace.t_s.back());

  std::ifstream js(files.summary);
  const nlohmann::json j = nlohmann::json::parse(js);
  for (const char* key : {"settling_time_s", "steady_rms_error_n", "within_1n_fraction", "within_2n_fraction",
                          "peak_force_n", "mean_normal_angle_deg", "p95_normal_angle_deg", "contact_lost_fraction",
                          "safety_stops", "sim_time_s", "wall_time_s", "real_time_factor"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["scenario"]["name"], "belly_hrc");
  // What it ran on: the engine and the robot's command channel and latency.
  EXPECT_EQ(j["scenario"]["engine"], sim::engine_name(s.world.engine));
  EXPECT_EQ(j["scenario"]["command_channel"], "tt");
  EXPECT_DOUBLE_EQ(j["scenario"]["command_latency_s"].get<double>(), s.world.timing.command_latency_s());
  EXPECT_DOUBLE_EQ(j["peak_force_n"].get<double>(), outcome.summary.peak_force_n);
  if (can_plot) {
    EXPECT_TRUE(files.plotted) << files.plot_error;
    EXPECT_GT(std::filesystem::file_size(files.plot), 10000u);
  }
  // No temporary file is left behind.
  for (const auto& e : std::filesystem::directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
}

}  // namespace
}  // namespace hrcscan::experiments
