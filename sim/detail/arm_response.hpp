#pragma once
// Internal (includes Bullet; included by sim/arm_physics.cpp only, the one
// translation unit that steps the arm): the arm's joint-space dynamics at the
// start of a physics step, from the link frames Bullet integrates.

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <Eigen/Core>

#include <cmath>

namespace hrcscan::sim::detail {

/// I_W·x for a body of diagonal inertia I (in its own axes) whose axes are R in the world:
/// R·diag(I)·Rᵀ·x.
inline btVector3 world_inertia_times(const btMatrix3x3& R, const btVector3& I, const btVector3& x) {
  const btVector3 l = x * R;  // Rᵀ·x
  return R * btVector3(I.x() * l.x(), I.y() * l.y(), I.z() * l.z());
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
      I_O += I_c + btMatrix3x3(mk * (cc - c.x() * c.x()), -mk * c.x() * c.y(), -mk * c.x() * c.z(), -mk * c.y() * c.x(),
                               mk * (cc - c.y() * c.y()), -mk * c.y() * c.z(), -mk * c.z() * c.x(), -mk * c.z() * c.y(),
                               mk * (cc - c.z() * c.z()));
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
      F[i] = body->getLinkMass(i) * (a - gravity) - body->getLinkForce(i);
      N[i] = world_inertia_times(R, I, alpha) + omega.cross(world_inertia_times(R, I, omega)) - body->getLinkTorque(i);
      c_parent = c;
    }
    double tau[6] = {};
    btVector3 f(0, 0, 0), m(0, 0, 0);  // the child's joint force and moment about its pivot
    for (int i = n - 1; i >= 0; --i) {
      const btVector3 m_i = N[i] + r[i].cross(F[i]) + m + (i + 1 < n ? (p[i + 1] - p[i]).cross(f) : btVector3(0, 0, 0));
      f = F[i] + f;
      m = m_i;
      const btMultibodyLink& link = body->getLink(i);
      if (link.m_jointType == btMultibodyLink::eRevolute) tau[link.m_dofOffset] = body->getJointTorque(i) - z[i].dot(m);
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

}  // namespace hrcscan::sim::detail
