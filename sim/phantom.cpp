#include "sim/phantom.hpp"

#include <algorithm>
#include <cmath>
#include <random>

namespace hrcscan::sim {
namespace {
constexpr double kPi = 3.14159265358979323846;

Mat3 rot_z(double a) { return Eigen::AngleAxisd(a, Vec3::UnitZ()).toRotationMatrix(); }
Vec3 unit_normal(const Eigen::Vector2d& g) { return Vec3(-g.x(), -g.y(), 1.0).normalized(); }
}  // namespace

Phantom::Phantom(const PhantomSpec& spec, std::uint64_t seed, double stiffness_scale)
    : spec_(spec), stiffness_scale_(stiffness_scale) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  const Vec3 dp(spec.position_sigma_m.x() * n01(rng), spec.position_sigma_m.y() * n01(rng),
                spec.position_sigma_m.z() * n01(rng));
  const double tilt_x = spec.tilt_sigma_rad * n01(rng);
  const double tilt_y = spec.tilt_sigma_rad * n01(rng);
  const double dyaw = spec.yaw_sigma_rad * n01(rng);
  R_RB_PH_ = rot_z(spec.yaw_rad + dyaw) * Eigen::AngleAxisd(tilt_x, Vec3::UnitX()).toRotationMatrix() *
             Eigen::AngleAxisd(tilt_y, Vec3::UnitY()).toRotationMatrix();
  pose_RB_.p = spec.position_RB + dp;
  pose_RB_.q = Quat(R_RB_PH_);

  // Bounds: sample the skin on a grid.
  double zmin = 1e9, zmax = -1e9;
  const int n = 64;
  for (int i = 0; i <= n; ++i) {
    for (int j = 0; j <= n; ++j) {
      const double u = -spec.half_length_u_m + 2.0 * spec.half_length_u_m * i / n;
      const double v = -spec.half_length_v_m + 2.0 * spec.half_length_v_m * j / n;
      const double h = height_PH(u, v);
      zmin = std::min(zmin, h);
      zmax = std::max(zmax, h);
    }
  }
  double bump_max = 0.0;
  for (const auto& b : spec.bumps) bump_max = std::max(bump_max, std::abs(b.amplitude_m));
  bounds_min_ = Vec3(-spec.half_length_u_m, -spec.half_length_v_m, zmin - bump_max);
  bounds_max_ = Vec3(spec.half_length_u_m, spec.half_length_v_m, zmax + bump_max + spec.ribs.amplitude_m);
}

void Phantom::skin_PH(double u, double v, double& h, Eigen::Vector2d& g) const {
  h = 0.0;
  g.setZero();
  if (spec_.radius_u_m > 0.0) {
    h -= u * u / (2.0 * spec_.radius_u_m);
    g.x() -= u / spec_.radius_u_m;
  }
  if (spec_.radius_v_m > 0.0) {
    h -= v * v / (2.0 * spec_.radius_v_m);
    g.y() -= v / spec_.radius_v_m;
  }
  for (const auto& b : spec_.bumps) {
    const double du = u - b.u_m, dv = v - b.v_m;
    const double s2 = b.sigma_m * b.sigma_m;
    const double e = b.amplitude_m * std::exp(-(du * du + dv * dv) / (2.0 * s2));
    h += e;
    g.x() -= e * du / s2;
    g.y() -= e * dv / s2;
  }
  const RibRidges& r = spec_.ribs;
  if (r.amplitude_m != 0.0) {
    const double x = v - r.phase_m;
    const double d = x - r.spacing_m * std::round(x / r.spacing_m);
    if (std::abs(d) < 0.5 * r.width_m) {
      const double c = std::cos(kPi * d / r.width_m);
      h += r.amplitude_m * c * c;
      // d/dd [A cos²(π d / w)] = −A (π / w) sin(2π d / w)
      g.y() -= r.amplitude_m * (kPi / r.width_m) * std::sin(2.0 * kPi * d / r.width_m);
    }
  }
}

double Phantom::height_PH(double u, double v) const {
  double h;
  Eigen::Vector2d g;
  skin_PH(u, v, h, g);
  return h;
}

Eigen::Vector2d Phantom::gradient_PH(double u, double v) const {
  double h;
  Eigen::Vector2d g;
  skin_PH(u, v, h, g);
  return g;
}

