// The load's inertial force predicted from the controller's own targets: the
// second difference of the centre of gravity's positions, against closed forms.

#include <gtest/gtest.h>

#include <cmath>

#include "core/control/inertia_compensation.hpp"

namespace hrcscan {
namespace {

constexpr double kT = 0.02;

InertiaCompensationConfig config(int delay) {
  InertiaCompensationConfig c;
  c.enabled = true;
  c.delay_ticks = delay;
  c.tcp_in_SS_m = Vec3(0, 0, 0.12);
  c.gravity_m_s2 = 9.81;
  return c;
}

LoadParameters load() {
  LoadParameters l;
  l.gravity_n = 4.905;  // 0.5 kg
  l.com_SS = Vec3(0.004, -0.002, 0.05);
  return l;
}

TEST(InertiaCompensation, ConstantAccelerationOfATranslatingToolIsMassTimesA) {
  const Vec3 a(0.7, -0.3, 1.1), v0(0.02, 0.01, -0.03), p0(0.45, 0.1, 0.3);
  const Quat q(Eigen::AngleAxisd(0.4, Vec3(1, 2, 3).normalized()));
  InertiaCompensator c(config(1), load(), kT);
  EXPECT_EQ(c.force_SS(q.toRotationMatrix()), Vec3::Zero());  // nothing known yet
  for (int k = 0; k < 5; ++k) {
    const double t = k * kT;
    c.push_target({p0 + v0 * t + 0.5 * a * t * t, q});
  }
  EXPECT_LT((c.cog_acceleration_RB() - a).norm(), 1e-9);  // a quadratic's second difference is exact
  const Mat3 R = q.toRotationMatrix();
  EXPECT_LT((c.force_SS(R) - 0.5 * (R.transpose() * a)).norm(), 1e-9);
}

TEST(InertiaCompensation, TurningAboutTheTipMovesTheCentreOfGravityOnACircle) {
  // Constant rate ω about RB's x through the TCP: the CoG (offset r from the TCP)
  // runs on a circle; the second difference of three points δ = ωT apart is
  // −2(1 − cos δ)/T² times the radius vector at the middle one.
  const double w = 0.8;
  const Vec3 tcp(0.45, 0.0, 0.3);
  const Quat q0(0, 1, 0, 0);  // tool down
  const LoadParameters l = load();
  const Vec3 r_RE = l.com_SS - Vec3(0, 0, 0.12);
  InertiaCompensator c(config(1), l, kT);
  for (int k = 0; k < 4; ++k) c.push_target({tcp, Quat(Eigen::AngleAxisd(w * k * kT, Vec3::UnitX())) * q0});
  // Newest first: targets 3, 2, 1; delay 1 uses targets 3, 2, 1 with 2 in the middle.
  const Vec3 middle = Quat(Eigen::AngleAxisd(w * 2 * kT, Vec3::UnitX())) * q0 * r_RE;
  Vec3 radial = middle;
  radial.x() = 0.0;  // the part perpendicular to the axis
  const Vec3 expected = -2.0 * (1.0 - std::cos(w * kT)) / (kT * kT) * radial;
  EXPECT_LT((c.cog_acceleration_RB() - expected).norm(), 1e-9);
  EXPECT_NEAR(c.cog_acceleration_RB().norm(), w * w * radial.norm(), 1e-3 * w * w * radial.norm());  // ≈ ω²r
}

TEST(InertiaCompensation, DelayUsesOlderTargets) {
  // With delay 2 the estimate after target n equals the delay-1 estimate after target n−1.
  InertiaCompensator d1(config(1), load(), kT), d2(config(2), load(), kT);
  Pose p;
  p.q = Quat::Identity();
  for (int k = 0; k < 7; ++k) {
    p.p = Vec3(0.01 * k * k * k, 0.002 * k, -0.003 * k * k);
    d2.push_target(p);
    const Vec3 late = d2.cog_acceleration_RB();
    if (k >= 3) {
      EXPECT_LT((late - d1.cog_acceleration_RB()).norm(), 1e-9) << k;
    }
    d1.push_target(p);
  }
  d2.reset();
  EXPECT_EQ(d2.cog_acceleration_RB(), Vec3::Zero());
}

TEST(InertiaCompensation, DisabledAddsNothing) {
  InertiaCompensationConfig off = config(1);
  off.enabled = false;
  InertiaCompensator c(off, load(), kT);
  for (int k = 0; k < 5; ++k) c.push_target({Vec3(0.01 * k * k, 0, 0), Quat::Identity()});
  EXPECT_EQ(c.force_SS(Mat3::Identity()), Vec3::Zero());
}

}  // namespace
}  // namespace hrcscan
