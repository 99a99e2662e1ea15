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

#include "sim/physics_engine.hpp"

namespace hrcscan::sim {

class ArmPhysics final : public PhysicsEngine {
 public:
  /// \param[in] model    the arm (copied)
  /// \param[in] phantom  the skin to touch, borrowed (must outlive this); nullptr: free space
  /// \param[in] options  step and solver settings
  ArmPhysics(const ArmModel& model, const Phantom* phantom, const PhysicsOptions& options);
  ~ArmPhysics() override;
  ArmPhysics(const ArmPhysics&) = delete;
  ArmPhysics& operator=(const ArmPhysics&) = delete;

  /// Puts the arm at joint positions q (rad) at rest; motor targets = q.
  void reset(const JointVector& q) override;
  /// Servo targets for the next steps: position (rad) and feed-forward velocity (rad/s).
  /// Positions are clamped to the joint limits.
  void set_motor_targets(const JointVector& q, const JointVector& qd) override;
  /// One physics step of dt.
  void step() override;

  JointVector q() const override;
  JointVector qd() const override;
  /// Motor torques of the last step (N·m): applied impulse / dt.
  JointVector motor_torques() const override;
  /// The wrench the environment applies to the tool at the sensor (SS axes,
  /// torque about the sensor origin) during the last step, N, N·m: the
  /// probe's Newton–Euler equations, F_sensor = F_contact + m·g − m·a_com and
  /// the moment equation about the sensor joint, from the accelerations and
  /// the contact impulses of that step (or, with bullet_joint_feedback, the
  /// fixed joint's feedback).
  Wrench sensor_wrench_SS() const override;
  /// The true contact of the last step.
  ContactState contact() const override;
  /// Pose of the probe body (sensor joint frame) in RB (tip and RE: PhysicsEngine's).
  Pose probe_pose_RB() const override;

  const ArmModel& model() const override;
  double dt() const override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hrcscan::sim
