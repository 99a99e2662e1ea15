#pragma once
// A scanning phantom: an irregular curved skin given by an analytic height
// function in the phantom frame PH, a compliant contact law (stiffness that may
// vary over the skin, damping) and Coulomb friction. The true phantom pose in
// RB is the nominal pose perturbed by a seeded random offset: the position
// uncertainty the controller must cope with. The simulator's contact uses the
// analytic skin itself (no tessellation), and the metrics query the same
// function, so the "true" surface height and normal are exact.
//
// Skin, in PH (u, v, z), z up:
//   h(u, v) = −u²/(2·R_u) − v²/(2·R_v)                     (a dome; R = 0: flat)
//           + Σ_i A_i·exp(−|(u, v) − c_i|² / (2·σ_i²))      (bumps)
//           + ribs: A_r·cos²(π·d/w) where |d| < w/2,        (ridges along u,
//             d the distance in v to the nearest rib centre  period s in v)
// Stiffness: k(u, v) = k_0·scale·(1 + a·sin(2πu/λ)·sin(2πv/λ)).

#include <cstdint>
#include <string>
#include <vector>

#include "core/control/types.hpp"

namespace hrcscan::sim {

/// A Gaussian bump on the skin (PH coordinates, m).
struct GaussianBump {
  double u_m = 0.0;
  double v_m = 0.0;
  double amplitude_m = 0.0;  ///< height (negative: a dip)
  double sigma_m = 0.02;     ///< width (standard deviation)
};

/// Rib-like ridges running along u, repeating in v (the chest).
struct RibRidges {
  double amplitude_m = 0.0;  ///< ridge height; 0: no ribs
  double spacing_m = 0.03;   ///< centre-to-centre distance in v
  double width_m = 0.015;    ///< ridge width in v (< spacing)
  double phase_m = 0.0;      ///< v of one rib centre
};

/// How the skin's normal force grows with the tip's depth δ.
enum class ContactLaw {
  kLinear,  ///< Hooke: F = k(u, v)·δ
  kHertz,   ///< a sphere of radius R on an elastic half-space: F = 4/3·E*(u, v)·√R·δ^{3/2}
};

/// Hertz's normal force (N) of a rigid sphere of radius `radius_m` pressed `depth_m`
/// into an elastic half-space of effective modulus `modulus_pa` (E* = E/(1 − ν²)).
double hertz_force_n(double modulus_pa, double radius_m, double depth_m);

/// Everything a phantom file says (data/phantoms/*.yaml).
struct PhantomSpec {
  std::string name = "phantom";
  // Nominal pose of PH in RB.
  Vec3 position_RB = Vec3(0.45, 0.12, 0.15);  ///< PH origin (the dome apex before bumps), m
  double yaw_rad = 0.0;                       ///< rotation of PH about RB z
  // Skin.
  double half_length_u_m = 0.15;  ///< extent of the skin along u (±)
  double half_length_v_m = 0.12;  ///< extent along v (±)
  double radius_u_m = 0.0;        ///< curvature radius along u (0: flat)
  double radius_v_m = 0.0;        ///< curvature radius along v (0: flat)
  std::vector<GaussianBump> bumps;
  RibRidges ribs;
  // Contact.
  double stiffness_n_per_m = 600.0;     ///< k_0, normal contact stiffness
  double stiffness_variation = 0.0;     ///< a in [0, 0.9): relative amplitude of the stiffness pattern
  double stiffness_wavelength_m = 0.1;  ///< λ of the stiffness pattern
  double damping_ns_per_m = 50.0;       ///< normal contact damping
  double friction_mu = 0.6;             ///< Coulomb μ (the paper's phantom: 0.6)
  ContactLaw contact_law = ContactLaw::kLinear;
  /// E* (Pa) of the Hertz law; its stiffness pattern and scale multiply it as they do k_0.
  /// With the Hertz law k_0 is not the contact's (the contact's stiffness grows with depth).
  double elastic_modulus_pa = 0.0;
  // Pose uncertainty (standard deviations of the seeded perturbation).
  Vec3 position_sigma_m = Vec3::Zero();
  double tilt_sigma_rad = 0.0;  ///< about the PH x and y axes, each
  double yaw_sigma_rad = 0.0;
};

/// The true skin at one place: a point on it and its outward unit normal, in RB.
struct SurfacePoint {
  Vec3 point_RB = Vec3::Zero();
  Vec3 normal_RB = Vec3::UnitZ();
};

/// The closest skin point to a query point, in PH.
struct SurfaceProjection {
  Vec3 foot_PH = Vec3::Zero();     ///< the skin point nearest the query
  Vec3 normal_PH = Vec3::UnitZ();  ///< outward unit normal there
  double signed_distance_m = 0.0;  ///< along the normal: > 0 above the skin, < 0 inside
};

class Phantom {
 public:
  /// \param[in] spec             the phantom
  /// \param[in] seed             perturbs the pose by spec's sigmas (same seed, same pose)
  /// \param[in] stiffness_scale  multiplies k_0 (a stiff variant of the same phantom)
  Phantom(const PhantomSpec& spec, std::uint64_t seed, double stiffness_scale = 1.0);

