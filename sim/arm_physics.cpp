#include "sim/arm_physics.hpp"

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointFeedback.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointMotor.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <LinearMath/btQuickprof.h>
#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "sim/detail/arm_response.hpp"
#include "sim/detail/arm_rows.hpp"
#include "sim/detail/phantom_collision.hpp"

namespace hrcscan::sim {
namespace {

using detail::ArmResponse;
using detail::ArmSolver;
using detail::JointServo;

btVector3 bt(const Vec3& v) { return btVector3(v.x(), v.y(), v.z()); }
Vec3 eig(const btVector3& v) { return Vec3(v.x(), v.y(), v.z()); }
btQuaternion bt(const Quat& q) { return btQuaternion(q.x(), q.y(), q.z(), q.w()); }
Quat eig(const btQuaternion& q) { return Quat(q.w(), q.x(), q.y(), q.z()); }

// Collision groups: only the tip and the skin ever meet.
constexpr int kTipGroup = 1;
constexpr int kSkinGroup = 2;

// Bullet's built-in profiler (BT_PROFILE in every step) keeps per-thread trees
// behind a thread-index lookup: worth ~10 % per run when two worlds step in two
// threads of one process (a batch with -j 2). Nothing here reads it.
void no_profile_enter(const char*) {}
void no_profile_leave() {}
void disable_bullet_profiler() {
  static const bool done = [] {
    btSetCustomEnterProfileZoneFunc(&no_profile_enter);
    btSetCustomLeaveProfileZoneFunc(&no_profile_leave);
    return true;
  }();
  (void)done;
}

// The multibody world without the predicted ("interpolation") link
// transforms that btMultiBodyDynamicsWorld computes every step (a position
// step and a forward-kinematics pass): only continuous collision detection of
// rigid bodies and their AABB sweeps read interpolation transforms; link
// colliders are neither, and the skin does not move.
//
// Nor the per-step work whose result never changes here: Bullet refreshes
// every collision object's AABB in the broadphase each step (7 link colliders
// and the skin), but only the tip's can ever make a pair (the other links are
// in no collision group, the skin does not move); and it re-decides each
// step whether the arm may sleep, which it may not (setCanSleep(false): its
// colliders stay ACTIVE_TAG from their creation).
//
// And, on the fast path, the arm's unconstrained velocity step from
// ArmResponse::joint_accelerations instead of Bullet's articulated-body pass:
// btMultiBodyDynamicsWorld::solveExternalForces does the forward kinematics
// and the solver's set-up, then (in some builds) adds each awake multibody's
// gravity and steps its velocities by one articulated-body pass. It skips
// both for a body one of whose colliders is ISLAND_SLEEPING and reads that
// state for nothing else, so the arm sleeps for that call (link 0's collider,
// which meets nothing) and its step is made here: q̇ += dt·M⁻¹·(τ − b), with
// gravity in b (and none added by applyGravity, below).
class ArmWorld final : public btMultiBodyDynamicsWorld {
 public:
  ArmWorld(btDispatcher* dispatcher, btBroadphaseInterface* broadphase, btMultiBodyConstraintSolver* solver,
           btCollisionConfiguration* config, ArmResponse& response)
      : btMultiBodyDynamicsWorld(dispatcher, broadphase, solver, config), response_(response) {}
  void predictUnconstraintMotion(btScalar dt) override { btDiscreteDynamicsWorld::predictUnconstraintMotion(dt); }
  void solveExternalForces(btContactSolverInfo& info) override {
    if (!own_dynamics_) {
      btMultiBodyDynamicsWorld::solveExternalForces(info);
      return;
    }
    btMultiBody* body = response_.body;
    btCollisionObject* sleeper = body->getLink(0).m_collider;
    const int state = sleeper->getActivationState();
    sleeper->forceActivationState(ISLAND_SLEEPING);
    btMultiBodyDynamicsWorld::solveExternalForces(info);
    sleeper->forceActivationState(state);
    response_.update();  // at the configuration forwardKinematics just cached
    btScalar delta[12] = {};
    double qdd[6];
    response_.joint_accelerations(getGravity(), qdd);
    for (int i = 0; i < 6; ++i) delta[6 + i] = qdd[i];
    body->applyDeltaVeeMultiDof(delta, info.m_timeStep);
  }
  /// Bullet adds the multibodies' gravity either here or in solveExternalForces,
  /// as it was built (BT_USE_VIRTUAL_CLEARFORCES_AND_GRAVITY): on the fast path
  /// in neither, the arm's is in joint_accelerations.
  void applyGravity() override {
    if (own_dynamics_)
      btDiscreteDynamicsWorld::applyGravity();
    else
      btMultiBodyDynamicsWorld::applyGravity();
  }
  /// Steps the arm's velocities itself (the arm must be one ArmResponse describes).
  void set_own_dynamics(bool on) { own_dynamics_ = on; }
  void updateAabbs() override {
    if (tip_) updateSingleAabb(tip_);
  }
  void updateActivationState(btScalar) override {}
  /// The only moving collider that meets anything (its AABB set when added, as every object's).
  void set_tip(btCollisionObject* tip) { tip_ = tip; }

