#pragma once
// The MuJoCo scene as text: MJCF generated from the same ArmModel the Bullet
// scene is built from (the URDF parsed by urdfdom, fixed links folded as for
// Bullet, diagonal inertias as Bullet has them) and the same phantom (its skin
// sampled into a height field at the phantom's true pose), plus the mapping of
// the phantom's compliant contact (k, c) to MuJoCo's solref/solimp. No MuJoCo
// header here: the text and the mapping are testable without the engine.
//
// The contact mapping (MuJoCo 2.2.2, "direct" solref, constant impedance).
// With solimp = [d, d, ·, ·, ·] the impedance is d at any depth; with
// solref = [−k_s, −b_s] MuJoCo uses K = k_s/d², B = b_s/d, the reference
// acceleration aref = −B·v − K·d·r (r = distance < 0 in contact, v = ṙ) and
// the regulariser R = (1 − d)/d·Â, Â the constraint's approximate inverse mass
// (efc_diagApprox: the probe body's body_invweight0, a constant of the model).
// An active contact's force then satisfies R·f = aref − a₁ (a₁ the contact's
// acceleration after the solve), i.e.
//   f = k_s/((1 − d)·Â)·δ + b_s/((1 − d)·Â)·δ̇ − d/((1 − d)·Â)·a₁,   δ = −r.
// So k_s = k·(1 − d)·Â and b_s = c·(1 − d)·Â give F = k·δ + c·δ̇ exactly at rest
// and while the contact moves steadily (a₁ = 0), with a virtual mass
// d/((1 − d)·Â) added along the normal otherwise: d is kept small, the
// smallest with B·dt <= 0.5 (the damping reference within one step) and at
// least 0.05 (0.07 kg on the EC66's probe).
//
// Friction. Left to the soft solve (the elliptic cone, friction rows with the
// same B and regulariser R/impratio), a nearly hard cone (impratio ~1000)
// couples the normal force to the sliding: the cone's projection raises f_n
// with the friction's velocity reference (+6 % at 20 mm/s, and 0.7 N jumps at
// every change of the stroke's direction on the belly), and a soft one
// (impratio 1) is viscous, not Coulomb (|F_t|/F_n 0.10 for μ 0.6). So the
// soft solve gets nearly no friction (impratio 0.01: friction rows regularised
// 100x more than the normal row) and MuJoCo's no-slip pass (noslip_iterations,
// hard friction with the normal forces kept) imposes Coulomb's law on top.

#include <string>
#include <vector>

#include "sim/arm_model.hpp"
#include "sim/phantom.hpp"

namespace hrcscan::sim {

struct MujocoSceneOptions {
  double dt_s = 0.001;
  double gravity_m_s2 = 9.81;
  /// Height-field grid spacing (m). The tip's footprint at 9 mm depth spans
  /// about 3x3 cells at 10 mm (MuJoCo 2.2.2 stops at 50 contacts a pair).
  double hfield_cell_m = 0.01;
};

/// MuJoCo's soft-contact parameters for one contact.
struct SoftContactParams {
  double solref[2] = {0.0, 0.0};
  double solimp[5] = {0.0, 0.0, 0.001, 0.5, 2.0};
};

/// The constant impedance d for a contact damping c (N·s/m), inverse weight Â
/// (1/kg) and step dt (s): the smallest with B·dt = b_s/d·dt <= 0.5, at least 0.05.
double mujoco_contact_impedance(double damping_ns_per_m, double inv_weight, double dt_s);
/// impratio: 0.01, the soft solve's friction rows regularised 100x the normal row's
/// (the friction is the no-slip pass's, see above).
inline constexpr double kMujocoImpratio = 0.01;
/// No-slip iterations: 20 (the sliding checks are the same to 1e-6 with 50).
inline constexpr int kMujocoNoslipIterations = 20;
/// solref/solimp for stiffness k (N/m) and damping c (N·s/m) at impedance d (see the header comment).
SoftContactParams mujoco_soft_contact(double stiffness_n_per_m, double damping_ns_per_m, double inv_weight,
                                      double impedance);

/// The skin as a height field: nrow x ncol samples, row-major, row r at
/// v = (2r/(nrow−1) − 1)·half_v, column c at u = (2c/(ncol−1) − 1)·half_u;
/// elevation normalised to [0, 1] over [z_min, z_max] (PH z).
struct SkinHeightField {
  int nrow = 0, ncol = 0;
  double half_u_m = 0.0, half_v_m = 0.0;
  double z_min_m = 0.0, z_max_m = 0.0;
  std::vector<float> elevation;
};
SkinHeightField sample_skin(const Phantom& phantom, double cell_m);

/// Names the MJCF gives the parts the engine looks up.
inline constexpr const char* kMjProbeBody = "probe";
inline constexpr const char* kMjTipGeom = "tip";
inline constexpr const char* kMjSkinGeom = "skin";
inline constexpr const char* kMjSensorSite = "ft_sensor";
inline constexpr const char* kMjForceSensor = "ft_force";
inline constexpr const char* kMjTorqueSensor = "ft_torque";

/// The MJCF document: the six revolute bodies and the probe (welded below the
/// sensor joint, a site at the sensor origin with SS axes carrying a force and
/// a torque sensor), a motor per joint limited to the URDF's effort, the tip
/// sphere, and (phantom non-null) the skin height field `skin` at the
/// phantom's true pose. Its elevation is not in the text: write `skin`'s
/// samples into the compiled model's hfield_data.
std::string make_mujoco_mjcf(const ArmModel& model, const Phantom* phantom, const SkinHeightField* skin,
                             const MujocoSceneOptions& options);

}  // namespace hrcscan::sim
