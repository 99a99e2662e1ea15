// Replay of the shipped example log: bit-identical twice, the closed-form
// contact force recovered, whole periods between rows, rows out of order rejected, and the
// CLI's exit codes.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/config/controller_config_file.hpp"
#include "core/control/hybrid_controller.hpp"
#include "core/config/parameters_file.hpp"
#include "core/io/csv_table.hpp"
#include "core/io/input_error.hpp"
#include "core/log/tick_log.hpp"
#include "experiments/run/replay.hpp"

namespace hrcscan {
namespace {

const std::string kData = HRCSCAN_DATA_DIR;
const std::string kExample = kData + "/logs/example_ticks.csv";

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::filesystem::path tmp(const std::string& name) { return std::filesystem::path(testing::TempDir()) / name; }

TEST(Replay, TwiceGivesBitIdenticalOutput) {
  const ControllerConfig cfg = load_controller_config(kData + "/config/controller.yaml");
  const Parameters params = load_parameters(kData + "/params/example.yaml");
  replay_file(kExample, tmp("replay_a.csv"), cfg, params);
  replay_file(kExample, tmp("replay_b.csv"), cfg, params);
  const std::string a = slurp(tmp("replay_a.csv"));
  EXPECT_GT(a.size(), 10000u);
  EXPECT_EQ(a, slurp(tmp("replay_b.csv")));
}

// A tick the robot did not take (an EC re-initialising TT after a brake): the session had the
// controller continue from the measured pose, and so does replay where tick_unplayed marks it.
TEST(Replay, ContinuesFromTheMeasuredPoseWhereTheRobotTookNoTarget) {
  const ControllerConfig cfg = load_controller_config(kData + "/config/controller.yaml");
  const Parameters params = load_parameters(kData + "/params/example.yaml");
  const auto inputs = read_tick_log_inputs(kExample);
  ASSERT_GT(inputs.size(), 60u);
  std::vector<bool> unplayed(inputs.size(), false);
  unplayed[40] = true;
  const auto plain = replay(inputs, cfg, params), marked = replay(inputs, cfg, params, unplayed);
  HybridController by_hand(cfg, params);
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    const double dt = i == 0 ? cfg.period_s : replay_dt(inputs[i - 1].t, inputs[i].t, cfg.period_s);
    const ControllerOutput out = by_hand.step(inputs[i], dt);
    ASSERT_EQ(out.cmd_RB.p, marked[i].cmd_RB.p) << "row " << i;
    if (i == 40) by_hand.continue_from(inputs[i].tcp_RB);
  }
  for (std::size_t i = 0; i <= 40; ++i) ASSERT_EQ(plain[i].cmd_RB.p, marked[i].cmd_RB.p) << "row " << i;
  EXPECT_NE(plain[41].cmd_RB.p, marked[41].cmd_RB.p);  // from the measured pose, not the last target
}

TEST(Replay, RecoversTheClosedFormContactForce) {
  ControllerConfig cfg;
  cfg.ft_filter.type = FtFilterType::kNone;
  const Parameters params = load_parameters(kData + "/params/example.yaml");
  const auto inputs = read_tick_log_inputs(kExample);
  const auto outputs = replay(inputs, cfg, params);
  ASSERT_EQ(inputs.size(), outputs.size());
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    // The generator's closed form: f_ez = −k_e·depth, k_e = 600 N/m, surface at z = 0.25 m.
    const double depth = std::max(0.0, 0.25 - inputs[i].tcp_RB.p.z());
    ASSERT_NEAR(outputs[i].external_SS.force.z(), -600.0 * depth, 1e-9) << "row " << i;
    ASSERT_EQ(outputs[i].safety, SafetyReason::kOk) << "row " << i;
    // While sliding, friction compensation removes μ|F_N| along the motion: no tangential force remains.
    if (i > 0 && depth > 0.0 && std::abs(inputs[i].tcp_RB.p.y() - inputs[i - 1].tcp_RB.p.y()) / 0.02 > 0.01) {
      ASSERT_NEAR(outputs[i].external_SS.force.y(), 0.0, 0.05) << "row " << i;
    }
  }
}

// A deploy log's t is each tick's measured start; the real-time loop steps the controller by
// whole periods (one, or more after skipped deadlines), and so does replay. A log of another
// rate keeps its own differences.
TEST(Replay, StepsByTheWholePeriodsBetweenRows) {
  EXPECT_EQ(replay_dt(1.000131, 1.020087, 0.02), 0.02);
  EXPECT_EQ(replay_dt(1.000131, 1.060402, 0.02), 3 * 0.02);  // two deadlines skipped
  EXPECT_EQ(replay_dt(0.0, 0.01, 0.02), 0.01);               // half a period: not this rate
  EXPECT_EQ(replay_dt(0.0, 0.004, 0.004), 0.004);
  EXPECT_DOUBLE_EQ(replay_dt(0.0, 0.033, 0.02), 0.033);  // neither
}

TEST(Replay, RowsOutOfOrderAreRejected) {
  std::string text = slurp(kExample);
  // Swap data rows 2 and 3.
  std::vector<std::string> lines;
  std::stringstream ss(text);
  for (std::string l; std::getline(ss, l);) lines.push_back(l);
  std::swap(lines[2], lines[3]);
  std::ofstream out(tmp("shuffled.csv"));
  for (const auto& l : lines) out << l << "\n";
  out.close();
  EXPECT_THROW(read_tick_log_inputs(tmp("shuffled.csv")), InputError);
  EXPECT_FALSE(std::filesystem::exists(tmp("never_written.csv")));
}

int run_cli(const std::string& args) {
  const std::string cmd = std::string(HRCSCAN_BINARY_DIR) + "/bin/hrcscan " + args + " >/dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(ReplayCli, WritesOutputAndRejectsBadInputWithExitCode2) {
  const auto out = tmp("cli_out.csv");
  std::filesystem::remove(out);
  ASSERT_EQ(
      run_cli("replay --params " + kData + "/params/example.yaml --input " + kExample + " --output " + out.string()),
      0);
  const CsvTable t = CsvTable::read(out);
  t.require(tick_log_input_columns());
  t.require(tick_log_output_columns());
  EXPECT_EQ(t.rows(), 600u);

  std::ofstream(tmp("garbage.csv")) << "t,px\n0,zz\n";
  const auto out2 = tmp("cli_never.csv");
  std::filesystem::remove(out2);
  EXPECT_EQ(run_cli("replay --input " + tmp("garbage.csv").string() + " --output " + out2.string()), 2);
  EXPECT_FALSE(std::filesystem::exists(out2));
  EXPECT_EQ(run_cli("replay --bogus"), 2);
  EXPECT_EQ(run_cli("replay --help"), 0);
}

}  // namespace
}  // namespace hrcscan
