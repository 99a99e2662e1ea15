// Issue 22's HIL targets over the stiffness range: `hrcscan deploy` with the shipped
// tuned.yaml and controller against the EC emulator (its default TT model; the models'
// differences are test_deploy_hil.cpp's, under ctest -L conformance), the probe 20 mm above an
// undamped spring from 300 to 10 000 N/m, at TT lookaheads across tuned.yaml's validated
// range. Targets: no stop, RMS of f − 5 N ≤ 0.6 N and within ±1 N ≥ 90 % once settled, true
// peak ≤ 7.5 N, approach ≤ 25 mm/s (the rig's truth) — the peak met everywhere since the touch
// brakes on the tick's end force and a tick early (force.touch_force_limit_n) and the F/T
// filter restarts at the touch (force.reseed_filter_at_touch; it was 8.9 N on 5000 N/m at 30 ms
// and 8.0–10.4 N on 10 000 N/m before).

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <tuple>

#include "tests/emulator/deploy_rig.hpp"
#include "tests/emulator/hil_run.hpp"

namespace hrcscan::emulator {
namespace {

using namespace testing;

class DeployHilStiffnessRange : public ::testing::TestWithParam<std::tuple<double, double>> {};

TEST_P(DeployHilStiffnessRange, HoldsTheForceOnAnUndampedSpring) {
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  GTEST_SKIP() << "sanitizer build: control figures are measured in the release build";
#endif
  const auto [lookahead, stiffness] = GetParam();
  const HilRun r = run_tt_hil("hil_range", lookahead, stiffness);
  char what[64];
  std::snprintf(what, sizeof what, "lookahead %3.0f ms | %5.0f N/m", lookahead * 1e3, stiffness);
  expect_held_to_targets(r, what);
}

INSTANTIATE_TEST_SUITE_P(LookaheadStiffness, DeployHilStiffnessRange,
                         ::testing::Combine(::testing::Values(0.02, 0.03, 0.11, 0.2),
                                            ::testing::Values(300.0, 5000.0, 10000.0)),
                         latency_stiffness_name);

}  // namespace
}  // namespace hrcscan::emulator
