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

#include "sim/detail/phantom_collision.hpp"

namespace hrcscan::sim {
namespace {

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

// The arm's joint-space inverse mass matrix M⁻¹(q) at the start of a step,
// computed once per step for the six servo rows (see JointServo) and the
// probe's contact rows (see ArmSolver), with the joints' world axes z_j and
// pivots p_j it is built from. From the
// same link frames, masses and diagonal inertias Bullet integrates. M by the
// composite-rigid-body algorithm (Featherstone, Rigid Body Dynamics
// Algorithms, §6.2) in world coordinates about the origin O: going up from the
// probe, the composite of the bodies below joint j has mass m, first moment h
// and inertia I_O about O; joint j's unit motion is the twist s_j = (z_j,
// p_j × z_j), its composite's momentum (L_O, P) = (I_O·z_j + h × v_j,
// m·v_j − h × z_j) with v_j = p_j × z_j, and M_ij = z_i·L_O + v_i·P for i ≤ j.
// Bullet's own answer per row is one articulated-body pass.
struct ArmResponse {
  btMultiBody* body = nullptr;
  bool valid = false;
  Eigen::Matrix<double, 6, 6> M_inv = Eigen::Matrix<double, 6, 6>::Zero();
  btVector3 z[6], pivot[6];  // joint j's world axis and a point on it

  void update() {
    double M[6][6] = {};  // upper triangle
    btVector3 v[6];
    for (int j = 0; j < 6; ++j) {
      const btMultibodyLink& link = body->getLink(j);
      const btTransform& tr = link.m_cachedWorldTransform;
      z[j] = tr.getBasis() * link.m_axes[0].m_topVec;
      pivot[j] = tr.getOrigin() - tr.getBasis() * link.m_dVector;
      v[j] = pivot[j].cross(z[j]);
    }
    double m = 0.0;
    btVector3 h(0, 0, 0);
    btMatrix3x3 I_O(0, 0, 0, 0, 0, 0, 0, 0, 0);
    for (int k = body->getNumLinks() - 1; k >= 0; --k) {
      const btTransform& tr = body->getLink(k).m_cachedWorldTransform;
      const btMatrix3x3& R = tr.getBasis();
      const btVector3& c = tr.getOrigin();
      const double mk = body->getLinkMass(k);
      const btMatrix3x3 I_c = R.scaled(body->getLinkInertia(k)).timesTranspose(R);  // R·diag(I)·Rᵀ
      const double cc = c.dot(c);
      I_O += I_c + btMatrix3x3(mk * (cc - c.x() * c.x()), -mk * c.x() * c.y(), -mk * c.x() * c.z(),
                               -mk * c.y() * c.x(), mk * (cc - c.y() * c.y()), -mk * c.y() * c.z(),
                               -mk * c.z() * c.x(), -mk * c.z() * c.y(), mk * (cc - c.z() * c.z()));
      h += mk * c;
      m += mk;
      if (k >= 6) continue;  // the probe's fixed joint: no column
      const btVector3 L = I_O * z[k] + h.cross(v[k]);
      const btVector3 P = m * v[k] - h.cross(z[k]);
      for (int i = 0; i <= k; ++i) M[i][k] = z[i].dot(L) + v[i].dot(P);
    }
    // Cholesky M = L·Lᵀ, then M⁻¹ = L⁻ᵀ·L⁻¹.
    double L[6][6] = {}, Linv[6][6] = {};
    for (int j = 0; j < 6; ++j) {
      double d = M[j][j];
      for (int q = 0; q < j; ++q) d -= L[j][q] * L[j][q];
      L[j][j] = std::sqrt(d);
      for (int i = j + 1; i < 6; ++i) {
        double x = M[j][i];
        for (int q = 0; q < j; ++q) x -= L[i][q] * L[j][q];
        L[i][j] = x / L[j][j];
      }
    }
    for (int j = 0; j < 6; ++j) {
      Linv[j][j] = 1.0 / L[j][j];
      for (int i = j + 1; i < 6; ++i) {
        double x = 0.0;
        for (int q = j; q < i; ++q) x -= L[i][q] * Linv[q][j];
        Linv[i][j] = x / L[i][i];
      }
    }
    for (int i = 0; i < 6; ++i)
      for (int j = i; j < 6; ++j) {
        double x = 0.0;
        for (int q = j; q < 6; ++q) x += Linv[q][i] * Linv[q][j];
        M_inv(i, j) = M_inv(j, i) = x;
      }
    valid = true;
  }

