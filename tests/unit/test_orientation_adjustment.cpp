// Eqs. (42)–(49): the step turns tool Z towards −F_e by min(angle, θ_thresh)
// about V_cur × V_tar, only in contact.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/control/euler_angles.hpp"
#include "core/control/orientation_adjustment.hpp"

namespace hrcscan {
namespace {

constexpr double kDeg = M_PI / 180.0;

TEST(OrientationAdjustment, StepIsMinOfAngleAndThresholdAboutTheRightAxis) {
  OrientationConfig cfg;
  cfg.max_step_rad = 2.0 * kDeg;
  cfg.gain = 1.0;  // Eq. (45) literally
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 100; ++i) {
    OrientationAdjuster adj(cfg);
    // A pressing force (mostly −Z in SS) with a random tangential part.
    const Vec3 F(3.0 * u(rng), 3.0 * u(rng), -5.0 + u(rng));
    const Mat3 R = adj.step(F);
    const Vec3 v_tar = (-F).normalized();
    const double angle = std::acos(v_tar.z());
    const double expected_step = std::min(angle, cfg.max_step_rad);
    const Eigen::AngleAxisd aa(R);
    EXPECT_NEAR(aa.angle(), expected_step, 1e-9);
    // Axis: z × v_tar, normalised (independent of the implementation's Rodrigues).
    const Vec3 axis = Vec3::UnitZ().cross(v_tar).normalized();
    EXPECT_LT((aa.axis() - axis).norm(), 1e-9);
    // The new tool Z lies between the old one and −F_e, in their plane, turned by the step.
    const Vec3 z_new = R * Vec3::UnitZ();
    EXPECT_NEAR(std::atan2(z_new.cross(v_tar).norm(), z_new.dot(v_tar)), angle - expected_step, 1e-9);
  }
}

TEST(OrientationAdjustment, LoopGainTurnsThatFractionOfTheAngleBelowTheThreshold) {
  OrientationConfig cfg;
  cfg.max_step_rad = 2.0 * kDeg;
  cfg.gain = 0.25;
  const double angles_deg[] = {1.0, 4.0, 7.9, 8.1, 20.0};
  for (const double a : angles_deg) {
    OrientationAdjuster adj(cfg);
    const Vec3 v_tar(std::sin(a * kDeg), 0.0, std::cos(a * kDeg));  // −F_e tilted by a about +y
    const Eigen::AngleAxisd aa(adj.step(-5.0 * v_tar));
    EXPECT_NEAR(aa.angle(), std::min(0.25 * a, 2.0) * kDeg, 1e-12) << a;
    EXPECT_NEAR(aa.axis().y(), 1.0, 1e-12);
    EXPECT_NEAR(adj.misalignment(), a * kDeg, 1e-12);
  }
  // A first-order loop: with perfect tracking the angle decays by (1 − gain) per tick.
  OrientationAdjuster adj(cfg);
  double angle = 6.0 * kDeg;
  for (int k = 0; k < 5; ++k) {
    const Vec3 v_tar(std::sin(angle), 0.0, std::cos(angle));
    angle -= Eigen::AngleAxisd(adj.step(-5.0 * v_tar)).angle();
    EXPECT_NEAR(angle, 6.0 * kDeg * std::pow(0.75, k + 1), 1e-12);
  }
}

TEST(OrientationAdjustment, NoTurnOutOfContactAndHysteresis) {
  OrientationConfig cfg;
  cfg.contact_on_n = 1.5;
  cfg.contact_off_n = 0.75;
  OrientationAdjuster adj(cfg);
  const Vec3 tilted = Vec3(0.3, 0.0, -1.0).normalized();
  EXPECT_TRUE(adj.step(1.2 * tilted).isIdentity());  // below on-threshold: not in contact
  EXPECT_FALSE(adj.in_contact());
  EXPECT_FALSE(adj.step(2.0 * tilted).isIdentity());  // enters contact
  EXPECT_TRUE(adj.in_contact());
  EXPECT_FALSE(adj.step(1.0 * tilted).isIdentity());  // between thresholds: stays in contact
  EXPECT_TRUE(adj.in_contact());
  EXPECT_TRUE(adj.step(0.5 * tilted).isIdentity());  // below off-threshold: leaves
  EXPECT_FALSE(adj.in_contact());
}

TEST(OrientationAdjustment, AlignedForceTurnsNothing) {
  OrientationAdjuster adj(OrientationConfig{});
  EXPECT_TRUE(adj.step(Vec3(0, 0, -5)).isApprox(Mat3::Identity(), 1e-15));
}

TEST(OrientationAdjustment, RodriguesMatchesEigenAngleAxis) {
  const Vec3 axis = Vec3(0.3, -0.4, 0.5).normalized();
  EXPECT_TRUE(rodrigues(axis, 0.7).isApprox(Eigen::AngleAxisd(0.7, axis).toRotationMatrix(), 1e-14));
}

TEST(EulerAngles, Eq49RoundTripsZyx) {
  const EulerZyx e{0.3, -0.5, 1.1};
  const Mat3 R = matrix_from_euler_zyx(e);
  const EulerZyx back = euler_zyx_from_matrix(R);
  EXPECT_NEAR(back.roll, e.roll, 1e-12);
  EXPECT_NEAR(back.pitch, e.pitch, 1e-12);
  EXPECT_NEAR(back.yaw, e.yaw, 1e-12);
  // Independent check of the formula: R = Rz(yaw)Ry(pitch)Rx(roll), r31 = −sin(pitch).
  EXPECT_NEAR(R(2, 0), -std::sin(e.pitch), 1e-15);
}

}  // namespace
}  // namespace hrcscan
