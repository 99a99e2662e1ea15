// Friction compensation opposes the motion (a documented departure from Eq. 25's
// sign(F_ex) form), and the sliding velocity comes from the pose's time stamps.

#include <gtest/gtest.h>

#include <cmath>

#include "controller_fixture.hpp"
#include "core/control/friction_compensation.hpp"

namespace hrcscan {
namespace {

TEST(FrictionDirection, AnotherTangentialForceLargerThanFrictionKeepsItsPhysicalValue) {
  const FrictionCompensator comp(FrictionCompensationConfig{}, 0.5);
  // Moving +x under 4 N normal: friction is −2 N; the reading +1 N means +3 N of other force.
  // Eq. (25)'s sgn(F_ex)(|F_ex| − μ|F_ez|cos φ) would give −1 N.
  EXPECT_NEAR(comp.compensate(Vec3(1.0, 0.0, -4.0), Vec3(0.01, 0, 0)).x(), 3.0, 1e-12);
  // The same along y, moving −y: friction +2 N, reading −0.5 N → −2.5 N of other force.
  EXPECT_NEAR(comp.compensate(Vec3(0.0, -0.5, -4.0), Vec3(0, -0.01, 0)).y(), -2.5, 1e-12);
}

TEST(FrictionDirection, IdenticalToEq25WhereTheReadingOpposesTheMotion) {
  const double mu = 0.6;
  const FrictionCompensator comp(FrictionCompensationConfig{}, mu);
  for (double heading : {0.2, 1.0, 2.0, 3.0, -2.5, -1.2, -0.4}) {
    const Vec3 v(0.02 * std::cos(heading), 0.02 * std::sin(heading), 0.0);
    const double c = std::cos(heading), s = std::sin(heading);
    // Friction and a little more force against the motion: sgn(F) = −sgn(v) on both axes.
    const Vec3 F(-(mu * 5.0 + 0.7) * c, -(mu * 5.0 + 0.3) * s, -5.0);
    auto sgn = [](double x) { return (x > 0.0) - (x < 0.0); };
    const double eq25_x = sgn(F.x()) * (std::abs(F.x()) - std::abs(mu * c * F.z()));
    const double eq25_y = sgn(F.y()) * (std::abs(F.y()) - std::abs(mu * s * F.z()));
    const Vec3 out = comp.compensate(F, v);
    EXPECT_NEAR(out.x(), eq25_x, 1e-12) << heading;
    EXPECT_NEAR(out.y(), eq25_y, 1e-12) << heading;
  }
}

TEST(FrictionDirection, OnlyAPressingNormalForceRubs) {
  const FrictionCompensator comp(FrictionCompensationConfig{}, 0.6);
  // F_ez > 0 pulls the tool off the surface (in free space: inertia or noise): no friction.
  const Vec3 F(0.2, -0.1, 1.5);
  EXPECT_EQ(comp.compensate(F, Vec3(0.05, 0, 0)), F);
}

// A tool sliding along +x at 50 mm/s reading pure Coulomb friction: the compensated
// tangential force is zero on every tick, also when the monitor repeats a frame
// (same pose, same stamp) and when the frames' spacing jitters.
TEST(FrictionDirection, VelocityFromStampsSurvivesRepeatedAndJitteredFrames) {
  ControllerConfig cfg;
  cfg.ft_filter.type = FtFilterType::kNone;
  cfg.orientation.enabled = false;
  Parameters params;
  params.friction.mu_k = 0.6;
  HybridController c(cfg, params);
  const double v = 0.05, Fn = -5.0;
  // In RE (tool down: RE x = RB x), friction on the tool is −μ|F_n| along the motion.
  const Vec3 F(-0.6 * 5.0, 0.0, Fn);
  double stamp = 0.0;
  Pose pose = test::start_pose();
  for (int k = 0; k < 40; ++k) {
    const double t = 0.02 * k;
    // Every 4th tick repeats the previous frame; otherwise a frame 0 or 4 ms old (jitter).
    if (k == 0 || k % 4 != 0) stamp = t - (k % 2 ? 0.004 : 0.0);
    pose.p.x() = 0.45 + v * stamp;
    ControllerInput in = test::make_input(t, pose, F);
    in.tcp_stamp = stamp;
    const ControllerOutput out = c.step(in, 0.02);
    ASSERT_EQ(out.safety, SafetyReason::kOk) << k;
    if (k >= 2) {
      EXPECT_NEAR(out.external_SS.force.x(), 0.0, 1e-9) << "tick " << k;
    }
  }
}

}  // namespace
}  // namespace hrcscan