 private:
  btCollisionObject* tip_ = nullptr;
  ArmResponse& response_;
  bool own_dynamics_ = false;
};

btVector3 diagonal_inertia(const Mat3& I) {
  return btVector3(std::max(I(0, 0), 1e-9), std::max(I(1, 1), 1e-9), std::max(I(2, 2), 1e-9));
}

}  // namespace

struct ArmPhysics::Impl {
  ArmModel model;
  const Phantom* phantom;
  PhysicsOptions options;

  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  ArmResponse response;  // the arm's M⁻¹ for the servo and contact rows, once per step
  ArmSolver solver{response, !options.bullet_joint_feedback};  // the reference path: Bullet's own rows
  ArmWorld world{&dispatcher, &broadphase, &solver, &config, response};

  std::unique_ptr<btMultiBody> body;
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders;
  std::vector<std::unique_ptr<btMultiBodyConstraint>> servos;  // JointServo, or the motors (reference path)
  btMultiBodyJointFeedback feedback;                           // the reference path only
  // Newton–Euler sensor wrench: the probe's world velocities at the end of the previous step.
  btVector3 probe_omega_W{0, 0, 0}, probe_v_W{0, 0, 0};
  btAlignedObjectArray<btVector3> tree_omega, tree_v;
  Wrench wrench_SS;
  std::unique_ptr<detail::PhantomShape> skin_shape;
  std::unique_ptr<btRigidBody> skin;
  btAlignedObjectArray<btQuaternion> scratch_q;
  btAlignedObjectArray<btVector3> scratch_v;
  JointVector lower, upper;
  double kp = 0.0, kd = 0.0;  // Bullet's motor gains for the servo (see PhysicsOptions)
  JointVector q_target = JointVector::Zero(), qd_target = JointVector::Zero();
  JointVector integral = JointVector::Zero();  // the servos' integral action (rad)

