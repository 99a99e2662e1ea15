// The shipped tuned gains (data/params/tuned.yaml: a latency schedule, one set tuned at each
// of 20, 40, 60, 120, 200 and 400 ms, every set with b scheduled on the stiffness measured at
// the touch and a computed gain margin >= 2) behind the robot's timing, on a seed not used for
// tuning (1001): what they are validated for, the margin recomputed here from the file (not
// read from its header), and what they hold in simulation — no stop anywhere, the soft belly's
// targets up to 120 ms, every surface's with the operator's hand still up to 200 ms, and the
// undamped spring's. The stroked chest and the 3000 N/m variants miss theirs beyond 20 ms
// (README, "Robust tuning"): the price of the margin, pinned here so a change that moves it
// is seen.

#include <gtest/gtest.h>

#include <cmath>

#include "core/config/parameters_file.hpp"
#include "core/control/force_loop_margin.hpp"
#include "core/control/latency_schedule.hpp"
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
    // columns: lookahead 20, 120 and 200 ms.
    RunConditions c;
    c.lookahead_s = {0.02, 0.12, 0.2};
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
  /// Hand-still copies (no strokes) of `names`, run at `lookahead_s` × `stiffness` from 5 mm.
  static std::vector<GainComparisonRow> still(const std::vector<std::string>& names,
                                              const std::vector<double>& lookahead_s,
                                              const std::vector<double>& stiffness) {
    std::vector<Scenario> s;
    for (const auto& n : names) {
      s.push_back(load_scenario(kData + "/scenarios/" + n + ".yaml"));
      s.back().world.stroke_start_s = 3600.0;
    }
    RunConditions c;
    c.lookahead_s = lookahead_s;
    c.stiffness_n_per_m = stiffness;
    c.start_height_m = {0.005};
    c.duration_after_contact_s = 8.0;
    return compare_gains({{"tuned", params_->gains}}, s, {1001}, c);
  }
  static std::vector<GainComparisonRow>* rows_;
  static Parameters* params_;
};
std::vector<GainComparisonRow>* TunedGains::rows_ = nullptr;
Parameters* TunedGains::params_ = nullptr;

TEST_F(TunedGains, AreAScheduleOnLatencyAndStiffnessValidatedFromTwentyToTwoHundredMilliseconds) {
  const GainValidation& v = params_->gains_validated;
  ASSERT_TRUE(v.latency_s.has_value());
  EXPECT_DOUBLE_EQ(v.latency_s->min, 0.02);
  EXPECT_DOUBLE_EQ(v.latency_s->max, 0.2);
  ASSERT_TRUE(v.stiffness_n_per_m.has_value());
  EXPECT_LE(v.stiffness_n_per_m->min, 300.0);
  EXPECT_GE(v.stiffness_n_per_m->max, 5000.0);
  EXPECT_EQ(v.command_channel, "tt");
  const ForceGains& g = params_->gains;
  EXPECT_DOUBLE_EQ(g.reference_latency_s, 0.02);
  ASSERT_EQ(g.by_latency_count, 5);
  EXPECT_DOUBLE_EQ(g.by_latency[4].reference_latency_s, 0.4);
  // Issue 22: every set's b follows the stiffness measured at the touch.
  EXPECT_GT(g.reference_stiffness_n_per_m, 0.0);
  for (int i = 0; i < g.by_latency_count; ++i)
    EXPECT_GT(g.by_latency[static_cast<std::size_t>(i)].reference_stiffness_n_per_m, 0.0) << i;
}

// Computed, not simulated: each set at its own latency, and the schedule at latencies between
// the sets (where the set above runs sped up), keeps a gain margin of at least 2 over the
// validated stiffness range on undamped contact and on the phantoms' 40 N·s/m.
TEST_F(TunedGains, KeepAComputedGainMarginOfTwoAtEveryValidatedLatency) {
  const Scenario belly = load_scenario(kData + "/scenarios/tune_belly.yaml");
  const double dampings[] = {0.0, 40.0};
  for (const double latency : {0.02, 0.03, 0.04, 0.06, 0.09, 0.12, 0.16, 0.2}) {
    const WorstMargin w =
        worst_force_loop_margin(params_->gains, belly.controller, latency, belly.world.timing.ft_period_s,
                                *params_->gains_validated.stiffness_n_per_m, dampings, 0.0);
    SCOPED_TRACE(std::to_string(std::lround(latency * 1000)) + " ms");
    EXPECT_TRUE(w.margins.stable);
    // At a set's own latency the tune's constraint (>= 2); between sets the one above runs
    // sped up, which keeps most of its margin.
    const bool at_a_set = latency == 0.02 || latency == 0.04 || latency == 0.06 || latency == 0.12 || latency == 0.2;
    EXPECT_GE(w.margins.gain_margin, at_a_set ? 1.99 : 1.5) << w.stiffness_n_per_m << " N/m";
  }
}

