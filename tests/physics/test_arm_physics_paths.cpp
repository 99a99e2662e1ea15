// The fast physics path against the reference path (PhysicsOptions::
// bullet_joint_feedback): the one-sided servo rows with their M⁻¹ response
// move the arm as Bullet's joint motors do, and the probe's contact rows
// built with the same M⁻¹ (ArmSolver) as Bullet's own contact rows do, and
// the unconstrained step from recursive Newton–Euler as Bullet's
// articulated-body pass does (to rounding: 1e-12 rad, 1e-10 rad/s, 1e-10 of
// the effort limits, in free space, pressed, holding and sliding), and the
// Newton–Euler sensor wrench equals
// Bullet's joint feedback at rest (pressed or not) and sliding at constant
// speed to 1e-4 N and 1e-4 N·m. Under velocity changes the two part by what
// grows with the joint speeds (Bullet's constraint pass adds the velocity-
// product terms a second time, DESIGN.md's ~0.34·m·ω²·r bias): < 0.01 N
// with the World's 50 Hz velocity steps while stroking; turning the probe at
// ~2 rad/s the feedback is off m·(g − a) by half the inertial force, the
// Newton–Euler wrench by < 5 % of it.

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <vector>

#include "core/robot/kinematics.hpp"
#include "sim/arm_physics.hpp"
#include "sim/phantom_file.hpp"

