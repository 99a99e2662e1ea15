#pragma once
// Internal (includes Bullet; included by sim/arm_physics.cpp only): the arm's
// constraint rows built with ArmResponse's M⁻¹ — the joint servos and the
// probe's contact with the skin — where Bullet would run an articulated-body
// pass per row.

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include "sim/detail/arm_response.hpp"

namespace hrcscan::sim::detail {

/// A row's slots on `body` in the solver's arrays, as Bullet's rows take them: the body's
/// delta velocities (once per body and solve, through its companion id) and the row's
/// Jacobian and unit-impulse response (6 + dofs entries each, filled by the caller).
inline void take_row_slots(btMultiBody* body, btMultiBodyJacobianData& data, int& vel_index, int& jac_index) {
  const int ndof = 6 + body->getNumDofs();
  vel_index = body->getCompanionId();
  if (vel_index < 0) {
    vel_index = data.m_deltaVelocities.size();
    body->setCompanionId(vel_index);
    data.m_deltaVelocities.resize(data.m_deltaVelocities.size() + ndof);
  }
  jac_index = data.m_jacobians.size();
  data.m_jacobians.resize(data.m_jacobians.size() + ndof);
  data.m_deltaVelocitiesUnitImpulse.resize(data.m_deltaVelocitiesUnitImpulse.size() + ndof);
}

// One joint's position servo as one constraint row: the row of Bullet's
// btMultiBodyJointMotor (target joint velocity q̇ + kp·(q_d − q)/dt +
// kd·(q̇_d − q̇), clamped to ±rhs_clamp, impulse within ±max_impulse). The
// motor posts it between the link and its parent on the same body with an
// all-zero parent-side Jacobian, and Bullet finds each side's response to a
// unit impulse with an articulated-body pass (two per row per step, one of
// them empty) and adds the empty side's zeros in every solver iteration. Here
// the row sits on the child link against the solver's fixed body, and its
// response is column i of M⁻¹ (ArmResponse), shared by the six rows: the
// same row up to rounding. What the motor's parent side did carry is the
// reaction torque on the parent link, seen only by Bullet's joint feedback,
// which the fast path no longer uses (see ArmPhysics::sensor_wrench_SS).
class JointServo final : public btMultiBodyConstraint {
 public:
  JointServo(btMultiBody* body, int link, btScalar max_impulse, ArmResponse& response)
      : btMultiBodyConstraint(body, nullptr, link, -1, 1, true, MULTIBODY_CONSTRAINT_1DOF_JOINT_MOTOR),
        response_(response) {
    m_maxAppliedImpulse = max_impulse;
  }
  void setPositionTarget(btScalar q, btScalar kp) {
    q_target_ = q;
    kp_ = kp;
  }
  void setVelocityTarget(btScalar qd, btScalar kd) {
    qd_target_ = qd;
    kd_ = kd;
  }
  void setRhsClamp(btScalar clamp) { rhs_clamp_ = clamp; }

  void finalizeMultiDof() override {
    allocateJacobiansMultiDof();
    jacobianA(0)[6 + m_bodyA->getLink(m_linkA).m_dofOffset] = 1;
    m_numDofsFinalized = m_jacSizeBoth;
  }
  int getIslandIdA() const override {
    const btMultiBodyLinkCollider* col = m_bodyA->getLink(m_linkA).m_collider;
    return col ? col->getIslandTag() : -1;
  }
  int getIslandIdB() const override { return getIslandIdA(); }
  void debugDraw(btIDebugDraw*) override {}