  /// The joint accelerations the arm's gravity, velocities and joint torques
  /// give it, q̈ = M⁻¹·(τ − b(q, q̇)), with the bias b by the recursive
  /// Newton–Euler equations (Featherstone §5.3) in world coordinates at the
  /// links' centres of mass: what Bullet's articulated-body pass computes for
  /// this serial chain on a fixed base (gyroscopic term on, no damping), to
  /// rounding, for a sixth of its cost. Needs update() at this configuration.
  void joint_accelerations(const btVector3& gravity, double qdd[6]) const {
    const int n = body->getNumLinks();
    btVector3 omega(0, 0, 0), v(0, 0, 0), alpha(0, 0, 0), a(0, 0, 0);  // the parent's, at its centre of mass
    btVector3 c_parent = body->getBasePos();
    btVector3 F[kMaxLinks], N[kMaxLinks], r[kMaxLinks], p[kMaxLinks];  // per link: force, moment, pivot → COM, pivot
    for (int i = 0; i < n; ++i) {
      const btMultibodyLink& link = body->getLink(i);
      const btTransform& tr = link.m_cachedWorldTransform;
      const btVector3& c = tr.getOrigin();
      p[i] = i < 6 ? pivot[i] : c - tr.getBasis() * link.m_dVector;
      r[i] = c - p[i];
      const btVector3 d = p[i] - c_parent;
      const btVector3 a_pivot = a + alpha.cross(d) + omega.cross(omega.cross(d));
      const btVector3 v_pivot = v + omega.cross(d);
      if (link.m_jointType == btMultibodyLink::eRevolute) {
        const btVector3 w_joint = z[i] * body->getJointVel(i);
        alpha += omega.cross(w_joint);
        omega += w_joint;
      }
      v = v_pivot + omega.cross(r[i]);
      a = a_pivot + alpha.cross(r[i]) + omega.cross(omega.cross(r[i]));
      const btMatrix3x3& R = tr.getBasis();
      const btVector3 I = body->getLinkInertia(i);
      const auto inertia_times = [&](const btVector3& x) {
        const btVector3 l = x * R;  // Rᵀ·x
        return R * btVector3(I.x() * l.x(), I.y() * l.y(), I.z() * l.z());
      };
      F[i] = body->getLinkMass(i) * (a - gravity) - body->getLinkForce(i);
      N[i] = inertia_times(alpha) + omega.cross(inertia_times(omega)) - body->getLinkTorque(i);
      c_parent = c;
    }
    double tau[6] = {};
    btVector3 f(0, 0, 0), m(0, 0, 0);  // the child's joint force and moment about its pivot
    for (int i = n - 1; i >= 0; --i) {
      const btVector3 m_i = N[i] + r[i].cross(F[i]) + m + (i + 1 < n ? (p[i + 1] - p[i]).cross(f) : btVector3(0, 0, 0));
      f = F[i] + f;
      m = m_i;
      const btMultibodyLink& link = body->getLink(i);
      if (link.m_jointType == btMultibodyLink::eRevolute)
        tau[link.m_dofOffset] = body->getJointTorque(i) - z[i].dot(m);
    }
    for (int i = 0; i < 6; ++i) {
      double x = 0.0;
      for (int k = 0; k < 6; ++k) x += M_inv(i, k) * tau[k];
      qdd[i] = x;
    }
  }

  /// Whether joint_accelerations describes `b`: a fixed base, a serial chain
  /// (each link's parent the one before) of six revolute joints and fixed
  /// ones after them, no damping, the gyroscopic term on.
  static bool describes(const btMultiBody& b) {
    if (!b.hasFixedBase() || b.getNumDofs() != 6 || b.getNumLinks() > kMaxLinks || !b.getUseGyroTerm() ||
        b.getLinearDamping() != 0 || b.getAngularDamping() != 0)
      return false;
    for (int i = 0; i < b.getNumLinks(); ++i) {
      const btMultibodyLink& link = b.getLink(i);
      if (link.m_parent != i - 1) return false;
      const auto expected = i < 6 ? btMultibodyLink::eRevolute : btMultibodyLink::eFixed;
      if (link.m_jointType != expected || (i < 6 && link.m_dofOffset != i)) return false;
    }
    return true;
  }