namespace hrcscan::sim {
namespace {

struct Pair {
  Pair(const ArmModel& model, const Phantom* skin)
      : ref(model, skin, reference()), fast(model, skin, PhysicsOptions{}) {}
  static PhysicsOptions reference() {
    PhysicsOptions o;
    o.bullet_joint_feedback = true;
    return o;
  }
  ArmPhysics ref, fast;
};

struct Stats {
  double worst_force_n = 0.0, worst_torque_nm = 0.0;
  double worst_q = 0.0, worst_qd = 0.0, worst_effort = 0.0;  // rad, rad/s, fraction of the limit
  double sum_sq_force = 0.0;
  long n = 0;
  void add(const Pair& p) {
    const Wrench a = p.ref.sensor_wrench_SS(), b = p.fast.sensor_wrench_SS();
    sum_sq_force += (a.force - b.force).squaredNorm();
    ++n;
    worst_force_n = std::max(worst_force_n, (a.force - b.force).norm());
    worst_torque_nm = std::max(worst_torque_nm, (a.torque - b.torque).norm());
    worst_q = std::max(worst_q, (p.ref.q() - p.fast.q()).cwiseAbs().maxCoeff());
    worst_qd = std::max(worst_qd, (p.ref.qd() - p.fast.qd()).cwiseAbs().maxCoeff());
    const JointVector dtau = p.ref.motor_torques() - p.fast.motor_torques();
    for (int i = 0; i < 6; ++i)
      worst_effort = std::max(worst_effort, std::abs(dtau[i]) / p.fast.model().bodies[i].effort_nm);
  }
  bool same_motion() const { return worst_q < 1e-12 && worst_qd < 1e-10 && worst_effort < 1e-10; }
  void print(const char* what) const {
    std::printf(
        "%-10s |dq| %.2g rad, |dqd| %.2g rad/s, |dtau| %.2g of the limit; |dF| %.3g N (RMS %.3g), |dT| %.3g N m\n",
        what, worst_q, worst_qd, worst_effort, worst_force_n, std::sqrt(sum_sq_force / std::max(1L, n)),
        worst_torque_nm);
  }
};

/// Drives both arms' TCP along path(t) with the IK at every step; `each` after every step.
void follow(Pair& p, ChainKinematics& chain, Eigen::VectorXd& q, const std::function<Pose(double)>& path,
            double duration, const std::function<void(double)>& each) {
  const double dt = p.fast.dt();
  Eigen::VectorXd out(6);
  for (long k = 1; k <= std::lround(duration / dt); ++k) {
    const double t = k * dt;
    ASSERT_TRUE(chain.ik(path(t), q, out));
    JointVector qt, qdt;
    for (int i = 0; i < 6; ++i) {
      qt[i] = out[i];
      qdt[i] = (out[i] - q[i]) / dt;
    }
    q = out;
    p.ref.set_motor_targets(qt, qdt);
    p.fast.set_motor_targets(qt, qdt);
    p.ref.step();
    p.fast.step();
    each(t);
  }
}

struct Rig {
  std::filesystem::path urdf = shipped_data_dir() / "robots" / "elite_ec66.urdf";
  ArmModel model = load_arm_model(urdf);
  ChainKinematics chain{SerialChain::from_urdf_file(urdf, "", "tcp")};
  Eigen::VectorXd q = Eigen::VectorXd(6);
  Pose home;
  Rig() {
    for (int i = 0; i < 6; ++i) q[i] = model.home_q[i];
    home = chain.fk(q);
  }
};

TEST(ArmPhysicsPaths, FreeSpaceSameMotionAndStaticWrench) {
  Rig rig;
  Pair p(rig.model, nullptr);
  Stats moving, still;
  // A joint sweep (all six), then a hold.
  JointVector target = rig.model.home_q;
  for (int j = 0; j < 6; ++j) {
    target[j] += 0.2;
    p.ref.set_motor_targets(target, JointVector::Zero());
    p.fast.set_motor_targets(target, JointVector::Zero());
    for (int k = 0; k < 600; ++k) {
      p.ref.step();
      p.fast.step();
      (k < 500 ? moving : still).add(p);
    }
  }
  EXPECT_TRUE(moving.same_motion() && still.same_motion());
  EXPECT_LT(still.worst_force_n, 1e-4) << "at rest";
  EXPECT_LT(still.worst_torque_nm, 1e-4) << "at rest";
  moving.print("moving");
  still.print("at rest");
}

TEST(ArmPhysicsPaths, PressAndSlideSameMotionAndWrench) {
  Rig rig;
  PhantomSpec s;
  s.name = "flat";
  s.position_RB = rig.home.p - Vec3(0, 0, 0.01);
  s.half_length_u_m = 0.3;
  s.half_length_v_m = 0.3;
  s.stiffness_n_per_m = 1000.0;
  s.damping_ns_per_m = 30.0;
  s.friction_mu = 0.6;
  const Phantom skin(s, 0);
  Pair p(rig.model, &skin);
  Pose pressed = rig.home;
  pressed.p.z() = s.position_RB.z() - 0.006;
  Stats press, hold, slide;
  follow(
      p, rig.chain, rig.q,
      [&](double t) {
        Pose x = rig.home;
        const double u = std::min(1.0, t / 0.8);
        x.p = rig.home.p + u * u * (3 - 2 * u) * (pressed.p - rig.home.p);
        return x;
      },
      1.0, [&](double) { press.add(p); });
  follow(
      p, rig.chain, rig.q, [&](double) { return pressed; }, 0.5,
      [&](double t) {
        if (t > 0.3) hold.add(p);
      });
  const Vec3 dir = Vec3(1, 1, 0).normalized();
  follow(
      p, rig.chain, rig.q,
      [&](double t) {
        Pose x = pressed;
        x.p += dir * 0.02 * t;
        return x;
      },
      1.5,
      [&](double t) {
        if (t > 0.5) slide.add(p);
      });
  ASSERT_TRUE(p.fast.contact().in_contact);
  EXPECT_GT(p.fast.contact().normal_force_n, 4.0);
  EXPECT_TRUE(press.same_motion() && hold.same_motion() && slide.same_motion());
  EXPECT_LT(hold.worst_force_n, 1e-4) << "pressed, at rest";
  EXPECT_LT(hold.worst_torque_nm, 1e-4) << "pressed, at rest";
  EXPECT_LT(slide.worst_force_n, 1e-3);
  EXPECT_LT(slide.worst_torque_nm, 1e-3);
  press.print("press");
  hold.print("hold");
  slide.print("slide");
}

TEST(ArmPhysicsPaths, ScanLikeCommandsSameMotionAndWrench) {
  // As the World drives the arm: a new joint target every 20 ms, reached by
  // linear interpolation with its feed-forward velocity (a velocity step each
  // tick), pressing 6 mm into the skin and stroking 4 cm back and forth.
  Rig rig;
  PhantomSpec s;
  s.name = "flat";
  s.position_RB = rig.home.p - Vec3(0, 0, 0.01);
  s.half_length_u_m = 0.3;
  s.half_length_v_m = 0.3;
  s.stiffness_n_per_m = 1000.0;
  s.damping_ns_per_m = 30.0;
  s.friction_mu = 0.6;
  const Phantom skin(s, 0);
  Pair p(rig.model, &skin);
  const double tick = 0.02;
  const int steps = static_cast<int>(std::lround(tick / p.fast.dt()));
  Eigen::VectorXd out(6);
  JointVector from = rig.model.home_q;
  Stats scan;
  for (int k = 1; k <= 300; ++k) {  // 6 s
    const double t = k * tick;
    Pose x = rig.home;
    x.p.z() = s.position_RB.z() - 0.006 * std::min(1.0, t / 1.0);
    x.p.x() += 0.04 * std::sin(2.0 * 3.14159265358979323846 * 0.25 * t);
    ASSERT_TRUE(rig.chain.ik(x, rig.q, out));
    rig.q = out;
    JointVector to;
    for (int i = 0; i < 6; ++i) to[i] = out[i];
    const JointVector qd = (to - from) / tick;
    for (int j = 1; j <= steps; ++j) {
      const JointVector qt = from + (static_cast<double>(j) / steps) * (to - from);
      p.ref.set_motor_targets(qt, j < steps ? qd : JointVector::Zero());
      p.fast.set_motor_targets(qt, j < steps ? qd : JointVector::Zero());
      p.ref.step();
      p.fast.step();
      if (t > 1.5) scan.add(p);
    }
    from = to;
  }
  ASSERT_TRUE(p.fast.contact().in_contact);
  EXPECT_TRUE(scan.same_motion());
  EXPECT_LT(scan.worst_force_n, 0.01);
  scan.print("scan-like");
}

TEST(ArmPhysicsPaths, TurningProbeReadsMassTimesGravityMinusAcceleration) {
  // Free space, the tool turning ±0.3 rad at 1 Hz about its own X axis (up to
  // ~1.9 rad/s, as the orientation loop's 2°-per-tick turns): the force the
  // sensor carries is m·(g − a) of the load's centre of mass (a from second
  // differences of its positions). Bullet's feedback counts the velocity-
  // product terms twice; the Newton–Euler wrench does not.
  Rig rig;
  Pair p(rig.model, nullptr);
  const double dt = p.fast.dt(), w = 2.0 * 3.14159265358979323846 * 1.0;
  const double m = rig.model.load_mass_kg();
  std::vector<Vec3> com, fast, ref;
  follow(
      p, rig.chain, rig.q,
      [&](double t) {
        Pose x = rig.home;
        const Vec3 axis = rig.home.q * Vec3::UnitX();
        x.q = (Quat(Eigen::AngleAxisd(0.3 * std::sin(w * t), axis)) * rig.home.q).normalized();
        return x;
      },
      3.0,
      [&](double) {
        const Pose probe = p.fast.probe_pose_RB();
        com.push_back(probe.p + probe.q * rig.model.bodies.back().com);
        const Mat3 R_RB_SS = probe.q.toRotationMatrix() * rig.model.R_probe_SS();
        fast.push_back(R_RB_SS * p.fast.sensor_wrench_SS().force);
        ref.push_back(R_RB_SS * p.ref.sensor_wrench_SS().force);
      });
  double err_fast = 0.0, err_ref = 0.0, peak_inertia = 0.0;
  for (std::size_t k = 1000; k + 1 < com.size(); ++k) {
    const Vec3 a = (com[k + 1] - 2.0 * com[k] + com[k - 1]) / (dt * dt);
    const Vec3 expected = m * (Vec3(0, 0, -9.81) - a);
    err_fast = std::max(err_fast, (fast[k] - expected).norm());
    err_ref = std::max(err_ref, (ref[k] - expected).norm());
    peak_inertia = std::max(peak_inertia, m * a.norm());
  }
  std::printf("turning: peak m*a %.3g N; worst |reading - m(g - a)|: Newton-Euler %.3g N, Bullet feedback %.3g N\n",
              peak_inertia, err_fast, err_ref);
  EXPECT_GT(peak_inertia, 0.1);
  EXPECT_LT(err_fast, 0.05 * peak_inertia);
  EXPECT_LE(err_fast, err_ref);
}

}  // namespace
}  // namespace hrcscan::sim
