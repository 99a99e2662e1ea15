// Issue 21's HIL figures (those of issue 10) through `hrcscan deploy` against the EC
// emulator under the model HRCSCAN_EC_MODEL names (ctest -L conformance: each): the shipped
// tuned.yaml and controller, the probe 20 mm above a spring surface (600 and 2500 N/m), the
// TT lookahead 30, 110 and 200 ms. The truth is the rig's: the surface's force at every F/T
// record and the arm's TCP height then. Targets: no stop, RMS of f − 5 N ≤ 0.6 N and within
// ±1 N ≥ 90 % once settled (from 2 s after the touch), true peak ≤ 7.5 N, approach ≤ 25 mm/s.
// The undamped stiffness range 300–10 000 N/m at every validated latency, in the default
// model only, is hil_stiffness_range.cpp.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <tuple>

#include "tests/emulator/deploy_rig.hpp"
#include "tests/emulator/hil_run.hpp"

namespace hrcscan::emulator {
namespace {

using namespace testing;

class DeployHil : public ::testing::TestWithParam<std::tuple<double, double>> {};

TEST_P(DeployHil, HoldsTheForceFromTwentyMillimetres) {
  // Control figures, not memory errors: under sanitizers the deploy process runs slower than
  // its 20 ms period and the figures would be the machine's.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  GTEST_SKIP() << "sanitizer build: control figures are measured in the release build";
#endif
  const auto [lookahead, stiffness] = GetParam();
  const HilRun r = run_tt_hil("hil", lookahead, stiffness);
  char what[96];
  std::snprintf(what, sizeof what, "EC model %-7s | lookahead %3.0f ms | %5.0f N/m", ec_tt_model_name().c_str(),
                lookahead * 1e3, stiffness);
  // The touch peak too (it was 7.8 N at 30 ms on 2500 N/m before the touch braked on the
  // tick's end force and a tick early, and the F/T filter restarted at the touch).
  expect_held_to_targets(r, what);
}

INSTANTIATE_TEST_SUITE_P(LookaheadStiffness, DeployHil,
                         ::testing::Combine(::testing::Values(0.03, 0.11, 0.2), ::testing::Values(600.0, 2500.0)),
                         latency_stiffness_name);

}  // namespace
}  // namespace hrcscan::emulator