Vec3 Phantom::normal_PH(double u, double v) const { return unit_normal(gradient_PH(u, v)); }

double Phantom::stiffness_PH(double u, double v) const {
  double k = spec_.stiffness_n_per_m * stiffness_scale_;
  if (spec_.stiffness_variation != 0.0) {
    const double w = 2.0 * kPi / spec_.stiffness_wavelength_m;
    k *= 1.0 + spec_.stiffness_variation * std::sin(w * u) * std::sin(w * v);
  }
  return k;
}

double hertz_force_n(double modulus_pa, double radius_m, double depth_m) {
  if (!(depth_m > 0.0)) return 0.0;
  return 4.0 / 3.0 * modulus_pa * std::sqrt(radius_m) * std::pow(depth_m, 1.5);
}

double Phantom::contact_stiffness_PH(double u, double v, double depth_m, double tip_radius_m) const {
  if (spec_.contact_law == ContactLaw::kLinear) return stiffness_PH(u, v);
  // The pattern of stiffness_PH, applied to E*: k(δ) = F_Hertz(δ)/δ = 4/3·E*·√(R·δ).
  const double pattern = stiffness_PH(u, v) / spec_.stiffness_n_per_m;
  return 4.0 / 3.0 * spec_.elastic_modulus_pa * pattern * std::sqrt(tip_radius_m * std::max(depth_m, 0.0));
}

SurfacePoint Phantom::surface_at_RB(double x, double y) const {
  // Find (u, v) with [T_RB_PH · (u, v, h(u, v))].xy = (x, y) by Newton's method.
  Vec3 local = to_PH(Vec3(x, y, pose_RB_.p.z()));
  double u = local.x(), v = local.y();
  double h;
  Eigen::Vector2d g;
  for (int it = 0; it < 20; ++it) {
    skin_PH(u, v, h, g);
    const Vec3 p = to_RB(Vec3(u, v, h));
    const Eigen::Vector2d err(x - p.x(), y - p.y());
    if (err.norm() < 1e-12) break;
    Eigen::Matrix<double, 3, 2> dp_duv;
    dp_duv << 1, 0, 0, 1, g.x(), g.y();
    const Eigen::Matrix2d J = (R_RB_PH_ * dp_duv).topRows<2>();
    const Eigen::Vector2d step = J.inverse() * err;
    u += step.x();
    v += step.y();
  }
  skin_PH(u, v, h, g);
  SurfacePoint s;
  s.point_RB = to_RB(Vec3(u, v, h));
  s.normal_RB = R_RB_PH_ * unit_normal(g);
  return s;
}

SurfaceProjection Phantom::project_PH(const Vec3& c) const {
  // Foot-point iteration: from the foot (u, v), step along the normal to the
  // query's projection onto the tangent plane. Converges for smooth skins.
  double u = c.x(), v = c.y();
  SurfaceProjection out;
  double h;
  Eigen::Vector2d g;
  for (int it = 0; it < 40; ++it) {
    skin_PH(u, v, h, g);
    const Vec3 foot(u, v, h);
    const Vec3 n = unit_normal(g);
    const double s = (c - foot).dot(n);
    const Vec3 q = c - s * n;  // the query projected onto the tangent plane at the foot
    const double du = q.x() - u, dv = q.y() - v;
    u = q.x();
    v = q.y();
    if (du * du + dv * dv < 1e-24) break;
  }
  skin_PH(u, v, h, g);
  out.foot_PH = Vec3(u, v, h);
  out.normal_PH = unit_normal(g);
  out.signed_distance_m = (c - out.foot_PH).dot(out.normal_PH);
  return out;
}

SurfacePoint Phantom::project_RB(const Vec3& p_RB, double* signed_distance_m) const {
  const SurfaceProjection pr = project_PH(to_PH(p_RB));
  if (signed_distance_m) *signed_distance_m = pr.signed_distance_m;
  SurfacePoint s;
  s.point_RB = to_RB(pr.foot_PH);
  s.normal_RB = R_RB_PH_ * pr.normal_PH;
  return s;
}

double Phantom::stiffness_at_RB(const Vec3& p_RB) const {
  const SurfaceProjection pr = project_PH(to_PH(p_RB));
  return stiffness_PH(pr.foot_PH.x(), pr.foot_PH.y());
}

}  // namespace hrcscan::sim
