// Issue 11's relief figures through `hrcscan deploy` (ctest labels `emulator` and
// `faults`): the process against the EC emulator and the Net F/T emulator, whose
// surface is a 20 000 N/m spring 5 mm under the start TCP (the rig's surface model,
// from the emulated arm's joints at each 1 kHz F/T record: the truth here). The
// shipped controller.yaml (safety.max_force_n 20 N) with the tuned gains, f_d raised
// to −25 N so that the force loop presses through the limit after the touch; the
// TT lookahead 20 ms and the shipped 100 ms.
//   retract: the reflex is named (force_limit_raw, from the records' extremes), the
//            true peak stays within max_force_n + 5 N, |F| < 1 N within 0.5 s of the
//            stop tick and stays so, `stop` reaches the emulator after it, the tick
//            log is complete (rows = ticks) and the summary JSON names the reflex,
//            its figure and the retract;
//   hold:    the same stop left pressing (the figure printed, not required).
// Each prints a row: condition | reaction | true peak | time to |F| < 1 N | stop | log.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>

#include <nlohmann/json.hpp>

#include "tests/emulator/deploy_rig.hpp"

namespace hrcscan::emulator {
namespace {

using namespace testing;
namespace fs = std::filesystem;

constexpr double kStiffness = 20000.0;
constexpr double kMaxForce = 20.0;  // the shipped safety.max_force_n
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct DeployRelief {
  int code = -1;
  std::string err;
  LogSummary log;
  long ticks = -1;
  long retract_rows = 0;
  std::size_t targets = 0;
  double peak_n = 0.0;      ///< the surface's true peak over the run
  double cross_s = kNaN;    ///< the true force first above max_force_n, before the stop (s; negative)
  double release_s = kNaN;  ///< first record after the stop below 1 N (s after the stop)
  double max_after_release_n = 0.0;
  double left_n = kNaN;        ///< the true force of the last record
  bool stop_received = false;  ///< `stop` after the relief (the hold), or the hold's
  long relief_moves = 0;       ///< moveByLine calls
  long inits = 0;              ///< transparent_transmission_init calls (> 1: re-initialised after a clear)
  nlohmann::json summary;
};

long count_rows_with(const fs::path& log, const std::string& cell) {
  std::ifstream in(log);
  std::string line;
  long n = 0;
  while (std::getline(in, line))
    if (line.find("," + cell + ",") != std::string::npos) ++n;
  return n;
}

DeployRelief run_deploy_relief(const std::string& name, double lookahead_s, const std::string& action,
                               double stiffness = kStiffness) {
  DeployRigOptions o;
  o.surface_stiffness_n_per_m = stiffness;
  DeployRig rig(name, o);
  rig.lookahead_s = lookahead_s;
  rig.controller_line =
      std::string("controller: {file: ") + HRCSCAN_DATA_DIR +
      "/config/controller.yaml, force: {desired_force_n: -25}, safety: {on_stop_in_contact: " + action + "}}\n";
  // The emulators' truth (weightless, frictionless) and the tuned gains (validated for 20 ms
  // only: kUnvalidated for 100 ms, as for every driver test).
  const std::string params = std::string("params: [") + HRCSCAN_DATA_DIR + "/params/emulator.yaml, " +
                             HRCSCAN_DATA_DIR + "/params/tuned.yaml]\n";
  const fs::path config = rig.write_config(0.05, "", "", params);
  DeployProcess deploy({"--config", config.string(), kUnvalidated}, rig.dir());
  DeployRelief r;
  if (!deploy.started()) return r;
  r.code = deploy.wait(30.0);
  r.err = deploy.stderr_text();
  const fs::path log = rig.dir() / "log.csv";
  if (!fs::exists(log)) return r;
  r.log = summarize_log(log);
  r.ticks = reported_ticks(r.err);
  r.retract_rows = count_rows_with(log, "retract");
  const auto times = rig.ec().tt_target_times();
  r.targets = times.size();
  // The stop tick's first `stop`: the relief's (stop, then moveByLine) or the hold's
  // (clear, then stop). No target is streamed after it.
  const std::optional<Clock::time_point> stop_tick = rig.ec().first_call_time("stop");
  if (!stop_tick) return r;
  const auto t_stop = *stop_tick;
  const auto samples = rig.surface_samples();
  for (const SurfaceSample& s : samples) {
    r.peak_n = std::max(r.peak_n, s.force_n);
    const double dt = seconds_between(t_stop, s.t);  // > 0: after the stop
    if (std::isnan(r.cross_s) && s.force_n > kMaxForce) r.cross_s = dt;
    if (dt > 0.0) {
      if (std::isnan(r.release_s) && s.force_n < 1.0)
        r.release_s = dt;
      else if (!std::isnan(r.release_s))
        r.max_after_release_n = std::max(r.max_after_release_n, s.force_n);
    }
  }
  if (!samples.empty()) r.left_n = samples.back().force_n;
  r.relief_moves = rig.ec().calls("moveByLine");
  r.inits = rig.ec().calls("transparent_transmission_init");
  const auto t_hold = rig.ec().last_call_time("stop");
  r.stop_received = t_hold.has_value() && *t_hold >= t_stop && (action == "hold" || rig.ec().calls("stop") >= 2);
  const fs::path summary = rig.dir() / "log.summary.json";
  if (fs::exists(summary)) r.summary = nlohmann::json::parse(read_text(summary));
  const bool complete = static_cast<long>(r.log.rows) == r.ticks;
  std::printf(
      "| EC model %-7s | %5.0f N/m | deploy lookahead %3.0f ms %-7s | reaction %4.1f ticks | true peak %5.1f N | |F| < "
      "1 N %s%5.0f ms | "
      "left %5.1f N | stop received %-3s | log complete %-3s (%zu rows = %ld ticks) | %s |\n",
      ec_tt_model_name().c_str(), stiffness, 1e3 * lookahead_s, action.c_str(), -r.cross_s / kPeriod, r.peak_n,
      std::isnan(r.release_s) ? "never " : "after ", std::isnan(r.release_s) ? 0.0 : 1e3 * r.release_s, r.left_n,
      r.stop_received ? "yes" : "no", complete ? "yes" : "no", r.log.rows, r.ticks,
      r.summary.is_object() ? r.summary.value("stop_reflex", std::string()).c_str() : "no summary");
  return r;
}

class DeployRelief20kNm : public ::testing::TestWithParam<double> {};

TEST_P(DeployRelief20kNm, RetractRelievesWithinHalfASecondAndHolds) {
  const double lookahead = GetParam();
  const DeployRelief r = run_deploy_relief("relief_retract", lookahead, "retract");
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("force_limit"), std::string::npos) << r.err;
  ASSERT_TRUE(r.summary.is_object()) << r.err;
  // The log: every tick a row; ok rows, then the stop's retract rows, then its hold.
  EXPECT_EQ(static_cast<long>(r.log.rows), r.ticks) << r.err;
  EXPECT_EQ(r.log.last_safety.rfind("force_limit", 0), 0u) << r.log.last_safety;
  EXPECT_GE(r.retract_rows, 1);
  // Only ok ticks stream (fewer if a clear ended TT and it was set up again); the retract is
  // the robot's own move (stop, then moveByLine), whatever TT did.
  EXPECT_LE(r.targets, r.log.ok_rows);
  EXPECT_EQ(r.relief_moves, 1);
  // The summary names the reflex and its figure, and the relief.
  const std::string reason = r.summary.value("stop_reason", std::string());
  EXPECT_TRUE(reason == "force_limit_raw" || reason == "force_limit") << reason;
  EXPECT_EQ(r.summary.value("stop_reflex", std::string()).rfind(reason + " ", 0), 0u) << r.summary.dump();
  EXPECT_GT(r.summary.value("stop_value", 0.0), kMaxForce);
  EXPECT_EQ(r.summary.value("stop_action", std::string()), "hold");  // relieved, then held
  EXPECT_GT(r.summary.value("retract_m", 0.0), 0.0);
  EXPECT_LE(r.summary.value("retract_m", 1.0), 0.01 + 1e-9);
  EXPECT_EQ(r.summary.value("ticks", -1L), r.ticks);
  // The truth: within max_force_n + 5 N, relieved within 0.5 s, and kept so (issue 21 asks 1 s).
  EXPECT_LE(r.peak_n, kMaxForce + 5.0);
  ASSERT_FALSE(std::isnan(r.release_s)) << "never relieved";
  EXPECT_LE(r.release_s, 0.5);
  EXPECT_LT(r.max_after_release_n, 1.0);
  EXPECT_TRUE(r.stop_received);
}

TEST_P(DeployRelief20kNm, HoldLeavesTheProbePressing) {
  const double lookahead = GetParam();
  const DeployRelief r = run_deploy_relief("relief_hold", lookahead, "hold");
  EXPECT_EQ(r.code, 1) << r.err;
  ASSERT_TRUE(r.summary.is_object()) << r.err;
  EXPECT_EQ(static_cast<long>(r.log.rows), r.ticks) << r.err;
  EXPECT_EQ(r.retract_rows, 0);
  EXPECT_EQ(r.summary.value("stop_action", std::string()), "hold");
  EXPECT_EQ(r.summary.value("retract_m", 1.0), 0.0);
  EXPECT_TRUE(r.stop_received);
  EXPECT_GT(r.left_n, 10.0);  // held where it stopped: still pressing
}

// Issue 21: relief < 1 N within 1 s of a force stop on a softer surface too (2500 N/m: the
// probe sinks 8 mm at 20 N, so the relief move must go most of its 10 mm), at the vendor's
// default 400 ms lookahead as well.
class DeployRelief2500Nm : public ::testing::TestWithParam<double> {};

TEST_P(DeployRelief2500Nm, RetractRelievesWithinASecondAndHolds) {
  const DeployRelief r = run_deploy_relief("relief_retract_soft", GetParam(), "retract", 2500.0);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("force_limit"), std::string::npos) << r.err;
  EXPECT_EQ(static_cast<long>(r.log.rows), r.ticks) << r.err;
  EXPECT_EQ(r.relief_moves, 1);
  ASSERT_FALSE(std::isnan(r.release_s)) << "never relieved";
  EXPECT_LE(r.release_s, 1.0);
  EXPECT_LT(r.max_after_release_n, 1.0);
  EXPECT_LT(r.left_n, 1.0);
  EXPECT_TRUE(r.stop_received);
}

INSTANTIATE_TEST_SUITE_P(Lookahead, DeployRelief2500Nm, ::testing::Values(0.1, 0.4),
                         [](const ::testing::TestParamInfo<double>& i) {
                           return std::to_string(std::lround(i.param * 1e3)) + "ms";
                         });

INSTANTIATE_TEST_SUITE_P(Lookahead, DeployRelief20kNm, ::testing::Values(0.02, 0.1),
                         [](const ::testing::TestParamInfo<double>& i) {
                           return std::to_string(std::lround(i.param * 1e3)) + "ms";
                         });

}  // namespace
}  // namespace hrcscan::emulator