  Impl(const ArmModel& m, const Phantom* p, const PhysicsOptions& o) : model(m), phantom(p), options(o) {
    disable_bullet_profiler();
    detail::register_phantom_collision(dispatcher);
    const double w_dt = 2.0 * 3.14159265358979323846 * options.servo_frequency_hz * options.dt_s;
    kp = w_dt * w_dt;
    kd = std::min(1.0, 2.0 * options.servo_damping_ratio * w_dt);
    world.setGravity(btVector3(0, 0, -options.gravity_m_s2));
    btContactSolverInfo& info = world.getSolverInfo();
    info.m_numIterations = options.solver_iterations;
    info.m_jointFeedbackInJointFrame = true;  // wrench about the joint pivot, in child axes

    const int n = static_cast<int>(model.bodies.size());
    body = std::make_unique<btMultiBody>(n, model.base.mass_kg, diagonal_inertia(model.base.inertia), true, false);
    btTransform base_tr;
    base_tr.setIdentity();
    base_tr.setOrigin(bt(model.base.com));
    body->setBaseWorldTransform(base_tr);
    for (int i = 0; i < n; ++i) {
      const ArmBody& b = model.bodies[i];
      const Vec3 parent_com = i == 0 ? model.base.com : model.bodies[i - 1].com;
      const btQuaternion rot_parent_to_this = bt(b.joint_in_parent.q.inverse());
      const btVector3 parent_com_to_pivot = bt(b.joint_in_parent.p - parent_com);
      const btVector3 pivot_to_com = bt(b.com);
      if (b.revolute) {
        body->setupRevolute(i, b.mass_kg, diagonal_inertia(b.inertia), i - 1, rot_parent_to_this, bt(b.axis),
                            parent_com_to_pivot, pivot_to_com, true);
        lower[i] = b.lower_rad;
        upper[i] = b.upper_rad;
      } else {
        body->setupFixed(i, b.mass_kg, diagonal_inertia(b.inertia), i - 1, rot_parent_to_this, parent_com_to_pivot,
                         pivot_to_com);
      }
    }
    body->finalizeMultiDof();
    body->setLinearDamping(0);
    body->setAngularDamping(0);
    body->setHasSelfCollision(false);
    body->setCanSleep(false);
    body->setUseGyroTerm(true);
    world.addMultiBody(body.get());
    response.body = body.get();
    world.set_own_dynamics(!options.bullet_joint_feedback && ArmResponse::describes(*body));

    // Every link gets a collider (a motor on a link without one is never
    // solved); only the probe's meets anything: a sphere at the tip.
    for (int i = 0; i < n; ++i) {
      auto col = std::make_unique<btMultiBodyLinkCollider>(body.get(), i);
      int group = 0, mask = 0;
      if (i == model.probe_index()) {
        auto compound = std::make_unique<btCompoundShape>();
        auto sphere = std::make_unique<btSphereShape>(model.tip_radius_m);
        btTransform local;
        local.setIdentity();
        local.setOrigin(bt(model.tip_center_in_probe - model.bodies[i].com));
        compound->addChildShape(local, sphere.get());
        col->setCollisionShape(compound.get());
        shapes.push_back(std::move(sphere));
        shapes.push_back(std::move(compound));
        group = kTipGroup;
        mask = kSkinGroup;
        col->setFriction(1.0);  // friction coefficients multiply: the skin's μ is the contact's
      } else {
        auto sphere = std::make_unique<btSphereShape>(0.005);
        col->setCollisionShape(sphere.get());
        shapes.push_back(std::move(sphere));
      }
      world.addCollisionObject(col.get(), group, mask);
      if (i == model.probe_index()) world.set_tip(col.get());
      body->getLink(i).m_collider = col.get();
      colliders.push_back(std::move(col));
    }
    if (options.bullet_joint_feedback) body->getLink(model.probe_index()).m_jointFeedback = &feedback;
    tree_omega.resize(n + 1);
    tree_v.resize(n + 1);

    for (int i = 0; i < 6; ++i) {
      const ArmBody& b = model.bodies[i];
      if (options.bullet_joint_feedback) {
        auto motor = std::make_unique<btMultiBodyJointMotor>(body.get(), i, 0.0, b.effort_nm * options.dt_s);
        motor->setRhsClamp(b.velocity_rad_s);
        servos.push_back(std::move(motor));
      } else {
        auto servo = std::make_unique<JointServo>(body.get(), i, b.effort_nm * options.dt_s, response);
        servo->setRhsClamp(b.velocity_rad_s);
        servos.push_back(std::move(servo));
      }
      world.addMultiBodyConstraint(servos.back().get());
    }

    if (phantom) {
      skin_shape = std::make_unique<detail::PhantomShape>(*phantom);
      btRigidBody::btRigidBodyConstructionInfo ci(0.0, nullptr, skin_shape.get());
      skin = std::make_unique<btRigidBody>(ci);
      skin->setFriction(phantom->friction_mu());
      world.addRigidBody(skin.get(), kSkinGroup, kTipGroup);
    }
  }

  ~Impl() {
    if (skin) world.removeRigidBody(skin.get());
    for (auto& m : servos) world.removeMultiBodyConstraint(m.get());
    for (auto& c : colliders) world.removeCollisionObject(c.get());
    world.removeMultiBody(body.get());
  }

  void update_transforms() {
    body->forwardKinematics(scratch_q, scratch_v);
    body->updateCollisionObjectWorldTransforms(scratch_q, scratch_v);
  }

  void set_servo(int i, double q, double qd) {
    if (options.bullet_joint_feedback) {
      auto* motor = static_cast<btMultiBodyJointMotor*>(servos[i].get());
      motor->setPositionTarget(q, kp);
      motor->setVelocityTarget(qd, kd);
    } else {
      auto* servo = static_cast<JointServo*>(servos[i].get());
      servo->setPositionTarget(q, kp);
      servo->setVelocityTarget(qd, kd);
    }
  }