  void createConstraintRows(btMultiBodyConstraintArray& rows, btMultiBodyJacobianData& data,
                            const btContactSolverInfo& info) override {
    if (m_numDofsFinalized != m_jacSizeBoth) finalizeMultiDof();
    if (!response_.valid) response_.update();
    btMultiBodySolverConstraint& row = rows.expandNonInitializing();
    const btScalar q = m_bodyA->getJointPos(m_linkA);
    const btScalar qd = m_bodyA->getJointVel(m_linkA);
    // The motor's target, term for term (its erp is 1).
    const btScalar position_term = erp_ * (q_target_ - q) / info.m_timeStep;
    const btScalar velocity_error = qd_target_ - qd;
    btScalar target = kp_ * position_term + qd + kd_ * velocity_error;
    if (target > rhs_clamp_) target = rhs_clamp_;
    if (target < -rhs_clamp_) target = -rhs_clamp_;

    // The row as btMultiBodyConstraint::fillMultiBodyConstraint makes it for
    // a one-body row with this Jacobian (a unit entry at the joint's dof).
    const int ndof = 6 + m_bodyA->getNumDofs();
    const int dof = m_bodyA->getLink(m_linkA).m_dofOffset;
    row.m_multiBodyA = m_bodyA;
    row.m_linkA = m_linkA;
    row.m_multiBodyB = nullptr;
    row.m_linkB = -1;
    row.m_solverBodyIdA = data.m_fixedBodyId;
    row.m_solverBodyIdB = data.m_fixedBodyId;
    take_row_slots(m_bodyA, data, row.m_deltaVelAindex, row.m_jacAindex);
    row.m_deltaVelBindex = -1;
    row.m_jacBindex = -1;
    btScalar* jac = &data.m_jacobians[row.m_jacAindex];
    btScalar* response = &data.m_deltaVelocitiesUnitImpulse[row.m_jacAindex];
    for (int i = 0; i < ndof; ++i) jac[i] = response[i] = 0;
    jac[6 + dof] = 1;
    for (int i = 0; i < 6; ++i) response[6 + i] = response_.M_inv(i, dof);
    const btScalar d = response[6 + dof];
    row.m_jacDiagABInv = d > SIMD_EPSILON ? 1 / d : 0;
    const btScalar rel_vel = m_bodyA->getVelocityVector()[6 + dof];
    row.m_rhs = (target - rel_vel) * row.m_jacDiagABInv;
    row.m_rhsPenetration = 0;
    row.m_cfm = 0;
    row.m_lowerLimit = -m_maxAppliedImpulse;
    row.m_upperLimit = m_maxAppliedImpulse;
    row.m_friction = 0;
    row.m_appliedImpulse = 0;
    row.m_appliedPushImpulse = 0;
    row.m_originalContactPoint = nullptr;
    row.m_overrideNumSolverIterations = -1;
    row.m_frictionIndex = -1;
    row.m_contactNormal1.setZero();
    row.m_contactNormal2.setZero();
    row.m_angularComponentA.setZero();
    row.m_angularComponentB.setZero();
    const btMultibodyLink& link = m_bodyA->getLink(m_linkA);
    row.m_relpos1CrossNormal = quatRotate(link.m_cachedWorldTransform.getRotation(), link.m_axes[0].m_topVec);
    row.m_relpos2CrossNormal.setZero();
    row.m_orgConstraint = this;
    row.m_orgDofIndex = 0;
  }

 private:
  ArmResponse& response_;
  btScalar q_target_ = 0, qd_target_ = 0, kp_ = 0, kd_ = 1, erp_ = 1;
  btScalar rhs_clamp_ = SIMD_INFINITY;
};

// Bullet's multibody solver with the probe's contact rows built here. Bullet
// builds each of a contact's three rows (normal and two friction directions)
// with a walk of the chain for its Jacobian and an articulated-body pass for
// the response to a unit impulse along it; here the Jacobian is
// J_j = d·(z_j × (x − p_j)) for each joint on the chain (d the row's
// direction, x the contact point) and the response M⁻¹·Jᵀ from the same
// ArmResponse as the servo rows: the same rows up to rounding. Everything
// else is Bullet 3.24's row, term for term (btMultiBodyConstraintSolver::
// setupMultiBodyContactConstraint and convertMultiBodyContact): the soft
// contact's cfm and erp from its stiffness and damping, the penetration and
// restitution terms, the friction directions from btPlaneSpace1 and their
// limits set from the normal row's impulse in each iteration (m_frictionIndex).
// Only what this arm meets takes this path: a fixed-base arm, a static body
// on the other side, no rolling or spinning friction, Bullet's default solver
// mode of a multibody world (two friction directions, no articulated warm
// starting, no friction-direction caching); anything else is Bullet's own.
class ArmSolver final : public btMultiBodyConstraintSolver {
 public:
  explicit ArmSolver(ArmResponse& response, bool own_rows) : response_(response), own_rows_(own_rows) {}

