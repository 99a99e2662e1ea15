// The shipped tuned gains (data/params/tuned.yaml: a latency schedule, one gain set tuned at
// each of a few lookaheads from 20 to 120 ms) behind the robot's timing, on a seed not used
// for tuning (1001), both phantoms and their 3000 N/m variants, from 5 mm and from 0.2 m
// above the skin. What they are validated for, and what they hold there — every deploy target
// at 20 ms, most at 60 ms, and at 120 ms no stop anywhere and the soft belly's targets (the
// chest and the stiff variants are out of reach there: README, "Robust tuning") — pinned here
// so a change that moves it is seen.

#include <gtest/gtest.h>

#include <cmath>

#include "core/config/parameters_file.hpp"
#include "experiments/study/gain_comparison.hpp"

namespace hrcscan::experiments {
namespace {

const std::string kData = HRCSCAN_DATA_DIR;

class TunedGains : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    std::vector<Scenario> scenarios = {load_scenario(kData + "/scenarios/tune_belly.yaml"),
                                       load_scenario(kData + "/scenarios/tune_chest.yaml")};
    params_ = new Parameters(load_parameters(kData + "/params/tuned.yaml"));
    const std::vector<NamedGains> gains = {{"tuned", params_->gains}};
    // Rows: belly, belly 3000 N/m, chest, chest 3000 N/m (each from 5 mm and from 0.2 m);
    // columns: lookahead 20, 60 and 120 ms.
    RunConditions c;
    c.lookahead_s = {0.02, 0.06, 0.12};
    c.stiffness_n_per_m = {0.0, 3000.0};
    c.start_height_m = {0.005, 0.2};
    c.duration_after_contact_s = 8.0;
    rows_ = new std::vector<GainComparisonRow>(compare_gains(gains, scenarios, {1001}, c));
  }
  static void TearDownTestSuite() {
    delete rows_;
    delete params_;
    rows_ = nullptr;
    params_ = nullptr;
  }
  static int met(std::size_t column) {
    int n = 0;
    for (const GainComparisonRow& r : *rows_) n += r.meets[column] ? 1 : 0;
    return n;
  }
  static std::vector<GainComparisonRow>* rows_;
  static Parameters* params_;
};
std::vector<GainComparisonRow>* TunedGains::rows_ = nullptr;
Parameters* TunedGains::params_ = nullptr;

TEST_F(TunedGains, AreALatencyScheduleValidatedFromTwentyToAHundredAndTwentyMilliseconds) {
  const GainValidation& v = params_->gains_validated;
  ASSERT_TRUE(v.latency_s.has_value());
  EXPECT_DOUBLE_EQ(v.latency_s->min, 0.02);
  EXPECT_DOUBLE_EQ(v.latency_s->max, 0.12);
  ASSERT_TRUE(v.stiffness_n_per_m.has_value());
  EXPECT_LE(v.stiffness_n_per_m->min, 300.0);
  EXPECT_GE(v.stiffness_n_per_m->max, 3000.0);
  const ForceGains& g = params_->gains;
  EXPECT_DOUBLE_EQ(g.reference_latency_s, 0.02);
  ASSERT_GE(g.by_latency_count, 2);
  EXPECT_DOUBLE_EQ(g.by_latency[static_cast<std::size_t>(g.by_latency_count - 1)].reference_latency_s, 0.12);
}

TEST_F(TunedGains, NeverStopAndApproachSlowlyAtEveryLatency) {
  ASSERT_EQ(rows_->size(), 8u);
  for (const GainComparisonRow& r : *rows_)
    for (std::size_t l = 0; l < 3; ++l) {
      SCOPED_TRACE(r.scenario + " @" + std::to_string(std::lround(r.lookahead_s[l] * 1000)) + " ms");
      const RunSummary& s = r.per_run[l];
      EXPECT_EQ(s.safety_stops, 0);
      EXPECT_LE(s.approach_speed_m_s, 0.021);   // the approach is bounded whatever the gains
      EXPECT_LE(s.first_contact_peak_n, 10.0);  // the touch itself: ≤ 7.5 N but on the ribs (README)
    }
}

TEST_F(TunedGains, MeetEveryTargetAtTwentyMillisecondsAndMostAtSixty) {
  for (const GainComparisonRow& r : *rows_) {
    const RunSummary& s = r.per_run[0];  // 20 ms
    SCOPED_TRACE(r.scenario);
    EXPECT_TRUE(r.meets[0]);
    EXPECT_LE(s.first_contact_peak_n, 1.5 * 5.0);
    EXPECT_LE(s.settling_time_s, 1.5);
    EXPECT_GE(s.within_1n_fraction, 0.9);
  }
  EXPECT_GE(met(1), 6) << "60 ms";
}

TEST_F(TunedGains, HoldTheSoftBellyBehindAHundredAndTwentyMilliseconds) {
  int belly = 0;
  for (const GainComparisonRow& r : *rows_)
    if (r.scenario.find("belly") != std::string::npos && r.scenario.find("N/m") == std::string::npos) {
      ++belly;
      EXPECT_TRUE(r.meets[2]) << r.scenario;
      EXPECT_LE(r.per_run[2].steady_rms_error_n, 0.3) << r.scenario;
    }
  EXPECT_EQ(belly, 2);
}

// What is left at 120 ms on the chest and the stiff variants is the surface under the stroke,
// not the loop: with the operator's hand still (no strokes) the same gains behind the same
// 120 ms meet every target on both phantoms and their 3000 N/m variants.
TEST_F(TunedGains, HoldEverySurfaceBehindAHundredAndTwentyMillisecondsWhenTheHandIsStill) {
  std::vector<Scenario> still = {load_scenario(kData + "/scenarios/tune_belly.yaml"),
                                 load_scenario(kData + "/scenarios/tune_chest.yaml")};
  for (Scenario& s : still) s.world.stroke_start_s = 3600.0;
  RunConditions c;
  c.lookahead_s = {0.12};
  c.stiffness_n_per_m = {0.0, 3000.0};
  c.start_height_m = {0.005};
  c.duration_after_contact_s = 8.0;
  const auto rows = compare_gains({{"tuned", params_->gains}}, still, {1001}, c);
  ASSERT_EQ(rows.size(), 4u);
  for (const GainComparisonRow& r : rows) {
    EXPECT_TRUE(r.meets[0]) << r.scenario;
    EXPECT_LE(r.per_run[0].steady_rms_error_n, 0.3) << r.scenario;
    EXPECT_LE(r.per_run[0].first_contact_peak_n, 7.5) << r.scenario;
  }
}

}  // namespace
}  // namespace hrcscan::experiments