  /// The probe's Newton–Euler equations over the last step (DESIGN.md: the
  /// sensor reads the wrench the tool applies to it). With F_p, M_p the
  /// parent's force and moment (about the sensor joint P) on the probe, mass m
  /// and inertia I about its centre of mass C, and the contact force F_c at X:
  ///   F_p = m·(a_C − g) − F_c,
  ///   M_p = I·α + ω × I·ω − (X − C) × F_c + (C − P) × F_p,
  /// a_C and α the changes of the probe's velocities over the step / dt (what
  /// the articulated-body pass and the constraint impulses did together),
  /// the geometry and ω at the start of the step, where the forces acted.
  void update_sensor_wrench() {
    const int p = model.probe_index();
    const double dt = options.dt_s;
    body->compTreeLinkVelocities(&tree_omega[0], &tree_v[0]);
    const btMatrix3x3& R_end = colliders[p]->getWorldTransform().getBasis();  // the link's frame after the step
    const btVector3 omega_W = R_end * tree_omega[p + 1], v_W = R_end * tree_v[p + 1];
    const btTransform& start = body->getLink(p).m_cachedWorldTransform;  // at the start of the step
    const btMatrix3x3& R = start.getBasis();
    const btVector3& C = start.getOrigin();
    const btVector3 I = body->getLinkInertia(p);
    btVector3 F_c(0, 0, 0), M_c(0, 0, 0);  // contact force on the tool, and its moment about C
    const btCollisionObject* tip = colliders[p].get();
    for (int i = 0; i < dispatcher.getNumManifolds(); ++i) {
      const btPersistentManifold* man = dispatcher.getManifoldByIndexInternal(i);
      const double sign = man->getBody0() == tip ? 1.0 : (man->getBody1() == tip ? -1.0 : 0.0);
      if (sign == 0.0) continue;
      for (int k = 0; k < man->getNumContacts(); ++k) {
        const btManifoldPoint& pt = man->getContactPoint(k);
        const btVector3 f =
            sign *
            (pt.m_normalWorldOnB * pt.m_appliedImpulse + pt.m_lateralFrictionDir1 * pt.m_appliedImpulseLateral1 +
             pt.m_lateralFrictionDir2 * pt.m_appliedImpulseLateral2) /
            dt;
        const btVector3& x = sign > 0 ? pt.getPositionWorldOnA() : pt.getPositionWorldOnB();
        F_c += f;
        M_c += (x - C).cross(f);
      }
    }
    const btVector3 a = (v_W - probe_v_W) / dt, alpha = (omega_W - probe_omega_W) / dt;
    const btVector3 F_p = body->getLinkMass(p) * (a - world.getGravity()) - F_c;
    const btVector3 P = C - R * bt(model.bodies[p].com);
    const btVector3 M_p = detail::world_inertia_times(R, I, alpha) +
                          probe_omega_W.cross(detail::world_inertia_times(R, I, probe_omega_W)) - M_c +
                          (C - P).cross(F_p);
    // The sensor reports the probe's wrench on it: the negative, in SS axes.
    const Mat3 R_SS_probe = model.R_probe_SS().transpose();
    wrench_SS.force = -(R_SS_probe * eig(F_p * R));
    wrench_SS.torque = -(R_SS_probe * eig(M_p * R));
    probe_omega_W = omega_W;
    probe_v_W = v_W;
  }

