// The NLopt gain tuner on closed-form costs whose optimum is known.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "identification/gain_tuning.hpp"

namespace hrcscan::identification {
namespace {

/// A smooth bowl in the normalised coordinates with its minimum at `opt`.
GainCost bowl(const ForceGains& opt, const GainBounds& bounds, double peak_per_kp = 0.0) {
  return [=](const ForceGains& g) {
    const auto x = to_unit(g, bounds), o = to_unit(opt, bounds);
    double c = 0.0;
    for (int i = 0; i < 4; ++i) c += (1.0 + i) * (x[i] - o[i]) * (x[i] - o[i]);
    return GainEvaluation{c, peak_per_kp * g.kp};
  };
}

TEST(GainTuning, UnitMappingRoundTrips) {
  const GainBounds b;
  const ForceGains g{0.7, 2.5, 0.12, 150.0};
  const ForceGains back = from_unit(to_unit(g, b), b);
  EXPECT_NEAR(back.kp, g.kp, 1e-12);
  EXPECT_NEAR(back.ki, g.ki, 1e-12);
  EXPECT_NEAR(back.kd, g.kd, 1e-12);
  EXPECT_NEAR(back.damping_ns_per_m, g.damping_ns_per_m, 1e-9);
  // ki and b are logarithmic: the geometric mean of the bounds maps to 0.5.
  const auto x = to_unit(
      ForceGains{0, std::sqrt(b.lo.ki * b.hi.ki), 0, std::sqrt(b.lo.damping_ns_per_m * b.hi.damping_ns_per_m)}, b);
  EXPECT_NEAR(x[1], 0.5, 1e-12);
  EXPECT_NEAR(x[3], 0.5, 1e-12);
}

class GainTuningAlgorithms : public ::testing::TestWithParam<std::pair<GlobalAlgorithm, LocalAlgorithm>> {};

TEST_P(GainTuningAlgorithms, FindsTheMinimumOfABowlWithinTheBudget) {
  GainTuningOptions o;
  o.global = GetParam().first;
  o.local = GetParam().second;
  o.budget = 300;
  const ForceGains opt{0.5, 2.0, 0.05, 80.0};
  int calls = 0;
  const GainCost cost = [&, inner = bowl(opt, o.bounds)](const ForceGains& g) {
    ++calls;
    return inner(g);
  };
  int progress_calls = 0;
  const GainTuningResult r = tune_gains(cost, o, [&](const TuningStep& s) {
    ++progress_calls;
    EXPECT_EQ(s.index, progress_calls);
  });
  EXPECT_TRUE(r.feasible);
  EXPECT_LE(r.evaluations, o.budget);
  EXPECT_EQ(calls, r.evaluations);
  EXPECT_EQ(progress_calls, r.evaluations);
  EXPECT_LT(r.best_value.cost, 1e-4);
  EXPECT_NEAR(r.best.kp, opt.kp, 0.02);
  EXPECT_NEAR(r.best.ki, opt.ki, 0.1);
  EXPECT_NEAR(r.best.kd, opt.kd, 0.005);
  EXPECT_NEAR(r.best.damping_ns_per_m, opt.damping_ns_per_m, 4.0);
  // The best-so-far column never increases.
  for (std::size_t i = 1; i < r.history.size(); ++i) {
    if (!std::isnan(r.history[i - 1].best)) {
      EXPECT_LE(r.history[i].best, r.history[i - 1].best);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(All, GainTuningAlgorithms,
                         ::testing::Values(std::make_pair(GlobalAlgorithm::kCrs2, LocalAlgorithm::kCobyla),
                                           std::make_pair(GlobalAlgorithm::kDirectL, LocalAlgorithm::kBobyqa)));

TEST(GainTuning, PeakConstraintHoldsAtTheConstrainedOptimum) {
  // Unconstrained optimum at kp = 1.0, but peak = 10·kp must stay <= 6: the
  // best feasible point lies on kp = 0.6.
  GainTuningOptions o;
  o.budget = 300;
  o.peak_limit_n = 6.0;
  const GainTuningResult r = tune_gains(bowl(ForceGains{1.0, 2.0, 0.05, 80.0}, o.bounds, 10.0), o);
  EXPECT_TRUE(r.feasible);
  EXPECT_LE(r.best_value.peak_force_n, 6.0 + 1e-6);
  EXPECT_NEAR(r.best.kp, 0.6, 0.02);
}

TEST(GainTuning, ShortfallConstraintHoldsAtTheConstrainedOptimum) {
  // The same bowl, but a computed requirement (e.g. a gain margin) asks kp <= 0.5: the cost
  // reports the shortfall kp - 0.5 and no peak; the best feasible point lies on kp = 0.5.
  GainTuningOptions o;
  o.budget = 300;
  const auto inner = bowl(ForceGains{1.0, 2.0, 0.05, 80.0}, o.bounds);
  const GainCost cost = [&](const ForceGains& g) {
    GainEvaluation e = inner(g);
    e.shortfall = std::max(g.kp - 0.5, 0.0);
    return e;
  };
  const GainTuningResult r = tune_gains(cost, o);
  EXPECT_TRUE(r.feasible);
  EXPECT_LE(r.best.kp, 0.5 + 1e-9);
  EXPECT_NEAR(r.best.kp, 0.5, 0.02);
  for (const TuningStep& s : r.history)
    if (s.value.shortfall > 0.0) {
      EXPECT_GE(s.penalised, kInfeasiblePenalty);  // never the best
    }
}

TEST(GainTuning, SameSeedSameResult) {
  GainTuningOptions o;
  o.budget = 60;
  const auto c = bowl(ForceGains{0.3, 1.0, 0.1, 120.0}, o.bounds);
  const auto a = tune_gains(c, o), b = tune_gains(c, o);
  ASSERT_EQ(a.history.size(), b.history.size());
  for (std::size_t i = 0; i < a.history.size(); ++i) EXPECT_EQ(a.history[i].penalised, b.history[i].penalised);
}

TEST(GainTuning, RejectsBadInput) {
  GainTuningOptions o;
  o.budget = 4;
  EXPECT_THROW(tune_gains(bowl(ForceGains{}, o.bounds), o), std::invalid_argument);
  o.budget = 50;
  o.bounds.lo.ki = 0.0;
  EXPECT_THROW(tune_gains(bowl(ForceGains{}, GainBounds{}), o), std::invalid_argument);
}

TEST(GainTuning, HistoryCsvHasOneRowPerEvaluation) {
  GainTuningOptions o;
  o.budget = 20;
  const auto r = tune_gains(bowl(ForceGains{}, o.bounds), o);
  const std::string csv = tuning_history_csv(r.history);
  EXPECT_EQ(static_cast<long>(std::count(csv.begin(), csv.end(), '\n')), r.evaluations + 1);
  EXPECT_EQ(csv.rfind("index,phase,kp,ki,kd,b,cost,peak_force_n,shortfall,penalised,best\n", 0), 0u);
}

}  // namespace
}  // namespace hrcscan::identification
