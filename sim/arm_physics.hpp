#pragma once
// The arm and the phantom in Bullet (double precision): a btMultiBody built
// from an ArmModel, its joints position-servoed by joint-motor constraint rows
// within the URDF's velocity and effort limits (the robot's inner position
// loop), the probe tip touching the phantom's analytic skin through a
// compliant contact (F_n = k·penetration + c·penetration rate, Coulomb
// friction μ), and the F/T sensor's wrench from the physics: the Newton–Euler
// equations of the probe body below the fixed sensor joint (its accelerations
// and the contact impulses of the step), not a copy of the contact force.
//
// Bullet stays behind this header (pimpl). Not thread-safe; one per thread.

#include <memory>

#include "core/control/types.hpp"
#include "core/robot/interfaces.hpp"
#include "sim/arm_model.hpp"
#include "sim/phantom.hpp"

namespace hrcscan::sim {

struct PhysicsOptions {
  double dt_s = 0.001;          ///< physics step (the paper's sensor rate: 1 kHz)
  double gravity_m_s2 = 9.81;   ///< along −Z of RB
  int solver_iterations = 5;    ///< sequential-impulse iterations per step
  /// The joint servos: a PD loop on each joint with velocity feed-forward,
  /// q̈ = ω²(q_d − q) + 2ζω(q̇_d − q̇), within the URDF's effort (as the
  /// motor's impulse bound) and velocity limits. Bullet's motor gains are set
  /// to kp = (ω·dt)², kd = 2ζω·dt, so the servo — and the forces the sensor
  /// sees — do not depend on the physics step.
  double servo_frequency_hz = 30.0;   ///< ω / 2π
  double servo_damping_ratio = 1.0;   ///< ζ
  /// Integral action of the servos (s): the position target is offset by
  /// ∫(q_d − q)dt / T_i, so gravity and contact loads leave no steady error, as
  /// on a real robot's position loop. 0: no integral action.
  double servo_integral_time_s = 0.05;
  /// The reference path, for cross-checks only (about 3x slower): Bullet's
  /// own btMultiBodyJointMotor servos, contact rows and articulated-body
  /// pass, and the F/T wrench from Bullet's joint feedback (a second
  /// articulated-body pass per step; it counts the velocity-product terms
  /// twice, off by ~half the probe's inertial force when the tool turns at
  /// ~2 rad/s). false (default): the same servo rows on the child link only,
  /// the same contact rows, both with their response from one M⁻¹ per step,
  /// the unconstrained step q̈ = M⁻¹(τ − b) with b by recursive Newton–Euler,
  /// and the wrench from the probe's Newton–Euler equations. The motion
  /// agrees to rounding (tests/physics/test_arm_physics_paths.cpp).
  bool bullet_joint_feedback = false;
};

/// The true contact between the probe tip and the skin.
struct ContactState {
  bool in_contact = false;
  Vec3 point_RB = Vec3::Zero();        ///< the skin point (foot of the tip centre)
  Vec3 normal_RB = Vec3::UnitZ();      ///< outward skin normal there
  double penetration_m = 0.0;          ///< tip depth below the skin along the normal (>= 0)
  double normal_force_n = 0.0;         ///< >= 0: the skin pushes the tool along the normal
  Vec3 tangential_force_RB = Vec3::Zero();  ///< friction on the tool
  /// Total force of the skin on the tool (normal + friction), RB.
  Vec3 force_RB() const { return normal_force_n * normal_RB + tangential_force_RB; }
};

class ArmPhysics {
 public:
  /// \param[in] model    the arm (copied)
  /// \param[in] phantom  the skin to touch, borrowed (must outlive this); nullptr: free space
  /// \param[in] options  step and solver settings
  ArmPhysics(const ArmModel& model, const Phantom* phantom, const PhysicsOptions& options);
  ~ArmPhysics();
  ArmPhysics(const ArmPhysics&) = delete;
  ArmPhysics& operator=(const ArmPhysics&) = delete;

  /// Puts the arm at joint positions q (rad) at rest; motor targets = q.
  void reset(const JointVector& q);
  /// Servo targets for the next steps: position (rad) and feed-forward velocity (rad/s).
  /// Positions are clamped to the joint limits.
  void set_motor_targets(const JointVector& q, const JointVector& qd);
  /// One physics step of dt.
  void step();

  JointVector q() const;
  JointVector qd() const;
  /// Motor torques of the last step (N·m): applied impulse / dt.
  JointVector motor_torques() const;
  /// The wrench the environment applies to the tool at the sensor (SS axes,
  /// torque about the sensor origin) during the last step, N, N·m: the
  /// probe's Newton–Euler equations, F_sensor = F_contact + m·g − m·a_com and
  /// the moment equation about the sensor joint, from the accelerations and
  /// the contact impulses of that step (or, with bullet_joint_feedback, the
  /// fixed joint's feedback).
  Wrench sensor_wrench_SS() const;
  /// The true contact of the last step.
  ContactState contact() const;
  /// Pose of the probe body (sensor joint frame) in RB, and of the tip centre.
  Pose probe_pose_RB() const;
  Vec3 tip_center_RB() const;
  /// Pose of RE in RB from the simulated bodies.
  Pose tcp_pose_RB() const;

  const ArmModel& model() const;
  double dt() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hrcscan::sim