  static constexpr int kMaxLinks = 8;
};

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
// which this file no longer uses (see sensor_wrench_SS).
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
    row.m_deltaVelAindex = m_bodyA->getCompanionId();
    if (row.m_deltaVelAindex < 0) {
      row.m_deltaVelAindex = data.m_deltaVelocities.size();
      m_bodyA->setCompanionId(row.m_deltaVelAindex);
      data.m_deltaVelocities.resize(data.m_deltaVelocities.size() + ndof);
    }
    row.m_jacAindex = data.m_jacobians.size();
    row.m_deltaVelBindex = -1;
    row.m_jacBindex = -1;
    data.m_jacobians.resize(data.m_jacobians.size() + ndof);
    data.m_deltaVelocitiesUnitImpulse.resize(data.m_deltaVelocitiesUnitImpulse.size() + ndof);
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
    int& vel_index = arm_is_a ? row.m_deltaVelAindex : row.m_deltaVelBindex;
    int& jac_index = arm_is_a ? row.m_jacAindex : row.m_jacBindex;
    vel_index = arm->getCompanionId();
    if (vel_index < 0) {
      vel_index = m_data.m_deltaVelocities.size();
      arm->setCompanionId(vel_index);
      m_data.m_deltaVelocities.resize(m_data.m_deltaVelocities.size() + ndof);
    }
    jac_index = m_data.m_jacobians.size();
    m_data.m_jacobians.resize(m_data.m_jacobians.size() + ndof);
    m_data.m_deltaVelocitiesUnitImpulse.resize(m_data.m_deltaVelocitiesUnitImpulse.size() + ndof);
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
    const btScalar d = denom + btScalar(0) + cfm;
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
  btMultiBodyJointFeedback feedback;  // the reference path only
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
        body->setupFixed(i, b.mass_kg, diagonal_inertia(b.inertia), i - 1, rot_parent_to_this,
                         parent_com_to_pivot, pivot_to_com);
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
    const auto inertia_times = [&](const btVector3& x) {
      const btVector3 l = x * R;  // Rᵀ·x
      return R * btVector3(I.x() * l.x(), I.y() * l.y(), I.z() * l.z());
    };
    btVector3 F_c(0, 0, 0), M_c(0, 0, 0);  // contact force on the tool, and its moment about C
    const btCollisionObject* tip = colliders[p].get();
    for (int i = 0; i < dispatcher.getNumManifolds(); ++i) {
      const btPersistentManifold* man = dispatcher.getManifoldByIndexInternal(i);
      const double sign = man->getBody0() == tip ? 1.0 : (man->getBody1() == tip ? -1.0 : 0.0);
      if (sign == 0.0) continue;
      for (int k = 0; k < man->getNumContacts(); ++k) {
        const btManifoldPoint& pt = man->getContactPoint(k);
        const btVector3 f = sign *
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
    const btVector3 M_p = inertia_times(alpha) + probe_omega_W.cross(inertia_times(probe_omega_W)) - M_c + (C - P).cross(F_p);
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
      m.integral[i] = std::clamp(
          m.integral[i] + dt / m.options.servo_integral_time_s * (m.q_target[i] - m.body->getJointPos(i)),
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
    c.tangential_force_RB = sign * (eig(pt.m_lateralFrictionDir1) * pt.m_appliedImpulseLateral1 +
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

Vec3 ArmPhysics::tip_center_RB() const {
  const Pose p = probe_pose_RB();
  return p.p + p.q * impl_->model.tip_center_in_probe;
}

Pose ArmPhysics::tcp_pose_RB() const {
  const Pose p = probe_pose_RB();
  Pose out;
  out.p = p.p + p.q * impl_->model.tcp_in_probe.p;
  out.q = (p.q * impl_->model.tcp_in_probe.q).normalized();
  return out;
}

const ArmModel& ArmPhysics::model() const { return impl_->model; }
double ArmPhysics::dt() const { return impl_->options.dt_s; }

}  // namespace hrcscan::sim