  void convertContacts(btPersistentManifold** manifolds, int count, const btContactSolverInfo& info) override {
    for (int i = 0; i < count; ++i) {
      btPersistentManifold* manifold = manifolds[i];
      if (own_rows_ && convert_arm_contact(manifold, info)) continue;
      const bool multibody = btMultiBodyLinkCollider::upcast(manifold->getBody0()) ||
                             btMultiBodyLinkCollider::upcast(manifold->getBody1());
      if (multibody)
        convertMultiBodyContact(manifold, info);
      else
        convertContact(manifold, info);
    }
    // The multibody constraints (the servo rows), as Bullet does after the contacts.
    btMultiBodyConstraintSolver::convertContacts(manifolds, 0, info);
  }

 private:
  struct Side {
    btMultiBody* body = nullptr;  // the arm's side, or null
    int link = -1;
    int solver_body = -1;  // the static side's solver body
  };

  bool convert_arm_contact(btPersistentManifold* manifold, const btContactSolverInfo& info) {
    constexpr int kNeeded = SOLVER_USE_2_FRICTION_DIRECTIONS;
    constexpr int kExcluded = SOLVER_USE_ARTICULATED_WARMSTARTING | SOLVER_ENABLE_FRICTION_DIRECTION_CACHING |
                              SOLVER_DISABLE_IMPLICIT_CONE_FRICTION;
    if ((info.m_solverMode & kNeeded) != kNeeded || (info.m_solverMode & kExcluded) != 0) return false;
    auto* obj0 = const_cast<btCollisionObject*>(manifold->getBody0());
    auto* obj1 = const_cast<btCollisionObject*>(manifold->getBody1());
    const btMultiBodyLinkCollider* link0 = btMultiBodyLinkCollider::upcast(obj0);
    const btMultiBodyLinkCollider* link1 = btMultiBodyLinkCollider::upcast(obj1);
    if ((link0 != nullptr) == (link1 != nullptr)) return false;
    const btMultiBodyLinkCollider* arm = link0 ? link0 : link1;
    if (arm->m_multiBody != response_.body || !arm->m_multiBody->hasFixedBase() || arm->m_link < 0) return false;
    for (int j = 0; j < manifold->getNumContacts(); ++j) {
      const btManifoldPoint& cp = manifold->getContactPoint(j);
      if (cp.m_combinedRollingFriction > 0 || cp.m_combinedSpinningFriction > 0) return false;
    }
    Side a, b;
    if (link0) {
      a.body = link0->m_multiBody;
      a.link = link0->m_link;
      b.solver_body = getOrInitSolverBody(*obj1, info.m_timeStep);
    } else {
      a.solver_body = getOrInitSolverBody(*obj0, info.m_timeStep);
      b.body = link1->m_multiBody;
      b.link = link1->m_link;
    }
    const int other = a.body ? b.solver_body : a.solver_body;
    if (m_tmpSolverBodyPool[other].m_originalBody != nullptr) return false;  // not static
    if (!response_.valid) response_.update();

    for (int j = 0; j < manifold->getNumContacts(); ++j) {
      btManifoldPoint& cp = manifold->getContactPoint(j);
      if (cp.getDistance() > manifold->getContactProcessingThreshold()) {
        cp.m_appliedImpulse = 0;
        cp.m_prevRHS = 0;
        continue;
      }
      const int normal_index = m_multiBodyNormalContactConstraints.size();
      btMultiBodySolverConstraint& normal = m_multiBodyNormalContactConstraints.expandNonInitializing();
      setup_row(normal, a, b, cp.m_normalWorldOnB, cp, info, false);
      normal.m_frictionIndex = m_multiBodyFrictionContactConstraints.size();
      btPlaneSpace1(cp.m_normalWorldOnB, cp.m_lateralFrictionDir1, cp.m_lateralFrictionDir2);
      cp.m_lateralFrictionDir1.normalize();
      cp.m_lateralFrictionDir2.normalize();
      for (btVector3* dir : {&cp.m_lateralFrictionDir1, &cp.m_lateralFrictionDir2}) {
        applyAnisotropicFriction(obj0, *dir, btCollisionObject::CF_ANISOTROPIC_FRICTION);
        applyAnisotropicFriction(obj1, *dir, btCollisionObject::CF_ANISOTROPIC_FRICTION);
        btMultiBodySolverConstraint& friction = m_multiBodyFrictionContactConstraints.expandNonInitializing();
        friction.m_frictionIndex = normal_index;
        setup_row(friction, a, b, *dir, cp, info, true);
      }
    }
    return true;
  }

