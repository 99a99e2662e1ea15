#pragma once
// The physics engine behind sim::World: the arm position-servoed on its joints,
// the probe tip touching the phantom's skin through a compliant contact, and the
// F/T sensor's wrench from the engine's own dynamics. Two engines implement it:
// Bullet (sim/arm_physics.hpp, the default) and MuJoCo (sim/mujoco_physics.hpp,
// built when libmujoco-dev is found), so a Session runs on either and the
// verify-physics cross checks compare them.
//
//   auto physics = sim::make_physics_engine(sim::PhysicsEngineKind::kMujoco, model, &phantom, options);
//   physics->set_motor_targets(q, qd);
//   physics->step();
//   physics->sensor_wrench_SS() ...

#include <memory>
#include <string>

#include "core/control/types.hpp"
#include "core/robot/interfaces.hpp"
#include "sim/arm_model.hpp"
#include "sim/phantom.hpp"

namespace hrcscan::sim {

struct PhysicsOptions {
  double dt_s = 0.001;         ///< physics step (the paper's sensor rate: 1 kHz)
  double gravity_m_s2 = 9.81;  ///< along −Z of RB
  int solver_iterations = 5;   ///< sequential-impulse iterations per step
  /// The joint servos: a PD loop on each joint with velocity feed-forward,
  /// q̈ = ω²(q_d − q) + 2ζω(q̇_d − q̇), within the URDF's effort (as the
  /// motor's impulse bound) and velocity limits. Bullet's motor gains are set
  /// to kp = (ω·dt)², kd = 2ζω·dt, so the servo — and the forces the sensor
  /// sees — do not depend on the physics step.
  double servo_frequency_hz = 30.0;  ///< ω / 2π
  double servo_damping_ratio = 1.0;  ///< ζ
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
  Vec3 point_RB = Vec3::Zero();             ///< the skin point (foot of the tip centre)
  Vec3 normal_RB = Vec3::UnitZ();           ///< outward skin normal there
  double penetration_m = 0.0;               ///< tip depth below the skin along the normal (>= 0)
  double normal_force_n = 0.0;              ///< >= 0: the skin pushes the tool along the normal
  Vec3 tangential_force_RB = Vec3::Zero();  ///< friction on the tool
  /// Total force of the skin on the tool (normal + friction), RB.
  Vec3 force_RB() const { return normal_force_n * normal_RB + tangential_force_RB; }
};

/// Which engine steps the arm.
enum class PhysicsEngineKind { kBullet, kMujoco };

/// "bullet" or "mujoco".
const char* engine_name(PhysicsEngineKind kind);
/// Parses "bullet" / "mujoco"; throws InputError(`where`, ...) naming the value otherwise.
PhysicsEngineKind parse_engine_kind(const std::string& text, const std::string& where = "--engine");
/// True if this build has the MuJoCo engine (libmujoco-dev was found at configure time).
bool mujoco_available();

class PhysicsEngine {
 public:
  virtual ~PhysicsEngine() = default;

  /// Puts the arm at joint positions q (rad) at rest; motor targets = q.
  virtual void reset(const JointVector& q) = 0;
  /// Servo targets for the next steps: position (rad) and feed-forward velocity (rad/s).
  /// Positions are clamped to the joint limits.
  virtual void set_motor_targets(const JointVector& q, const JointVector& qd) = 0;
  /// One physics step of dt.
  virtual void step() = 0;

  virtual JointVector q() const = 0;
  virtual JointVector qd() const = 0;
  /// Motor torques of the last step (N·m).
  virtual JointVector motor_torques() const = 0;
  /// The wrench the environment applies to the tool at the sensor (SS axes,
  /// torque about the sensor origin) during the last step, N, N·m.
  virtual Wrench sensor_wrench_SS() const = 0;
  /// The true contact of the last step.
  virtual ContactState contact() const = 0;
  /// Pose of the probe body (sensor joint frame) in RB.
  virtual Pose probe_pose_RB() const = 0;
  /// The tip centre in RB, from probe_pose_RB() and the model.
  Vec3 tip_center_RB() const;
  /// Pose of RE in RB from the simulated bodies (probe_pose_RB() and the model).
  Pose tcp_pose_RB() const;

  virtual const ArmModel& model() const = 0;
  virtual double dt() const = 0;
};

/// The engine `kind` for `model` touching `phantom` (borrowed, may be null: free
/// space). Throws InputError if `kind` is MuJoCo and this build has none.
std::unique_ptr<PhysicsEngine> make_physics_engine(PhysicsEngineKind kind, const ArmModel& model,
                                                   const Phantom* phantom, const PhysicsOptions& options);

}  // namespace hrcscan::sim
