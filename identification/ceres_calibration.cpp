#include "identification/ceres_calibration.hpp"

#include <ceres/ceres.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <vector>

#include "identification/detail/row_residual.hpp"
#include "identification/least_squares_calibration.hpp"
#include "identification/load_model.hpp"

namespace hrcscan::identification {
namespace {

using detail::RowResidual;
using detail::Weights;

/// The parameter blocks: x = (G, c, F0, M0) and the tilt.
struct Blocks {
  double x[10];
  double tilt[2];

  explicit Blocks(const LoadParameters& L)
      : x{L.gravity_n,         L.com_SS.x(),        L.com_SS.y(),         L.com_SS.z(),         L.force_bias_SS.x(),
          L.force_bias_SS.y(), L.force_bias_SS.z(), L.torque_bias_SS.x(), L.torque_bias_SS.y(), L.torque_bias_SS.z()},
        tilt{L.base_tilt_rad.x(), L.base_tilt_rad.y()} {}

  LoadParameters load() const {
    LoadParameters L;
    L.gravity_n = x[0];
    L.com_SS = Vec3(x[1], x[2], x[3]);
    L.force_bias_SS = Vec3(x[4], x[5], x[6]);
    L.torque_bias_SS = Vec3(x[7], x[8], x[9]);
    L.base_tilt_rad = Eigen::Vector2d(tilt[0], tilt[1]);
    return L;
  }
};

}  // namespace

CalibrationResult calibrate_ceres(const CalibrationSamples& samples, const CeresCalibrationOptions& options) {
  ObservabilityOptions obs = options.observability;
  obs.tilt = options.estimate_tilt;
  check_calibration_observability(samples, obs);

  const CalibrationResult initial = calibrate_least_squares(samples, options.observability);
  Blocks x(initial.load);
  double sigma_f = initial.sigma_force_n;
  double sigma_m = initial.sigma_torque_nm;

  CalibrationResult result;
  result.method = "ceres";
  result.tilt_estimated = options.estimate_tilt;
  result.samples = samples.samples.size();

  ceres::CauchyLoss loss(options.loss_scale);
  Weights weights;
  ceres::Problem::Options po;
  po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  po.disable_all_safety_checks = true;
  ceres::Problem problem(po);
  std::vector<const RowResidual*> rows;
  rows.reserve(samples.samples.size());
  for (const auto& s : samples.samples) {
    auto* row = new RowResidual(s, weights);  // owned by the problem
    rows.push_back(row);
    problem.AddResidualBlock(row, &loss, x.x, x.tilt);
  }
  if (!options.estimate_tilt) problem.SetParameterBlockConstant(x.tilt);

  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
  so.max_num_iterations = options.max_iterations;
  so.function_tolerance = 1e-12;
  so.parameter_tolerance = 1e-12;
  so.gradient_tolerance = 1e-14;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  so.num_threads = options.threads;
  for (int pass = 0; pass < std::max(options.passes, 1); ++pass) {
    if (pass > 0) {  // re-measure the noise on the previous estimate's residuals
      CalibrationResult stats;
      fill_residual_statistics(samples, x.load(), stats);
      sigma_f = stats.sigma_force_n;
      sigma_m = stats.sigma_torque_nm;
    }
    weights.force = 1.0 / std::max(sigma_f, options.min_sigma_force_n);
    weights.torque = 1.0 / std::max(sigma_m, options.min_sigma_torque_nm);
    ceres::Solver::Summary summary;
    ceres::Solve(so, &problem, &summary);
    if (!summary.IsSolutionUsable())
      throw std::runtime_error(samples.name + ": Ceres calibration failed: " + summary.message);
    result.iterations += static_cast<int>(summary.iterations.size()) - 1;
  }

  result.load = x.load();
  if (!options.estimate_tilt) result.load.base_tilt_rad.setZero();
  fill_residual_statistics(samples, result.load, result);

  // Rows the loss kept: whitened squared norm below the χ² threshold.
  double sf = 0.0;
  double sm = 0.0;
  for (const auto& s : samples.samples) {
    const Wrench model = static_reading_SS(result.load, s.q_RB_SS);
    const double chi2 = (weights.force * (s.ft_SS.force - model.force)).squaredNorm() +
                        (weights.torque * (s.ft_SS.torque - model.torque)).squaredNorm();
    if (chi2 <= options.outlier_chi2) {
      ++result.inliers;
      sf += (s.ft_SS.force - model.force).squaredNorm();
      sm += (s.ft_SS.torque - model.torque).squaredNorm();
    }
  }
  const double n_in = 3.0 * static_cast<double>(std::max<std::size_t>(result.inliers, 1));
  result.inlier_rms_force_n = std::sqrt(sf / n_in);
  result.inlier_rms_torque_nm = std::sqrt(sm / n_in);

  if (options.compute_covariance) {
    // Covariance at the optimum, (JᵀWJ)⁻¹ with the loss's row weights W = ρ'(s)
    // (the Gauss–Newton covariance of the robust problem; the residuals are
    // whitened, so it is in the parameters' units). Accumulated from the same
    // analytic Jacobians the solver used: ceres::Covariance on 10,000 rows took
    // longer than the whole solve.
    const int n = options.estimate_tilt ? 12 : 10;
    Eigen::Matrix<double, 12, 12> H = Eigen::Matrix<double, 12, 12>::Zero();
    Eigen::Matrix<double, 6, 10, Eigen::RowMajor> J0;
    Eigen::Matrix<double, 6, 2, Eigen::RowMajor> J1;
    Eigen::Matrix<double, 6, 12> J;
    Eigen::Matrix<double, 6, 1> r;
    const double* params[2] = {x.x, x.tilt};
    double* jac[2] = {J0.data(), J1.data()};
    for (const RowResidual* row : rows) {
      row->Evaluate(params, r.data(), jac);
      double rho[3];
      loss.Evaluate(r.squaredNorm(), rho);
      J << J0, J1;
      H.noalias() += rho[1] * J.transpose() * J;
    }
    const Eigen::MatrixXd Hn = H.topLeftCorner(n, n);
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(Hn);
    if (ldlt.info() == Eigen::Success && ldlt.isPositive() && ldlt.vectorD().minCoeff() > 0.0) {
      const Eigen::MatrixXd C = ldlt.solve(Eigen::MatrixXd::Identity(n, n));
      auto sd = [&](int i) { return std::sqrt(std::max(C(i, i), 0.0)); };
      result.std.gravity_n = sd(0);
      result.std.com_SS = Vec3(sd(1), sd(2), sd(3));
      result.std.force_bias_SS = Vec3(sd(4), sd(5), sd(6));
      result.std.torque_bias_SS = Vec3(sd(7), sd(8), sd(9));
      if (options.estimate_tilt) result.std.base_tilt_rad = Eigen::Vector2d(sd(10), sd(11));
      result.has_std = true;
    }
  }
  return result;
}

}  // namespace hrcscan::identification
