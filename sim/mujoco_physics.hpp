#pragma once
// The arm and the phantom in MuJoCo 2.2.2: the second engine behind
// PhysicsEngine, for cross-validating the Bullet scene (sim/arm_physics.hpp).
// Built from the same ArmModel and Phantom (MJCF text from sim/mujoco_scene.hpp,
// no hand-made copy). What is the same as Bullet's, and what is MuJoCo's own:
//  - the joint servo law (PhysicsOptions): q̈_d = ω²(q_d + i − q) + 2ζω(q̇_d − q̇)
//    with the same integral i, realised as a computed torque τ = M(q)·q̈_d + b(q, q̇)
//    from MuJoCo's own mass matrix and bias, the next velocity kept within the
//    URDF's velocity limit and τ within its effort (an actuator's ctrlrange);
//    Bullet solves the same law as an implicit constraint row instead;
//  - the skin: MuJoCo's height-field collision on the phantom's skin sampled
//    every hfield_cell_m. MuJoCo makes one contact per touched prism (up to
//    50), each with the full stiffness; the deepest is kept (the one whose
//    depth and normal are the sphere's against the sampled skin, the others
//    being prism sides), given the phantom's stiffness at its point (the
//    contact law's secant stiffness at its depth) mapped to solref/solimp, and
//    μ; the constraints are then rebuilt;
//  - the contact solve: MuJoCo's soft constraints (Newton solver, elliptic cone)
//    for the normal force, then its no-slip pass for Coulomb friction (see
//    sim/mujoco_scene.hpp for why the friction is not left to the soft solve);
//  - the F/T wrench: MuJoCo's force and torque sensors at the sensor site (its
//    recursive Newton–Euler after the constraint solve), negated (the sensor
//    reports the tool's wrench on it).
// MuJoCo stays behind this header (pimpl). Not thread-safe; one per thread.

#include <memory>

#include "sim/physics_engine.hpp"

namespace hrcscan::sim {

class MujocoPhysics final : public PhysicsEngine {
 public:
  /// Throws InputError if MuJoCo rejects the generated scene (with its message).
  MujocoPhysics(const ArmModel& model, const Phantom* phantom, const PhysicsOptions& options);
  ~MujocoPhysics() override;
  MujocoPhysics(const MujocoPhysics&) = delete;
  MujocoPhysics& operator=(const MujocoPhysics&) = delete;

  void reset(const JointVector& q) override;
  void set_motor_targets(const JointVector& q, const JointVector& qd) override;
  void step() override;
  JointVector q() const override;
  JointVector qd() const override;
  JointVector motor_torques() const override;
  Wrench sensor_wrench_SS() const override;
  ContactState contact() const override;
  Pose probe_pose_RB() const override;
  const ArmModel& model() const override;
  double dt() const override;

  /// What the contact mapping used and what MuJoCo made of it, for the tests.
  struct ContactDiagnostics {
    double inv_weight = 0.0;  ///< Â: the probe body's body_invweight0 (1/kg)
    double impedance = 0.0;   ///< d
    double impratio = 0.0;
    double efc_diag_approx = 0.0;  ///< MuJoCo's efc_diagApprox of the last contact's normal row (0: none)
    double efc_R = 0.0;            ///< its regulariser R
    double efc_R_friction = 0.0;   ///< the first friction row's R
    int raw_contacts = 0;          ///< contacts MuJoCo's height-field collision made in the last step
    long truncated_steps = 0;      ///< steps where it stopped at its 50-contact limit
  };
  ContactDiagnostics diagnostics() const;
  /// The height-field surface height (RB z) straight below (x, y) by MuJoCo's
  /// ray test against the skin geom; NaN if the ray misses it.
  double skin_height_RB(double x, double y) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hrcscan::sim