TEST_F(TunedGains, NeverStopAndApproachSlowlyAtEveryLatency) {
  ASSERT_EQ(rows_->size(), 8u);
  for (const GainComparisonRow& r : *rows_)
    for (std::size_t l = 0; l < 3; ++l) {
      SCOPED_TRACE(r.scenario + " @" + std::to_string(std::lround(r.lookahead_s[l] * 1000)) + " ms");
      const RunSummary& s = r.per_run[l];
      EXPECT_EQ(s.safety_stops, 0);
      EXPECT_LE(s.approach_speed_m_s, 0.021);  // the approach is bounded whatever the gains
      // The touch itself ≤ 7.5 N at 20 ms; later, within 3 s of it, the stroked chest's ribs.
      EXPECT_LE(s.first_contact_peak_n, l == 0 ? 7.5 : 15.0);
    }
}

// The soft belly under the stroke: every target at 20 ms, and at 120 ms from 5 mm (from 0.2 m
// its steady RMS is 0.31 N there, against the 0.3 N budget).
TEST_F(TunedGains, HoldTheSoftBellyUpToAHundredAndTwentyMilliseconds) {
  int belly = 0;
  for (const GainComparisonRow& r : *rows_)
    if (r.scenario.find("belly") != std::string::npos && r.scenario.find("N/m") == std::string::npos) {
      ++belly;
      EXPECT_TRUE(r.meets[0]) << r.scenario << " @20 ms";
      if (r.scenario.find("h 0.005 m") != std::string::npos) {
        EXPECT_TRUE(r.meets[1]) << r.scenario << " @120 ms";
      }
      EXPECT_LE(r.per_run[1].steady_rms_error_n, 0.35) << r.scenario;
    }
  EXPECT_EQ(belly, 2);
}

// What the stroke leaves is the surface's disturbance, not the loop: with the operator's hand
// still the same gains meet every target on both phantoms and their 3000 N/m variants at 20,
// 120 and 200 ms.
TEST_F(TunedGains, HoldEverySurfaceUpToTwoHundredMillisecondsWhenTheHandIsStill) {
  const auto rows = still({"tune_belly", "tune_chest"}, {0.02, 0.12, 0.2}, {0.0, 3000.0});
  ASSERT_EQ(rows.size(), 4u);
  for (const GainComparisonRow& r : rows)
    for (std::size_t l = 0; l < 3; ++l) {
      SCOPED_TRACE(r.scenario + " @" + std::to_string(std::lround(r.lookahead_s[l] * 1000)) + " ms");
      const RunSummary& m = r.per_run[l];
      EXPECT_TRUE(r.meets[l]) << "settling " << m.settling_time_s << " s, within 1 N " << m.within_1n_fraction
                              << ", peak " << m.first_contact_peak_n << " N, RMS " << m.steady_rms_error_n
                              << " N";  // the budget: 0.15 N belly, 0.3 N chest, doubled beyond 40 ms
      EXPECT_LE(r.per_run[l].steady_rms_error_n, steady_rms_budget(r.scenario, r.lookahead_s[l]));
      EXPECT_LE(r.per_run[l].first_contact_peak_n, 7.5);
    }
}

// The undamped spring (nothing but the controller damps the contact), hand still, 300 and
// 5000 N/m: no stop, the deploy targets' RMS <= 0.6 N and ±1 N >= 90 % (measured 0.09-0.28 N).
TEST_F(TunedGains, HoldAnUndampedSpringAtEveryValidatedLatency) {
  const auto rows = still({"tune_spring"}, {0.02, 0.11, 0.2}, {300.0, 0.0});
  ASSERT_EQ(rows.size(), 2u);
  for (const GainComparisonRow& r : rows)
    for (std::size_t l = 0; l < 3; ++l) {
      SCOPED_TRACE(r.scenario + " @" + std::to_string(std::lround(r.lookahead_s[l] * 1000)) + " ms");
      const RunSummary& s = r.per_run[l];
      EXPECT_EQ(s.safety_stops, 0);
      EXPECT_LE(s.steady_rms_error_n, 0.6);
      EXPECT_GE(s.within_1n_fraction, 0.9);
      EXPECT_LE(s.first_contact_peak_n, 7.5);
    }
}

}  // namespace
}  // namespace hrcscan::experiments