  btTransform body_frame(int i) const {
    // The link's cached transform is its centre-of-mass frame (same axes as the body frame).
    const btTransform& com_tr = body->getLink(i).m_cachedWorldTransform;
    btTransform local;
    local.setIdentity();
    local.setOrigin(-bt(model.bodies[i].com));
    return com_tr * local;
  }
};

ArmPhysics::ArmPhysics(const ArmModel& model, const Phantom* phantom, const PhysicsOptions& options)
    : impl_(std::make_unique<Impl>(model, phantom, options)) {
  reset(impl_->model.home_q);
}

ArmPhysics::~ArmPhysics() = default;

void ArmPhysics::reset(const JointVector& q) {
  Impl& m = *impl_;
  for (int i = 0; i < 6; ++i) {
    m.body->setJointPos(i, q[i]);
    m.body->setJointVel(i, 0.0);
  }
  m.body->clearForcesAndTorques();
  m.body->clearVelocities();
  m.update_transforms();
  m.integral.setZero();
  m.probe_omega_W.setZero();
  m.probe_v_W.setZero();
  m.wrench_SS = Wrench();
  set_motor_targets(q, JointVector::Zero());
}

void ArmPhysics::set_motor_targets(const JointVector& q, const JointVector& qd) {
  Impl& m = *impl_;
  for (int i = 0; i < 6; ++i) m.q_target[i] = std::clamp(q[i], m.lower[i], m.upper[i]);
  m.qd_target = qd;
}

void ArmPhysics::step() {
  Impl& m = *impl_;
  const double dt = m.options.dt_s;
  for (int i = 0; i < 6; ++i) {
    if (m.options.servo_integral_time_s > 0.0) {
      // Anti-windup: the integral only has to hold static loads (a few mrad).
      constexpr double kLimit = 0.005;
      m.integral[i] =
          std::clamp(m.integral[i] + dt / m.options.servo_integral_time_s * (m.q_target[i] - m.body->getJointPos(i)),
                     -kLimit, kLimit);
    }
    m.set_servo(i, m.q_target[i] + m.integral[i], m.qd_target[i]);
  }
  m.response.valid = false;  // the servo and contact rows recompute M⁻¹ at this step's configuration
  m.world.stepSimulation(dt, 0, dt);
  if (!m.options.bullet_joint_feedback) m.update_sensor_wrench();
}

JointVector ArmPhysics::q() const {
  JointVector q;
  for (int i = 0; i < 6; ++i) q[i] = impl_->body->getJointPos(i);
  return q;
}

JointVector ArmPhysics::qd() const {
  JointVector qd;
  for (int i = 0; i < 6; ++i) qd[i] = impl_->body->getJointVel(i);
  return qd;
}

JointVector ArmPhysics::motor_torques() const {
  JointVector t;
  for (int i = 0; i < 6; ++i) t[i] = impl_->servos[i]->getAppliedImpulse(0) / impl_->options.dt_s;
  return t;
}

Wrench ArmPhysics::sensor_wrench_SS() const {
  if (!impl_->options.bullet_joint_feedback) return impl_->wrench_SS;
  // The feedback is the wrench of the parent (flange side) on the probe; the
  // sensor reports the probe's wrench on it, i.e. the environment's on the tool.
  const Mat3 R_SS_probe = impl_->model.R_probe_SS().transpose();
  Wrench w;
  w.force = -(R_SS_probe * eig(impl_->feedback.m_reactionForces.m_topVec));
  w.torque = -(R_SS_probe * eig(impl_->feedback.m_reactionForces.m_bottomVec));
  return w;
}

ContactState ArmPhysics::contact() const {
  const Impl& m = *impl_;
  ContactState c;
  if (!m.phantom) return c;
  const btCollisionObject* tip = m.colliders[m.model.probe_index()].get();
  for (int i = 0; i < m.dispatcher.getNumManifolds(); ++i) {
    const btPersistentManifold* man = m.dispatcher.getManifoldByIndexInternal(i);
    if (man->getNumContacts() == 0) continue;
    const double sign = man->getBody0() == tip ? 1.0 : (man->getBody1() == tip ? -1.0 : 0.0);
    if (sign == 0.0) continue;
    const btManifoldPoint& pt = man->getContactPoint(0);
    const double dt = m.options.dt_s;
    // The normal on B points from B to A; impulses act on A along it.
    const Vec3 n_on_tool = sign * eig(pt.m_normalWorldOnB);
    c.in_contact = true;
    c.normal_RB = n_on_tool;
    c.point_RB = sign > 0 ? eig(pt.getPositionWorldOnB()) : eig(pt.getPositionWorldOnA());
    c.penetration_m = std::max(0.0, -static_cast<double>(pt.getDistance()));
    c.normal_force_n = pt.m_appliedImpulse / dt;
    c.tangential_force_RB = sign *
                            (eig(pt.m_lateralFrictionDir1) * pt.m_appliedImpulseLateral1 +
                             eig(pt.m_lateralFrictionDir2) * pt.m_appliedImpulseLateral2) /
                            dt;
  }
  return c;
}

Pose ArmPhysics::probe_pose_RB() const {
  const btTransform tr = impl_->body_frame(impl_->model.probe_index());
  Pose p;
  p.p = eig(tr.getOrigin());
  p.q = eig(tr.getRotation()).normalized();
  return p;
}

const ArmModel& ArmPhysics::model() const { return impl_->model; }
double ArmPhysics::dt() const { return impl_->options.dt_s; }

}  // namespace hrcscan::sim