  const PhantomSpec& spec() const { return spec_; }
  /// True pose of PH in RB (nominal pose with the seeded perturbation).
  const Pose& pose_RB() const { return pose_RB_; }
  const Mat3& R_RB_PH() const { return R_RB_PH_; }

  /// Skin height h(u, v) in PH (m).
  double height_PH(double u, double v) const;
  /// ∂h/∂u, ∂h/∂v in PH.
  Eigen::Vector2d gradient_PH(double u, double v) const;
  /// Outward unit normal of the skin at (u, v), in PH.
  Vec3 normal_PH(double u, double v) const;
  /// Contact stiffness (N/m) at (u, v), the stiffness scale included.
  double stiffness_PH(double u, double v) const;
  /// The contact's secant stiffness F(δ)/δ (N/m) at (u, v) for a tip of radius
  /// `tip_radius_m` pressed `depth_m`: the linear law's stiffness_PH(u, v) (exactly),
  /// or Hertz's 4/3·E*·√(R·δ) scaled like it. An engine whose compliant contact is
  /// F = k·δ and is given this k at the current depth produces the law's force.
  double contact_stiffness_PH(double u, double v, double depth_m, double tip_radius_m) const;
  double damping_ns_per_m() const { return spec_.damping_ns_per_m; }
  double friction_mu() const { return spec_.friction_mu; }

  /// The skin point whose RB x, y are (x, y), and its normal: the true surface
  /// height and normal for the metrics.
  SurfacePoint surface_at_RB(double x, double y) const;
  /// Projection of a point given in PH onto the skin (foot-point iteration; it
  /// converges for points closer to the skin than its smallest curvature radius,
  /// which the shipped skins keep above 20 mm).
  SurfaceProjection project_PH(const Vec3& p_PH) const;
  /// Projection of a point given in RB; foot and normal returned in RB.
  SurfacePoint project_RB(const Vec3& p_RB, double* signed_distance_m) const;
  /// Contact stiffness at the skin point nearest `p_RB`.
  double stiffness_at_RB(const Vec3& p_RB) const;

  /// Bounds of the skin in PH (u, v extent; z from the lowest to the highest skin point).
  Vec3 bounds_min_PH() const { return bounds_min_; }
  Vec3 bounds_max_PH() const { return bounds_max_; }

  Vec3 to_PH(const Vec3& p_RB) const { return R_RB_PH_.transpose() * (p_RB - pose_RB_.p); }
  Vec3 to_RB(const Vec3& p_PH) const { return R_RB_PH_ * p_PH + pose_RB_.p; }

  /// h(u, v) and its gradient together (one exponential per bump): bit for bit
  /// what height_PH and gradient_PH return, at half the cost of the two.
  void skin_PH(double u, double v, double& h, Eigen::Vector2d& g) const;

 private:
  PhantomSpec spec_;
  double stiffness_scale_;
  Pose pose_RB_;
  Mat3 R_RB_PH_;
  Vec3 bounds_min_;
  Vec3 bounds_max_;
};

}  // namespace hrcscan::sim