  /// The arm side's Jacobian row for direction d at x (all 6 + dofs entries,
  /// the fixed base's six as Bullet fills them) and its response M⁻¹·Jᵀ.
  void arm_row(const btMultiBody* body, int link, const btVector3& x, const btVector3& d, btScalar* jac,
               btScalar* response) const {
    const btVector3 base = (x - body->getBasePos()).cross(d);
    jac[0] = base.x();
    jac[1] = base.y();
    jac[2] = base.z();
    jac[3] = d.x();
    jac[4] = d.y();
    jac[5] = d.z();
    double J[6] = {};
    for (int l = link; l >= 0; l = body->getParent(l)) {
      const btMultibodyLink& ln = body->getLink(l);
      if (ln.m_jointType == btMultibodyLink::eRevolute)
        J[ln.m_dofOffset] = d.dot(response_.z[ln.m_dofOffset].cross(x - response_.pivot[ln.m_dofOffset]));
    }
    for (int i = 0; i < 6; ++i) {
      jac[6 + i] = J[i];
      response[i] = 0;
      double r = 0.0;
      for (int k = 0; k < 6; ++k) r += response_.M_inv(i, k) * J[k];
      response[6 + i] = r;
    }
  }

  /// Bullet's setupMultiBodyContactConstraint for one side the arm, the other static.
  void setup_row(btMultiBodySolverConstraint& row, const Side& a, const Side& b, const btVector3& n,
                 btManifoldPoint& cp, const btContactSolverInfo& info, bool friction) {
    row.m_orgConstraint = nullptr;
    row.m_orgDofIndex = -1;
    row.m_overrideNumSolverIterations = -1;
    row.m_solverBodyIdA = a.solver_body;
    row.m_solverBodyIdB = b.solver_body;
    row.m_multiBodyA = a.body;
    row.m_linkA = a.link;
    row.m_multiBodyB = b.body;
    row.m_linkB = b.link;
    row.m_deltaVelAindex = row.m_jacAindex = row.m_deltaVelBindex = row.m_jacBindex = -1;
    row.m_originalContactPoint = &cp;

    // The row's softness: the contact's own cfm/erp if it has them, else from its
    // stiffness k and damping c (cfm = 1/(dt·k + c), erp = dt·k/(dt·k + c)).
    const btScalar inv_dt = btScalar(1) / info.m_timeStep;
    btScalar cfm = friction ? info.m_frictionCFM : info.m_globalCfm;
    btScalar erp = friction ? info.m_frictionERP : info.m_erp2;
    const int flags = cp.m_contactPointFlags;
    if (!friction && (flags & (BT_CONTACT_FLAG_HAS_CONTACT_CFM | BT_CONTACT_FLAG_HAS_CONTACT_ERP))) {
      if (flags & BT_CONTACT_FLAG_HAS_CONTACT_CFM) cfm = cp.m_contactCFM;
      if (flags & BT_CONTACT_FLAG_HAS_CONTACT_ERP) erp = cp.m_contactERP;
    } else if (!friction && (flags & BT_CONTACT_FLAG_CONTACT_STIFFNESS_DAMPING)) {
      btScalar denom = info.m_timeStep * cp.m_combinedContactStiffness1 + cp.m_combinedContactDamping1;
      if (denom < SIMD_EPSILON) denom = SIMD_EPSILON;
      cfm = btScalar(1) / denom;
      erp = (info.m_timeStep * cp.m_combinedContactStiffness1) / denom;
    }
    cfm *= inv_dt;

    // The arm's side: its Jacobian and response; the static side: nothing moves.
    const bool arm_is_a = a.body != nullptr;
    btMultiBody* arm = arm_is_a ? a.body : b.body;
    const int ndof = arm->getNumDofs() + 6;
    int& jac_index = arm_is_a ? row.m_jacAindex : row.m_jacBindex;
    take_row_slots(arm, m_data, arm_is_a ? row.m_deltaVelAindex : row.m_deltaVelBindex, jac_index);
    btScalar* jac = &m_data.m_jacobians[jac_index];
    btScalar* response = &m_data.m_deltaVelocitiesUnitImpulse[jac_index];
    const int link = arm_is_a ? a.link : b.link;
    const btVector3& x = arm_is_a ? cp.getPositionWorldOnA() : cp.getPositionWorldOnB();
    arm_row(arm, link, x, arm_is_a ? n : -n, jac, response);
    const btVector3& com = arm->getLink(link).m_cachedWorldTransform.getOrigin();
    const btSolverBody& fixed = m_tmpSolverBodyPool[arm_is_a ? b.solver_body : a.solver_body];
    const btVector3 rel_pos1 = cp.getPositionWorldOnA() - (arm_is_a ? com : fixed.getWorldTransform().getOrigin());
    const btVector3 rel_pos2 = cp.getPositionWorldOnB() - (arm_is_a ? fixed.getWorldTransform().getOrigin() : com);
    row.m_relpos1CrossNormal = rel_pos1.cross(n);
    row.m_contactNormal1 = n;
    row.m_relpos2CrossNormal = -rel_pos2.cross(n);
    row.m_contactNormal2 = -n;
    row.m_angularComponentA.setZero();
    row.m_angularComponentB.setZero();

    btScalar denom = 0;
    for (int i = 0; i < ndof; ++i) denom += jac[i] * response[i];
    const btScalar d = denom + cfm;  // the static side adds nothing
    row.m_jacDiagABInv = d > SIMD_EPSILON ? info.m_sor / d : btScalar(0);

    btScalar distance = 0;
    if (!friction)
      distance = cp.getDistance() + info.m_linearSlop;
    else if (cp.m_contactPointFlags & BT_CONTACT_FLAG_FRICTION_ANCHOR)
      distance = (cp.getPositionWorldOnA() - cp.getPositionWorldOnB()).dot(n);
    btScalar rel_vel = 0;
    const btScalar* v = arm->getVelocityVector();
    for (int i = 0; i < ndof; ++i) rel_vel += v[i] * jac[i];
    row.m_friction = cp.m_combinedFriction;
    btScalar restitution = 0;
    if (!friction) {
      restitution = restitutionCurve(rel_vel, cp.m_combinedRestitution, info.m_restitutionVelocityThreshold);
      if (restitution <= btScalar(0)) restitution = 0;
    }
    btScalar positional_error = 0;
    btScalar velocity_error = restitution - rel_vel;
    if (!friction && distance > 0)
      velocity_error -= distance / info.m_timeStep;
    else
      positional_error = -distance * erp / info.m_timeStep;
    const btScalar penetration_impulse = positional_error * row.m_jacDiagABInv;
    const btScalar velocity_impulse = velocity_error * row.m_jacDiagABInv;
    row.m_rhs = penetration_impulse + velocity_impulse;
    row.m_rhsPenetration = 0;
    row.m_lowerLimit = friction ? -row.m_friction : btScalar(0);
    row.m_upperLimit = friction ? row.m_friction : btScalar(1e10f);
    row.m_cfm = cfm * row.m_jacDiagABInv;
    row.m_appliedImpulse = 0;  // no articulated warm starting (Bullet's default)
    row.m_appliedPushImpulse = 0;
  }

  ArmResponse& response_;
  bool own_rows_;
};

}  // namespace hrcscan::sim::detail
