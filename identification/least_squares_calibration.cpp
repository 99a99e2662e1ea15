#include "identification/least_squares_calibration.hpp"

#include <Eigen/Cholesky>

namespace hrcscan::identification {

CalibrationResult calibrate_least_squares(const CalibrationSamples& samples, const ObservabilityOptions& options) {
  ObservabilityOptions level = options;
  level.tilt = false;
  check_calibration_observability(samples, level);

  // Eqs. (7)–(10): m = F·p with p = (x, y, z, k1, k2, k3); p = (FᵀF)⁻¹Fᵀm.
  // Eqs. (12)–(15): f = R·a with a = (0, 0, −G, Fx0, Fy0, Fz0); only G and F0 are
  // free, so the regressor keeps the third column of R_RB_SSᵀ (negated) and I.
  // Both are accumulated as normal equations, three rows per sample.
  Eigen::Matrix<double, 6, 6> FtF = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 1> Ftm = Eigen::Matrix<double, 6, 1>::Zero();
  Eigen::Matrix4d RtR = Eigen::Matrix4d::Zero();
  Eigen::Vector4d Rtf = Eigen::Vector4d::Zero();
  for (const auto& s : samples.samples) {
    const Vec3& f = s.ft_SS.force;
    Eigen::Matrix<double, 3, 6> Fi;   // Eq. (5)
    Fi << 0, f.z(), -f.y(), 1, 0, 0,  //
        -f.z(), 0, f.x(), 0, 1, 0,    //
        f.y(), -f.x(), 0, 0, 0, 1;
    FtF.noalias() += Fi.transpose() * Fi;
    Ftm.noalias() += Fi.transpose() * s.ft_SS.torque;

    const Mat3 Rt = s.q_RB_SS.toRotationMatrix().transpose();
    Eigen::Matrix<double, 3, 4> Ri;  // Eq. (11): f = Rᵀ(0, 0, −G) + F0
    Ri << -Rt.col(2), Mat3::Identity();
    RtR.noalias() += Ri.transpose() * Ri;
    Rtf.noalias() += Ri.transpose() * f;
  }
  const Eigen::Matrix<double, 6, 1> p = FtF.ldlt().solve(Ftm);  // Eq. (10)
  const Eigen::Vector4d a = RtR.ldlt().solve(Rtf);              // Eq. (15)

  CalibrationResult result;
  result.method = "ls";
  LoadParameters& L = result.load;
  L.com_SS = p.head<3>();
  L.gravity_n = a[0];
  L.force_bias_SS = a.tail<3>();
  const double x = p[0], y = p[1], z = p[2];
  const Vec3& F0 = L.force_bias_SS;
  // Eq. (16): M0 from k and the force bias.
  L.torque_bias_SS = Vec3(p[3] - F0.y() * z + F0.z() * y,  //
                          p[4] - F0.z() * x + F0.x() * z,  //
                          p[5] - F0.x() * y + F0.y() * x);
  result.samples = samples.samples.size();
  result.inliers = result.samples;
  fill_residual_statistics(samples, L, result);
  return result;
}

}  // namespace hrcscan::identification
