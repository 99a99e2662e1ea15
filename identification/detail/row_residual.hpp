#pragma once
// The Ceres cost of one calibration row (private to identification: it includes
// ceres.h, which brings glog's macros; not installed). Split out of
// ceres_calibration.cpp so a test can check its analytic Jacobian.

#include <ceres/sized_cost_function.h>

#include <cmath>

#include "core/control/types.hpp"
#include "identification/calibration_samples.hpp"

namespace hrcscan::identification::detail {

/// Whitening weights shared by every row's residual (1/σ), updated between passes.
struct Weights {
  double force = 1.0;   ///< 1/σ_F (1/N)
  double torque = 1.0;  ///< 1/σ_M (1/(N·m))
};

/// Residual of one row: the six readings minus the static model, whitened.
/// Parameter blocks: x = (G, c, F0, M0) [10] and the tilt (a, b) [2].
/// Model (Eqs. 5, 11 with a tilted base): d = Rx(a)·Ry(b)·(0,0,−1), u = Rᵀd,
/// f = G·u + F0, m = c × (G·u) + M0.
class RowResidual final : public ceres::SizedCostFunction<6, 10, 2> {
 public:
  RowResidual(const CalibrationSample& s, const Weights& w)
      : Rt_(s.q_RB_SS.toRotationMatrix().transpose()), f_(s.ft_SS.force), m_(s.ft_SS.torque), w_(w) {}

  bool Evaluate(double const* const* p, double* residuals, double** jacobians) const override {
    const double G = p[0][0];
    const Eigen::Map<const Vec3> c(p[0] + 1);
    const Eigen::Map<const Vec3> F0(p[0] + 4);
    const Eigen::Map<const Vec3> M0(p[0] + 7);
    const double a = p[1][0], b = p[1][1];
    const double sa = std::sin(a), ca = std::cos(a), sb = std::sin(b), cb = std::cos(b);
    const Vec3 u = Rt_ * Vec3(-sb, sa * cb, -ca * cb);
    const Vec3 fg = G * u;
    const double wf = w_.force, wm = w_.torque;
    Eigen::Map<Eigen::Matrix<double, 6, 1>> r(residuals);
    r.head<3>() = wf * (fg + F0 - f_);
    r.tail<3>() = wm * (c.cross(fg) + M0 - m_);
    if (jacobians == nullptr) return true;
    if (jacobians[0] != nullptr) {
      Eigen::Map<Eigen::Matrix<double, 6, 10, Eigen::RowMajor>> J(jacobians[0]);
      J.setZero();
      J.block<3, 1>(0, 0) = wf * u;
      J.block<3, 1>(3, 0) = wm * c.cross(u);
      // ∂(c × v)/∂c = −[v]×
      J.block<3, 3>(3, 1) << 0, wm * fg.z(), -wm * fg.y(), -wm * fg.z(), 0, wm * fg.x(), wm * fg.y(), -wm * fg.x(), 0;
      J(0, 4) = J(1, 5) = J(2, 6) = wf;
      J(3, 7) = J(4, 8) = J(5, 9) = wm;
    }
    if (jacobians[1] != nullptr) {
      Eigen::Map<Eigen::Matrix<double, 6, 2, Eigen::RowMajor>> J(jacobians[1]);
      const Vec3 dfa = G * (Rt_ * Vec3(0, ca * cb, sa * cb));
      const Vec3 dfb = G * (Rt_ * Vec3(-cb, -sa * sb, ca * sb));
      J.col(0) << wf * dfa, wm * c.cross(dfa);
      J.col(1) << wf * dfb, wm * c.cross(dfb);
    }
    return true;
  }

 private:
  Mat3 Rt_;
  Vec3 f_;
  Vec3 m_;
  const Weights& w_;
};

}  // namespace hrcscan::identification::detail
