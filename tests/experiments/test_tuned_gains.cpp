// The shipped tuned gains (data/params/tuned.yaml) behind the robot's timing, on a
// seed not used for tuning (1001), both phantoms and their 3000 N/m variants, from
// 5 mm and from 0.2 m above the skin: at the 20 ms lookahead they are validated for
// they meet the deploy targets but the belly's steady RMS (≤ 0.2 N instead of 0.15 N);
// at 120 ms they do not hold — the limit the README's robust-tuning section explains,
// pinned here so a change that moves it is seen.

#include <gtest/gtest.h>

#include <cmath>

#include "core/config/parameters_file.hpp"
#include "experiments/gain_comparison.hpp"

namespace hrcscan::experiments {
namespace {

const std::string kData = HRCSCAN_DATA_DIR;

class TunedGains : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    std::vector<Scenario> scenarios = {load_scenario(kData + "/scenarios/tune_belly.yaml"),
                                       load_scenario(kData + "/scenarios/tune_chest.yaml")};
    const Parameters p = load_parameters(kData + "/params/tuned.yaml");
    const std::vector<NamedGains> gains = {{"tuned", p.gains}};
    validated_ = p.gains_validated;
    // Rows: belly, belly 3000 N/m, chest, chest 3000 N/m (each from 5 mm and from 0.2 m);
    // columns: lookahead 20 and 120 ms.
    RunConditions c;
    c.lookahead_s = {0.02, 0.12};
    c.stiffness_n_per_m = {0.0, 3000.0};
    c.start_height_m = {0.005, 0.2};
    c.duration_after_contact_s = 8.0;
    rows_ = new std::vector<GainComparisonRow>(compare_gains(gains, scenarios, {1001}, c));
  }
  static void TearDownTestSuite() {
    delete rows_;
    rows_ = nullptr;
  }
  static std::vector<GainComparisonRow>* rows_;
  static GainValidation validated_;
};
std::vector<GainComparisonRow>* TunedGains::rows_ = nullptr;
GainValidation TunedGains::validated_;

TEST_F(TunedGains, StateTheLatencyTheyAreValidatedFor) {
  ASSERT_TRUE(validated_.latency_s.has_value());
  EXPECT_DOUBLE_EQ(validated_.latency_s->min, 0.02);
  EXPECT_DOUBLE_EQ(validated_.latency_s->max, 0.02);
}

TEST_F(TunedGains, MeetTheTargetsAtTheirLatencyOnBothPhantomsAndTheirStiffVariants) {
  ASSERT_EQ(rows_->size(), 8u);
  for (const GainComparisonRow& r : *rows_) {
    const RunSummary& s = r.per_run[0];  // 20 ms
    SCOPED_TRACE(r.scenario);
    EXPECT_EQ(s.safety_stops, 0);
    EXPECT_LE(s.approach_speed_m_s, 0.021);
    EXPECT_LE(s.first_contact_peak_n, 1.5 * 5.0);
    EXPECT_LE(s.settling_time_s, 1.5);
    EXPECT_GE(s.within_1n_fraction, 0.9);
    EXPECT_LE(s.steady_rms_error_n, 0.2);
  }
}

TEST_F(TunedGains, DoNotHoldBehindAHundredAndTwentyMilliseconds) {
  int failing = 0;
  for (const GainComparisonRow& r : *rows_) {
    const RunSummary& s = r.per_run[1];  // 120 ms
    EXPECT_LE(s.approach_speed_m_s, 0.021) << r.scenario;  // the approach is bounded whatever the gains
    if (s.safety_stops > 0 || std::isnan(s.settling_time_s) || s.settling_time_s > 1.5) ++failing;
  }
  EXPECT_GE(failing, 4) << "the gains now hold at 120 ms on most runs: revalidate and widen tuned.yaml's range";
}

}  // namespace
}  // namespace hrcscan::experiments
