// Load and bias calibration on synthetic data with a known truth (σ_F = 0.05 N,
// σ_M = 0.002 N·m, 5 % outlier rows): the paper's least squares (Eqs. 5–16) and
// the robust Ceres fit.

#include <gtest/gtest.h>

#include <cstdio>

#include "identification/ceres_calibration.hpp"
#include "identification/least_squares_calibration.hpp"
#include "identification/load_model.hpp"
#include "identification/synthetic_data.hpp"
#include "identification_fixtures.hpp"

namespace hrcscan::identification {
namespace {

using testing::load_errors;
using testing::within_targets;

CalibrationSynthesis clean(std::uint64_t seed, std::size_t n = 200) {
  CalibrationSynthesis o;
  o.samples = n;
  o.outlier_fraction = 0.0;
  o.seed = seed;
  return o;
}

TEST(LeastSquaresCalibration, RecoversNoiseFreeTruthTo1e9) {
  auto o = clean(3, 30);
  o.sigma_force_n = o.sigma_torque_nm = 0.0;
  const auto syn = synthesize_calibration(o);
  const auto r = calibrate_least_squares(syn.samples);
  const auto e = load_errors(r.load, o.truth);
  EXPECT_LT(e.gravity_rel * o.truth.gravity_n, 1e-9);
  EXPECT_LT(e.com_m, 1e-9);
  EXPECT_LT(e.force_bias_n, 1e-9);
  EXPECT_LT(e.torque_bias_nm, 1e-9);
  EXPECT_LT(r.rms_force_n, 1e-9);
  EXPECT_EQ(r.method, "ls");
}

TEST(LeastSquaresCalibration, ThreeOrientationsAreEnoughWithoutNoise) {
  // The paper's minimum, N = 3 (Eq. 7): three poses tilted about different axes.
  LoadParameters truth = example_load();
  CalibrationSamples s{"three", {}};
  for (const Quat& q : {Quat(Eigen::AngleAxisd(3.0, Vec3::UnitX())), Quat(Eigen::AngleAxisd(2.0, Vec3::UnitY())),
                        Quat(Eigen::AngleAxisd(1.0, Vec3(1, 1, 0).normalized()))})
    s.samples.push_back({q, static_reading_SS(truth, q)});
  const auto e = load_errors(calibrate_least_squares(s).load, truth);
  EXPECT_LT(e.com_m, 1e-9);
  EXPECT_LT(e.torque_bias_nm, 1e-9);
  EXPECT_LT(e.force_bias_n, 1e-9);
}

TEST(LeastSquaresCalibration, MeetsTargetsOnNoisyCleanData) {
  const auto o = clean(11);
  const auto r = calibrate_least_squares(synthesize_calibration(o).samples);
  const auto e = load_errors(r.load, o.truth);
  EXPECT_TRUE(within_targets(e)) << e.gravity_rel << " " << e.com_m << " " << e.force_bias_n << " " << e.torque_bias_nm;
  // Residuals at the noise level.
  EXPECT_NEAR(r.rms_force_n, 0.05, 0.01);
  EXPECT_NEAR(r.rms_torque_nm, 0.002, 0.0005);
}

TEST(CeresCalibration, RecoversNoiseFreeTruthIncludingTilt) {
  auto o = clean(5, 40);
  o.sigma_force_n = o.sigma_torque_nm = 0.0;
  o.truth.base_tilt_rad = Eigen::Vector2d(0.02, -0.015);
  const auto syn = synthesize_calibration(o);
  CeresCalibrationOptions opt;
  opt.estimate_tilt = true;
  const auto r = calibrate_ceres(syn.samples, opt);
  const auto e = load_errors(r.load, o.truth);
  EXPECT_LT(e.gravity_rel, 1e-9);
  EXPECT_LT(e.com_m, 1e-9);
  EXPECT_LT(e.force_bias_n, 1e-8);
  EXPECT_LT(e.torque_bias_nm, 1e-9);
  EXPECT_LT((r.load.base_tilt_rad - o.truth.base_tilt_rad).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_TRUE(r.tilt_estimated);
}

TEST(CeresCalibration, AgreesWithLeastSquaresOnCleanData) {
  {  // noise-free: both are exact
    auto o = clean(7, 50);
    o.sigma_force_n = o.sigma_torque_nm = 0.0;
    const auto s = synthesize_calibration(o).samples;
    const auto e = load_errors(calibrate_ceres(s).load, calibrate_least_squares(s).load);
    EXPECT_LT(e.gravity_rel, 1e-9);
    EXPECT_LT(e.com_m, 1e-9);
    EXPECT_LT(e.force_bias_n, 1e-8);
    EXPECT_LT(e.torque_bias_nm, 1e-9);
  }
  {  // Gaussian noise, no outliers: the two estimates differ far less than the targets
    const auto o = clean(8, 300);
    const auto s = synthesize_calibration(o).samples;
    const auto c = calibrate_ceres(s);
    const auto e = load_errors(c.load, calibrate_least_squares(s).load);
    EXPECT_LT(e.gravity_rel, 0.001);
    EXPECT_LT(e.com_m, 2e-4);
    EXPECT_LT(e.force_bias_n, 0.01);
    EXPECT_LT(e.torque_bias_nm, 5e-4);
    EXPECT_GE(c.inliers, s.samples.size() * 99 / 100);
  }
}

TEST(CeresCalibration, BeatsLeastSquaresOnOutliers) {
  CalibrationSynthesis o;  // 200 rows, σ_F = 0.05 N, σ_M = 0.002 N·m, 5 % outliers
  o.seed = 21;
  const auto syn = synthesize_calibration(o);
  const auto ls = calibrate_least_squares(syn.samples);
  const auto cs = calibrate_ceres(syn.samples);
  const auto el = load_errors(ls.load, o.truth);
  const auto ec = load_errors(cs.load, o.truth);
  std::size_t outliers = 0;
  for (bool b : syn.outlier) outliers += b;
  std::printf("outlier set: %zu rows, %zu outliers\n", syn.samples.samples.size(), outliers);
  std::printf("%-22s %12s %12s %10s\n", "error", "ls", "ceres", "target");
  std::printf("%-22s %12.5f %12.5f %10.4f\n", "G (relative)", el.gravity_rel, ec.gravity_rel, 0.005);
  std::printf("%-22s %12.6f %12.6f %10.4f\n", "CoG (m)", el.com_m, ec.com_m, 0.001);
  std::printf("%-22s %12.5f %12.5f %10.4f\n", "force bias (N)", el.force_bias_n, ec.force_bias_n, 0.03);
  std::printf("%-22s %12.6f %12.6f %10.4f\n", "torque bias (N·m)", el.torque_bias_nm, ec.torque_bias_nm, 0.003);
  EXPECT_TRUE(within_targets(ec));
  EXPECT_LT(ec.gravity_rel, el.gravity_rel);
  EXPECT_LT(ec.com_m, el.com_m);
  EXPECT_LT(ec.force_bias_n, el.force_bias_n);
  EXPECT_LT(ec.torque_bias_nm, el.torque_bias_nm);
  // The loss set the outliers aside, and the noise scale was measured, not assumed.
  EXPECT_NEAR(static_cast<double>(cs.samples - cs.inliers), static_cast<double>(outliers), 3.0);
  EXPECT_NEAR(cs.sigma_force_n, 0.05, 0.01);
  EXPECT_NEAR(cs.sigma_torque_nm, 0.002, 0.0005);
  EXPECT_NEAR(cs.inlier_rms_force_n, 0.05, 0.01);
  EXPECT_NEAR(cs.inlier_rms_torque_nm, 0.002, 0.0005);
  EXPECT_GT(cs.rms_force_n, 3.0 * cs.inlier_rms_force_n);  // the outliers are in the all-rows RMS
}

TEST(CeresCalibration, MeetsTargetsOnOutlierSetsAcrossSeeds) {
  for (std::uint64_t seed = 100; seed < 105; ++seed) {
    CalibrationSynthesis o;
    o.seed = seed;
    const auto e = load_errors(calibrate_ceres(synthesize_calibration(o).samples).load, o.truth);
    EXPECT_TRUE(within_targets(e)) << "seed " << seed << ": " << e.gravity_rel << " " << e.com_m << " "
                                   << e.force_bias_n << " " << e.torque_bias_nm;
  }
}

TEST(CeresCalibration, StandardDeviationsMatchTheScatterOverSeeds) {
  // The reported σ of each parameter against the spread of the estimates over
  // independent data sets: their ratio must be near 1 (within sampling error of 30 sets).
  constexpr int kSets = 30;
  Eigen::Matrix<double, 10, kSets> est;
  Eigen::Matrix<double, 10, 1> sigma = Eigen::Matrix<double, 10, 1>::Zero();
  for (int k = 0; k < kSets; ++k) {
    CalibrationSynthesis o;
    o.samples = 100;
    o.seed = 1000 + static_cast<std::uint64_t>(k);
    const auto r = calibrate_ceres(synthesize_calibration(o).samples);
    ASSERT_TRUE(r.has_std);
    est.col(k) << r.load.gravity_n, r.load.com_SS, r.load.force_bias_SS, r.load.torque_bias_SS;
    Eigen::Matrix<double, 10, 1> s;
    s << r.std.gravity_n, r.std.com_SS, r.std.force_bias_SS, r.std.torque_bias_SS;
    sigma += s / kSets;
  }
  const Eigen::Matrix<double, 10, 1> mean = est.rowwise().mean();
  for (int i = 0; i < 10; ++i) {
    const double spread = std::sqrt((est.row(i).array() - mean[i]).square().sum() / (kSets - 1));
    EXPECT_GT(sigma[i] / spread, 0.6) << "parameter " << i;
    EXPECT_LT(sigma[i] / spread, 1.6) << "parameter " << i;
  }
}

TEST(CeresCalibration, EstimatesATiltedBaseOnNoisyData) {
  CalibrationSynthesis o;
  o.seed = 31;
  o.samples = 300;
  o.truth.base_tilt_rad = Eigen::Vector2d(0.01, -0.02);
  const auto syn = synthesize_calibration(o);
  CeresCalibrationOptions opt;
  opt.estimate_tilt = true;
  const auto r = calibrate_ceres(syn.samples, opt);
  EXPECT_TRUE(within_targets(load_errors(r.load, o.truth)));
  const Eigen::Vector2d err = r.load.base_tilt_rad - o.truth.base_tilt_rad;
  EXPECT_LT(err.cwiseAbs().maxCoeff(), 2e-3);
  EXPECT_LT(err.cwiseAbs().maxCoeff(), 5.0 * r.std.base_tilt_rad.maxCoeff());
  // Ignoring the tilt leaves a gravity model error the residuals show.
  const auto level = calibrate_ceres(syn.samples);
  EXPECT_GT(level.rms_force_n, r.rms_force_n);
}

}  // namespace
}  // namespace hrcscan::identification
