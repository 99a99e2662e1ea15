#include "identification/synthetic_data.hpp"

#include <cmath>
#include <random>

#include "identification/load_model.hpp"

namespace hrcscan::identification {
namespace {

Quat random_rotation(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Quat q(n(rng), n(rng), n(rng), n(rng));  // isotropic in R⁴ → uniform on SO(3)
  q.normalize();
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  return q;
}

Vec3 random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Vec3 v(n(rng), n(rng), n(rng));
  return v.normalized();
}

Vec3 noise(std::mt19937_64& rng, double sigma) {
  std::normal_distribution<double> n(0.0, sigma);
  return Vec3(n(rng), n(rng), n(rng));
}

}  // namespace

LoadParameters example_load() {
  LoadParameters L;
  L.gravity_n = 4.9;
  L.com_SS = Vec3(0.004, -0.003, 0.06);
  L.force_bias_SS = Vec3(0.8, -0.5, 1.2);
  L.torque_bias_SS = Vec3(0.03, -0.02, 0.01);
  return L;
}

SyntheticCalibration synthesize_calibration(const CalibrationSynthesis& o) {
  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  SyntheticCalibration out;
  out.samples.name = "synthetic-calibration(seed=" + std::to_string(o.seed) + ")";
  out.samples.samples.reserve(o.samples);
  const double cos_max = std::cos(o.max_angle_from_down_rad);
  for (std::size_t i = 0; i < o.samples; ++i) {
    Quat q = random_rotation(rng);
    while (o.max_angle_from_down_rad < std::numbers::pi && -(q * Vec3::UnitZ()).z() < cos_max) q = random_rotation(rng);
    CalibrationSample s{q, static_reading_SS(o.truth, q)};
    s.ft_SS.force += noise(rng, o.sigma_force_n);
    s.ft_SS.torque += noise(rng, o.sigma_torque_nm);
    const bool bad = unit(rng) < o.outlier_fraction;
    if (bad) {
      const Vec3 f =
          random_unit(rng) * (o.outlier_force_min_n + (o.outlier_force_max_n - o.outlier_force_min_n) * unit(rng));
      const Vec3 lever = random_unit(rng) * (o.outlier_lever_m * unit(rng));
      s.ft_SS.force += f;
      s.ft_SS.torque += lever.cross(f);
    }
    out.samples.samples.push_back(s);
    out.outlier.push_back(bad);
  }
  return out;
}

SyntheticFriction synthesize_friction(const FrictionSynthesis& o) {
  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  SyntheticFriction out;
  out.samples.name = "synthetic-friction(seed=" + std::to_string(o.seed) + ")";
  out.samples.samples.reserve(o.samples);
  const Vec3 tip(0, 0, o.tip_offset_m);
  for (std::size_t i = 0; i < o.samples; ++i) {
    // Surface normal n within max_surface_tilt of +Z_RB; tool Z = −n; random yaw about it.
    const double tilt = o.max_surface_tilt_rad * std::sqrt(unit(rng));
    const double azimuth = 2.0 * std::numbers::pi * unit(rng);
    const Vec3 n(std::sin(tilt) * std::cos(azimuth), std::sin(tilt) * std::sin(azimuth), std::cos(tilt));
    const Quat down = Quat::FromTwoVectors(Vec3::UnitZ(), -n);
    const Quat q = down * Quat(Eigen::AngleAxisd(2.0 * std::numbers::pi * unit(rng), Vec3::UnitZ()));
    const double fn = o.normal_force_min_n + (o.normal_force_max_n - o.normal_force_min_n) * unit(rng);
    const double heading = 2.0 * std::numbers::pi * unit(rng);
    const Eigen::Vector2d dir(std::cos(heading), std::sin(heading));
    FrictionSample s;
    s.q_RB_SS = q;
    Vec3 f_ext;
    bool bad = false;
    if (unit(rng) < o.static_fraction) {
      s.v_RE.setZero();
      const double ft = o.mu_k * fn * unit(rng);  // static friction: anywhere inside the cone
      f_ext = Vec3(ft * dir.x(), ft * dir.y(), -fn);
    } else {
      s.v_RE = dir * (o.speed_min_mps + (o.speed_max_mps - o.speed_min_mps) * unit(rng));
      f_ext = Vec3(-o.mu_k * fn * dir.x(), -o.mu_k * fn * dir.y(), -fn);  // Eq. (21), opposing v
      bad = unit(rng) < o.outlier_fraction;
      if (bad) {
        const double a = 2.0 * std::numbers::pi * unit(rng);
        const double m = 1.0 + 3.0 * unit(rng);
        f_ext += Vec3(m * std::cos(a), m * std::sin(a), 0.0);
      }
    }
    s.ft_SS = static_reading_SS(o.load, q);
    s.ft_SS.force += f_ext + noise(rng, o.sigma_force_n);
    s.ft_SS.torque += tip.cross(f_ext) + noise(rng, o.sigma_torque_nm);
    out.samples.samples.push_back(s);
    out.outlier.push_back(bad);
  }
  return out;
}

}  // namespace hrcscan::identification
