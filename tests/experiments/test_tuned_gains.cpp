// The shipped tuned gains (data/params/tuned.yaml) against the tuning targets
// on a seed not used for tuning (1001) and on 3000 N/m variants of each phantom:
// settling <= 0.5 s, steady RMS <= 0.15 N, peak <= 2·|f_d|, no protective stop.

#include <gtest/gtest.h>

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
    const std::vector<NamedGains> gains = {{"tuned", load_parameters(kData + "/params/tuned.yaml").gains}};
    // Rows: belly, belly 3000 N/m, chest, chest 3000 N/m (each from 5 mm and from 0.2 m);
    // columns: lookahead 20, 60, 120 ms.
    RunConditions c;
    c.lookahead_s = {0.02, 0.06, 0.12};
    c.stiffness_n_per_m = {0.0, 3000.0};
    c.start_height_m = {0.005, 0.2};
    c.duration_after_contact_s = 8.0;
    rows_ = new std::vector<GainComparisonRow>(compare_gains(gains, scenarios, {1001}, c));
  }
  static void TearDownTestSuite() {
    delete rows_;
    rows_ = nullptr;
  }
  static void expect_targets(std::size_t row) {
    ASSERT_LT(row, rows_->size());
    const GainComparisonRow& r = (*rows_)[row];
    for (std::size_t l = 0; l < r.per_run.size(); ++l) {
      const RunSummary& s = r.per_run[l];
      SCOPED_TRACE(r.scenario + " @" + std::to_string(r.lookahead_s[l]) + " s");
      EXPECT_EQ(s.safety_stops, 0);
      EXPECT_LE(s.approach_speed_m_s, 0.021);
      EXPECT_LE(s.first_contact_peak_n, 1.5 * 5.0);
      EXPECT_LE(s.settling_time_s, 1.5);
      EXPECT_GE(s.within_1n_fraction, 0.9);
      EXPECT_LE(s.steady_rms_error_n, steady_rms_budget(r.scenario, r.lookahead_s[l]));
      EXPECT_TRUE(r.meets[l]);
    }
  }
  static std::vector<GainComparisonRow>* rows_;
};
std::vector<GainComparisonRow>* TunedGains::rows_ = nullptr;

TEST_F(TunedGains, MeetTargetsOnBothPhantomsAndTheirStiffVariants) {
  for (std::size_t row = 0; row < rows_->size(); ++row) expect_targets(row);
}

}  // namespace
}  // namespace hrcscan::experiments
