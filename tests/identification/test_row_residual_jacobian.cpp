// The analytic Jacobian of the Ceres calibration cost against central
// differences, with and without a base tilt. (Hand-rolled rather than
// ceres::GradientChecker: its ProbeResults hold Eigen heap matrices allocated
// inside libceres, and freeing them here trips ASan where the two sides were
// built with different Eigen allocation settings.)

#include <gtest/gtest.h>

#include <algorithm>

#include "identification/detail/row_residual.hpp"

namespace hrcscan::identification {
namespace {

TEST(RowResidualJacobian, MatchesCentralDifferences) {
  const CalibrationSample sample{Quat(0.3, -0.5, 0.7, 0.2).normalized(),
                                 Wrench{Vec3(0.4, -2.0, 3.1), Vec3(0.02, 0.15, -0.07)}};
  const detail::Weights w{1.0 / 0.05, 1.0 / 0.002};
  const detail::RowResidual cost(sample, w);
  for (const auto& tilt : {Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(0.05, -0.3), Eigen::Vector2d(1.2, 0.7)}) {
    double x[10] = {4.9, 0.004, -0.003, 0.06, 0.8, -0.5, 1.2, 0.03, -0.02, 0.01};
    double t[2] = {tilt[0], tilt[1]};
    double* blocks[2] = {x, t};
    const double* params[2] = {x, t};
    Eigen::Matrix<double, 6, 10, Eigen::RowMajor> J0;
    Eigen::Matrix<double, 6, 2, Eigen::RowMajor> J1;
    double* jac[2] = {J0.data(), J1.data()};
    Eigen::Matrix<double, 6, 1> r;
    ASSERT_TRUE(cost.Evaluate(params, r.data(), jac));
    const int sizes[2] = {10, 2};
    for (int b = 0; b < 2; ++b) {
      for (int i = 0; i < sizes[b]; ++i) {
        const double h = 1e-6 * std::max(1.0, std::abs(blocks[b][i]));
        const double keep = blocks[b][i];
        Eigen::Matrix<double, 6, 1> rp, rm;
        blocks[b][i] = keep + h;
        cost.Evaluate(params, rp.data(), nullptr);
        blocks[b][i] = keep - h;
        cost.Evaluate(params, rm.data(), nullptr);
        blocks[b][i] = keep;
        const Eigen::Matrix<double, 6, 1> numeric = (rp - rm) / (2.0 * h);
        const Eigen::Matrix<double, 6, 1> analytic =
            b == 0 ? Eigen::Matrix<double, 6, 1>(J0.col(i)) : Eigen::Matrix<double, 6, 1>(J1.col(i));
        EXPECT_LT((numeric - analytic).norm(), 1e-6 * std::max(1.0, analytic.norm()))
            << "block " << b << " column " << i << " tilt " << tilt.transpose();
      }
    }
  }
}

}  // namespace
}  // namespace hrcscan::identification
