// What issue 10 measured as a new user meets it, now with the shipped latency schedule:
// data/params/tuned.yaml and the default controller through `hrcscan deploy` against the EC
// emulator, whose arm plays the TT buffer at the shipped deploy file's 0.1 s lookahead, the
// Net F/T emulator reading a spring surface 5 mm under the probe (600 and 3000 N/m). Before,
// the probe dived and the run stopped within 0.25 s at a true 26 N (52 N on 3000 N/m); now
// deploy takes the gains without an override (validated for 20–120 ms), names the set it runs,
// touches gently and holds f_d. The truth is the surface's force at every F/T record. Its tick
// log replays as deployed (replay_oracle.hpp).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "tests/emulator/deploy_rig.hpp"
#include "tests/emulator/deploy_process.hpp"
#include "tests/emulator/replay_oracle.hpp"

namespace hrcscan::emulator {
namespace {

using namespace testing;
using Clock = std::chrono::steady_clock;

void holds_the_force_behind_the_shipped_lookahead(double stiffness_n_per_m) {
  DeployRigOptions o;
  o.surface_stiffness_n_per_m = stiffness_n_per_m;
  DeployRig rig("tuned_" + std::to_string(std::lround(stiffness_n_per_m)), o);
  rig.lookahead_s = 0.1;
  rig.params_line = std::string("params: [") + HRCSCAN_DATA_DIR + "/params/emulator.yaml, " + HRCSCAN_DATA_DIR +
                    "/params/tuned.yaml]\n";
  const auto config = rig.write_config();
  const double run_s = 6.0;
  DeployProcess deploy({"--config", config.string(), "--duration", std::to_string(run_s), "--quiet"}, rig.dir());
  ASSERT_TRUE(deploy.started());
  const int code = deploy.wait(run_s + 30.0);
  const std::string err = deploy.stderr_text();
  ASSERT_EQ(code, 0) << err;
  EXPECT_NE(err.find("the set for 0.12 s of the 6 in the latency schedule"), std::string::npos) << err;

  const std::vector<SurfaceSample> truth = rig.surface_samples();
  ASSERT_GT(truth.size(), 1000u);
  const auto t0 = truth.front().t;
  const auto at = [&](const SurfaceSample& s) { return std::chrono::duration<double>(s.t - t0).count(); };
  double peak = 0.0, sum = 0.0, worst = 0.0;
  long n = 0;
  const double t_end = at(truth.back());
  for (const SurfaceSample& s : truth) {
    peak = std::max(peak, s.force_n);
    if (at(s) > t_end - 2.0) {  // the last 2 s: held
      sum += s.force_n;
      worst = std::max(worst, std::abs(s.force_n - 5.0));
      ++n;
    }
  }
  ASSERT_GT(n, 100);
  const double mean = sum / static_cast<double>(n);
  std::printf("| %4.0f N/m behind 0.1 s | true peak %5.2f N | last 2 s: mean %5.2f N, worst |f - 5| %4.2f N |\n",
              stiffness_n_per_m, peak, mean, worst);
  EXPECT_LE(peak, 7.5);  // the first-contact bound, 1.5 |f_d|
  EXPECT_NEAR(mean, 5.0, 0.2);
  EXPECT_LE(worst, 1.0);
  // Its tick log replays as deployed with the deploy file (the latency schedule's set and the
  // touch): every output column on every row.
  expect_replays_as_deployed(rig, replay_deploy_log(rig,
                                                    {std::string(HRCSCAN_DATA_DIR) + "/params/emulator.yaml",
                                                     std::string(HRCSCAN_DATA_DIR) + "/params/tuned.yaml"},
                                                    {"--deploy", config.string()}, "replay.csv"));
}

TEST(DeployTunedGains, HoldTheForceOnASoftSurfaceBehindTheShippedLookahead) {
  holds_the_force_behind_the_shipped_lookahead(600.0);
}

TEST(DeployTunedGains, HoldTheForceOnAStiffSurfaceBehindTheShippedLookahead) {
  holds_the_force_behind_the_shipped_lookahead(3000.0);
}

}  // namespace
}  // namespace hrcscan::emulator
