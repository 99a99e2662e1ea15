#pragma once
// One HIL run through `hrcscan deploy` against the rig (its config among `args`), and the
// checks of issue 10's HIL targets on its figures: shared by the TT, the speed channel's and
// the stiffness-range HIL tests.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <tuple>
#include <vector>

#include "tests/emulator/deploy_process.hpp"
#include "tests/emulator/deploy_rig.hpp"
#include "tests/emulator/hil_figures.hpp"

namespace hrcscan::emulator::testing {

struct HilRun {
  int code = -1;       ///< deploy's exit code (0: no stop)
  std::string err;     ///< its stderr
  HilFigures figures;  ///< of the rig's truth
  std::size_t samples = 0;
};

/// With HRCSCAN_HIL_TRACE_DIR set, a run's deploy log (DIR/<rig>_log.csv) and the surface's
/// truth (DIR/<rig>_truth.csv: t_s from the first F/T record, force_n, tcp_z_m) are kept there
/// for a look at the ticks (the rig's folder goes with the rig).
inline void keep_hil_trace(const DeployRig& rig, const std::vector<SurfaceSample>& truth) {
  const char* dir = std::getenv("HRCSCAN_HIL_TRACE_DIR");
  if (dir == nullptr || *dir == '\0' || truth.empty()) return;
  const std::filesystem::path out(dir);
  std::filesystem::create_directories(out);
  const std::string name = rig.dir().filename().string();
  std::error_code ec;
  std::filesystem::copy_file(rig.dir() / "log.csv", out / (name + "_log.csv"),
                             std::filesystem::copy_options::overwrite_existing, ec);
  std::ofstream csv(out / (name + "_truth.csv"));
  csv << "t_s,force_n,tcp_z_m\n";
  for (const SurfaceSample& s : truth) {
    csv << std::chrono::duration<double>(s.t - truth.front().t).count() << ',' << s.force_n << ',' << s.tcp_z_m << '\n';
  }
}

/// Deploys for `run_s` s and takes the figures of the surface's truth.
inline HilRun run_hil(DeployRig& rig, std::vector<std::string> args, double run_s) {
  args.insert(args.end(), {"--duration", std::to_string(run_s), "--quiet"});
  DeployProcess deploy(args, rig.dir());
  HilRun r;
  if (!deploy.started()) return r;
  r.code = deploy.wait(run_s + 30.0);
  r.err = deploy.stderr_text();
  const std::vector<SurfaceSample> truth = rig.surface_samples();
  r.samples = truth.size();
  r.figures = hil_figures(truth);
  keep_hil_trace(rig, truth);
  return r;
}

/// The TT HIL deploy: the shipped tuned.yaml and controller (the emulators' truth for load and
/// friction) behind the TT lookahead `lookahead_s`, the probe 20 mm above an undamped spring of
/// `stiffness_n_per_m`, for `run_s` s. `name` prefixes the rig's folder.
inline HilRun run_tt_hil(const std::string& name, double lookahead_s, double stiffness_n_per_m, double run_s = 8.0) {
  DeployRigOptions o;
  o.surface_stiffness_n_per_m = stiffness_n_per_m;
  o.surface_gap_m = 0.02;
  DeployRig rig(name + "_" + std::to_string(std::lround(lookahead_s * 1e3)) + "_" +
                    std::to_string(std::lround(stiffness_n_per_m)),
                o);
  rig.lookahead_s = lookahead_s;
  rig.params_line = std::string("params: [") + HRCSCAN_DATA_DIR + "/params/emulator.yaml, " + HRCSCAN_DATA_DIR +
                    "/params/tuned.yaml]\n";
  return run_hil(rig, {"--config", rig.write_config().string()}, run_s);
}

/// The run held: no stop, a touch, at least 1 s held after settling (fatal failures).
inline void assert_held(const HilRun& r) {
  ASSERT_EQ(r.code, 0) << r.err;  // no stop
  ASSERT_GT(r.samples, 1000u);
  ASSERT_GE(r.figures.touch_s, 0.0) << "never touched\n" << r.err;
  ASSERT_GT(r.figures.held_samples, 1000) << "less than 1 s held after settling";
}

/// One table row for the note and the README.
inline void print_hil_row(const std::string& what, const HilFigures& f) {
  std::printf(
      "| %s | touch at %4.2f s | true peak %5.2f N | RMS %4.2f N | within 1 N %5.1f %% | approach %4.1f mm/s |\n",
      what.c_str(), f.touch_s, f.peak_n, f.rms_n, 100.0 * f.within_share, f.approach_m_s * 1e3);
}

/// Issue 10's HIL targets: approach <= 25 mm/s (+ the 50 ms window's rounding), RMS of f - 5 N
/// <= 0.6 N and within ±1 N >= 90 % once settled, and a true peak <= 7.5 N.
inline void expect_hil_targets(const HilFigures& f) {
  EXPECT_LE(f.approach_m_s, 0.025 + 0.001);
  EXPECT_LE(f.peak_n, 7.5);
  EXPECT_LE(f.rms_n, 0.6);
  EXPECT_GE(f.within_share, 0.9);
}

/// A held run's checks in the order every HIL test takes them: held (fatal), its row for the note
/// and the README under `what`, issue 10's targets.
inline void expect_held_to_targets(const HilRun& r, const std::string& what) {
  assert_held(r);
  if (::testing::Test::HasFatalFailure()) return;
  print_hil_row(what, r.figures);
  expect_hil_targets(r.figures);
}

/// The name of a (latency s, stiffness N/m) test parameter: "30ms_2500Npm".
inline std::string latency_stiffness_name(const ::testing::TestParamInfo<std::tuple<double, double>>& i) {
  return std::to_string(std::lround(std::get<0>(i.param) * 1e3)) + "ms_" +
         std::to_string(std::lround(std::get<1>(i.param))) + "Npm";
}

}  // namespace hrcscan::emulator::testing
