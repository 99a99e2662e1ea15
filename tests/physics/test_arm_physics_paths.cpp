// The fast physics path against the reference path (PhysicsOptions::
// bullet_joint_feedback): the one-sided servo rows move the arm exactly as
// Bullet's joint motors do (bit for bit), and the Newton–Euler sensor wrench
// equals Bullet's joint feedback, statically to 1e-4 N and 1e-4 N·m, and while
// pressing and sliding on a skin to within the feedback's own velocity bias.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>

#include "core/robot/kinematics.hpp"
#include "sim/arm_physics.hpp"
#include "sim/phantom_file.hpp"

namespace hrcscan::sim {
namespace {

bool same_bits(const JointVector& a, const JointVector& b) { return std::memcmp(a.data(), b.data(), sizeof(double) * 6) == 0; }

struct Pair {
  Pair(const ArmModel& model, const Phantom* skin) : ref(model, skin, reference()), fast(model, skin, PhysicsOptions{}) {}
  static PhysicsOptions reference() {
    PhysicsOptions o;
    o.bullet_joint_feedback = true;
    return o;
  }
  ArmPhysics ref, fast;
};

struct Stats {
  double worst_force_n = 0.0, worst_torque_nm = 0.0;
  long steps = 0;
  bool same_motion = true;
  void add(const Pair& p) {
    const Wrench a = p.ref.sensor_wrench_SS(), b = p.fast.sensor_wrench_SS();
    worst_force_n = std::max(worst_force_n, (a.force - b.force).norm());
    worst_torque_nm = std::max(worst_torque_nm, (a.torque - b.torque).norm());
    same_motion = same_motion && same_bits(p.ref.q(), p.fast.q()) && same_bits(p.ref.qd(), p.fast.qd()) &&
                  same_bits(p.ref.motor_torques(), p.fast.motor_torques());
    ++steps;
  }
};

/// Drives both arms' TCP along path(t) with the IK at every step; `each` after every step.
void follow(Pair& p, const SerialChain& chain, Eigen::VectorXd& q, const std::function<Pose(double)>& path,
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
  SerialChain chain = SerialChain::from_urdf_file(urdf, "", "tcp");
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
  EXPECT_TRUE(moving.same_motion && still.same_motion);
  EXPECT_LT(still.worst_force_n, 1e-4) << "at rest";
  EXPECT_LT(still.worst_torque_nm, 1e-4) << "at rest";
  RecordProperty("moving_worst_force_n", std::to_string(moving.worst_force_n));
  std::printf("free space: moving worst |dF| %.3g N |dT| %.3g N m; at rest %.3g N %.3g N m\n", moving.worst_force_n,
              moving.worst_torque_nm, still.worst_force_n, still.worst_torque_nm);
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
  follow(p, rig.chain, rig.q, [&](double t) {
    Pose x = rig.home;
    const double u = std::min(1.0, t / 0.8);
    x.p = rig.home.p + u * u * (3 - 2 * u) * (pressed.p - rig.home.p);
    return x;
  }, 1.0, [&](double) { press.add(p); });
  follow(p, rig.chain, rig.q, [&](double) { return pressed; }, 0.5, [&](double t) {
    if (t > 0.3) hold.add(p);
  });
  const Vec3 dir = Vec3(1, 1, 0).normalized();
  follow(p, rig.chain, rig.q, [&](double t) {
    Pose x = pressed;
    x.p += dir * 0.02 * t;
    return x;
  }, 1.5, [&](double t) {
    if (t > 0.5) slide.add(p);
  });
  ASSERT_TRUE(p.fast.contact().in_contact);
  EXPECT_GT(p.fast.contact().normal_force_n, 4.0);
  EXPECT_TRUE(press.same_motion && hold.same_motion && slide.same_motion);
  EXPECT_LT(hold.worst_force_n, 1e-4) << "pressed, at rest";
  EXPECT_LT(hold.worst_torque_nm, 1e-4) << "pressed, at rest";
  EXPECT_LT(slide.worst_force_n, 1e-3);
  EXPECT_LT(slide.worst_torque_nm, 1e-3);
  std::printf("press %.3g N %.3g N m; hold %.3g N %.3g N m; slide %.3g N %.3g N m\n", press.worst_force_n,
              press.worst_torque_nm, hold.worst_force_n, hold.worst_torque_nm, slide.worst_force_n,
              slide.worst_torque_nm);
}

}  // namespace
}  // namespace hrcscan::sim
