#pragma once
// The simulator checked against closed forms (`hrcscan verify-physics`, ctest
// label `physics`). Each check builds its own world and compares a measured
// figure with an independent expectation:
//   hooke_contact         static presses on a flat skin: F_n / depth vs k_e (2 %)
//   coulomb_friction      sliding at constant speed under load: |F_t| / |F_n| vs μ (3 %)
//   ft_gravity            static poses: the sensor vs R_RB_SSᵀ·[0, 0, −m·g] + bias (0.5 % of m·g)
//   timestep_convergence  halving the physics step changes a scan's mean normal force
//                         and RMS force error by less than 5 %
//   determinism           the same seed gives a bit-identical tick log
//   ik_roundtrip          FK∘IK within 0.1 mm and 0.1° over 100 reachable poses
//   motor_tracking        a step of each joint is reached within the URDF's velocity
//                         and effort limits
//   cross_hertz_bullet    static presses on a frictionless Hertz skin (E* 60 kPa):
//                         F vs 4/3·E*·√R·δ^{3/2} (2 %)
// Where MuJoCo is built (the same rigs on the second engine, README "Physics cross-validation"):
//   cross_hertz_mujoco    the same on MuJoCo (2 %)
//   cross_mujoco_press    F_n/depth on a frictionless flat skin, MuJoCo vs Bullet (2 % of k)
//   cross_mujoco_friction |F_t|/|F_n| sliding, MuJoCo vs Bullet (3 % of μ; MuJoCo vs μ too)
//   cross_mujoco_tracking joint steps in free space: max |q_MuJoCo − q_Bullet| (2 mrad)
//   cross_mujoco_hfield   the height field against the analytic skin (0.2 mm)
//   cross_mujoco_scan_rms, cross_mujoco_scan_angle
//                         a 10 s belly scan: steady RMS force error (0.15 N) and mean
//                         tool-to-normal angle (1°), MuJoCo vs Bullet
// Forces are taken from the F/T sensor's wrench (the physics' joint feedback),
// never from the contact solver's own numbers, so the sensor path is checked too.

#include <filesystem>
#include <string>
#include <vector>

namespace hrcscan::sim {

/// One row: pass = |measured − expected| <= tolerance (units of `measured`).
struct CheckResult {
  std::string name;
  double measured = 0.0;
  double expected = 0.0;
  double tolerance = 0.0;
  bool pass = false;
  std::string detail;  ///< what was measured, in words and units
};

/// The checks' names in run order.
const std::vector<std::string>& physics_check_names();

/// Runs one check on the arm in `urdf` (empty: the shipped EC66). Throws
/// InputError for an unknown name.
CheckResult run_physics_check(const std::string& name, const std::filesystem::path& urdf = {});

/// Runs them all, in order.
std::vector<CheckResult> run_physics_checks(const std::filesystem::path& urdf = {});

}  // namespace hrcscan::sim
