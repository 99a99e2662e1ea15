// The hybrid combination, Eqs. (38)–(41), (48): every sign and frame.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "controller_fixture.hpp"

namespace hrcscan {
namespace {

using test::make_input;
using test::start_pose;
constexpr double kDt = 0.02;

ControllerConfig plain_config() {
  ControllerConfig c;
  c.ft_filter.type = FtFilterType::kNone;
  return c;
}

TEST(HybridController, FreeSpaceApproachMovesAlongToolZTowardsTheSurface) {
  HybridController c(plain_config(), Parameters{});
  const ControllerOutput out = c.step(make_input(0.0, start_pose()), kDt);
  // Tool Z points down (−Z of RB): the guarded approach moves along +tool Z = downwards.
  EXPECT_NEAR(out.cmd_RB.p.z(), 0.30 - c.config().force.max_approach_speed_m_s * kDt, 1e-15);
  // Eq. (37) as the paper writes it (no approach limit): +k_p·|f_d|/b.
  ControllerConfig paper = plain_config();
  paper.force.max_approach_speed_m_s = 0.0;
  HybridController p(paper, Parameters{});
  EXPECT_NEAR(p.step(make_input(0.0, start_pose()), kDt).cmd_RB.p.z(), 0.30 - 0.08 * 5.0 / 100.0 * kDt, 1e-15);
  EXPECT_NEAR(out.cmd_RB.p.x(), 0.45, 1e-15);
  EXPECT_EQ(out.desired_force_n, -5.0);
  EXPECT_FALSE(out.in_contact);
}

// At the touch the F/T filter restarts from the tick's force (reseed_filter_at_touch):
// the approach's ramp, 1 N a tick, reads some 3 N late behind the 2 Hz low-pass, and the
// law would go on pressing on that; reseeded, F_e at the touch is the reading itself,
// and the ticks after it filter on from there. The extreme record along f_d (the tick's
// end on a rising touch) is what ends the approach, and where the filter restarts.
TEST(HybridController, AtTheTouchTheFilterRestartsFromTheTicksForce) {
  auto run = [](bool reseed, bool extremes) {
    ControllerConfig cfg;  // the default 2 Hz low-pass
    cfg.force.reseed_filter_at_touch = reseed;
    HybridController c(cfg, Parameters{});
    std::vector<ControllerOutput> outs;
    for (int k = 0; k < 12; ++k) {
      ControllerInput in = make_input(k * kDt, start_pose(), Vec3(0, 0, -1.0 * k));  // pressing k N
      if (extremes) {
        in.ft_force_min_SS = Vec3(0, 0, -1.0 * k - 0.6);  // the tick's last record
        in.ft_force_max_SS = Vec3(0, 0, -1.0 * k + 0.6);
      }
      outs.push_back(c.step(in, kDt));
    }
    return outs;
  };
  const auto lagged = run(false, false), reseeded = run(true, false), on_end = run(true, true);
  const auto touch_tick = [](const std::vector<ControllerOutput>& o) {
    return std::find_if(o.begin(), o.end(), [](const ControllerOutput& x) { return x.brake; }) - o.begin();
  };
  ASSERT_EQ(touch_tick(lagged), 5);  // the mean passes contact_on_n (4.5 N) at 5 N
  ASSERT_EQ(touch_tick(reseeded), 5);
  ASSERT_EQ(touch_tick(on_end), 4);  // a 4 N mean, but its end at 4.6 N: a tick earlier
  EXPECT_LT(lagged[5].external_SS.force.z(), -1.0);
  EXPECT_GT(lagged[5].external_SS.force.z(), -3.5);  // ~3 N behind the ramp
  EXPECT_DOUBLE_EQ(reseeded[5].external_SS.force.z(), -5.0);
  EXPECT_DOUBLE_EQ(on_end[4].external_SS.force.z(), -4.6);  // from the tick's end, where the arm stops
  for (int k = 0; k < 5; ++k) EXPECT_DOUBLE_EQ(reseeded[k].external_SS.force.z(), lagged[k].external_SS.force.z());
  // After the touch: filtered on from the reseeded state, nearer the reading than before.
  EXPECT_LT(std::abs(reseeded[6].external_SS.force.z() + 6.0), std::abs(lagged[6].external_SS.force.z() + 6.0));
}

TEST(HybridController, PressingHarderThanDesiredBacksOff) {
  HybridController c(plain_config(), Parameters{});
  const ControllerOutput out = c.step(make_input(0.0, start_pose(), Vec3(0, 0, -8.0)), kDt);
  EXPECT_GT(out.cmd_RB.p.z(), 0.30);  // |f_e| > |f_d|: retreat (upwards in RB)
}

TEST(HybridController, OperatorStrokeAlongTbXMovesToolAlongReY) {
  HybridController c(plain_config(), Parameters{});
  HapticSample h;
  h.button = true;
  c.step(make_input(0.0, start_pose(), Vec3(0, 0, -5.0), h), kDt);
  const Pose p0 = start_pose();
  h.p_TB.x() = 0.001;
  const ControllerOutput out = c.step(make_input(0.02, p0, Vec3(0, 0, -5.0), h), kDt);
  // R_RE_TB·S·(1 mm, 0, 0) = (0, 4 mm, 0) in RE; RE y = −y of RB when the tool points down.
  const Vec3 d_RB = out.cmd_RB.p - p0.p;
  const Vec3 d_RE = p0.q.conjugate() * d_RB;
  EXPECT_NEAR(d_RE.y(), 0.004, 1e-9);
  EXPECT_NEAR(d_RB.y(), -0.004, 1e-9);
  EXPECT_NEAR(d_RE.x(), 0.0, 1e-9);
}

TEST(HybridController, StylusMotionAlongTbYNeverDrivesToolZ) {
  // λ' of Eq. (39): operator increments along RE z are dropped; force control owns Z.
  HybridController a(plain_config(), Parameters{});
  HybridController b(plain_config(), Parameters{});
  HapticSample still, moving;
  still.button = moving.button = true;
  a.step(make_input(0.0, start_pose(), Vec3(0, 0, -5.0), still), kDt);
  b.step(make_input(0.0, start_pose(), Vec3(0, 0, -5.0), moving), kDt);
  moving.p_TB.y() = 0.002;  // TB y → RE −z
  const auto oa = a.step(make_input(0.02, start_pose(), Vec3(0, 0, -5.0), still), kDt);
  const auto ob = b.step(make_input(0.02, start_pose(), Vec3(0, 0, -5.0), moving), kDt);
  EXPECT_NEAR((oa.cmd_RB.p - ob.cmd_RB.p).norm(), 0.0, 1e-15);
}

TEST(HybridController, TangentialForceYields) {
  Parameters p;
  p.friction.mu_k = 0.0;
  HybridController c(plain_config(), p);
  // The environment pushes the tool along +x of SS/RE: the XY admittance gives way along +x of RE.
  const ControllerOutput out = c.step(make_input(0.0, start_pose(), Vec3(2.0, 0.0, -5.0)), kDt);
  const Vec3 d_RE = start_pose().q.conjugate() * (out.cmd_RB.p - start_pose().p);
  EXPECT_GT(d_RE.x(), 0.0);
  // b ė + k e = F backward Euler, first step: e = dt F / b / (1 + dt k / b).
  EXPECT_NEAR(d_RE.x(), kDt * 2.0 / 200.0 / (1 + kDt * 500.0 / 200.0), 1e-12);
}

TEST(HybridController, TurnsTowardsTheSurfaceNormalInContact) {
  Parameters p;
  p.friction.mu_k = 0.0;
  HybridController c(plain_config(), p);
  // A surface tilted about RB's y: its inward normal n (into the surface) in RB; the reaction is −|F|·n.
  const Vec3 n_RB = Vec3(std::sin(0.2), 0.0, -std::cos(0.2));
  Pose pose = start_pose();
  double angle = 0.0;
  for (int k = 0; k < 200; ++k) {
    const Vec3 F_SS = pose.q.conjugate() * (-5.0 * n_RB);
    const ControllerOutput out = c.step(make_input(k * kDt, pose, F_SS), kDt);
    ASSERT_EQ(out.safety, SafetyReason::kOk);
    pose.q = out.cmd_RB.q;  // perfect tracking of the orientation
    const Vec3 z = pose.q * Vec3::UnitZ();
    angle = std::acos(std::clamp(z.dot(n_RB), -1.0, 1.0));
  }
  EXPECT_LT(angle, 1e-9);  // tool Z aligned with the inward normal
}

TEST(HybridController, OrientationCanFollowItsOwnFasterFilter) {
  // A slow force filter for the force loop, a faster one for the direction: the
  // force loop sees the slow F_e, the tool turns with the fast one.
  Parameters p;
  p.friction.mu_k = 0.0;
  ControllerConfig shared = plain_config();
  shared.ft_filter = {FtFilterType::kLowPass, 0.5, 10};
  shared.orientation.max_step_rad = 10.0 * M_PI / 180.0;
  shared.orientation.gain = 1.0;  // Eq. (45) literally: the whole angle below θ_thresh
  ControllerConfig own = shared;
  own.orientation.own_filter = true;
  own.orientation.filter = {FtFilterType::kNone, 1.0, 1};
  HybridController a(shared, p), b(own, p);
  const Pose pose = start_pose();
  // Contact from the first tick (the filters start primed), then the force tilts by 0.04 rad
  // (below the safety layer's 3° per tick).
  const Vec3 straight(0, 0, -5.0), tilted(5.0 * std::sin(0.04), 0, -5.0 * std::cos(0.04));
  a.step(make_input(0.0, pose, straight), kDt);
  b.step(make_input(0.0, pose, straight), kDt);
  const ControllerOutput oa = a.step(make_input(kDt, pose, tilted), kDt);
  const ControllerOutput ob = b.step(make_input(kDt, pose, tilted), kDt);
  EXPECT_EQ(oa.external_SS.force, ob.external_SS.force);  // the force loop's F_e is the same
  const auto turned = [&](const ControllerOutput& o) {
    return Eigen::AngleAxisd(pose.q.conjugate() * o.cmd_RB.q).angle();
  };
  EXPECT_NEAR(turned(ob), 0.04, 1e-9);  // the unfiltered direction, all of it (below θ_thresh)
  const double alpha = kDt / (1.0 / (2.0 * M_PI * 0.5) + kDt);
  const Vec3 slow = straight + alpha * (tilted - straight);
  EXPECT_NEAR(turned(oa), std::atan2(std::abs(slow.x()), -slow.z()), 1e-9);  // the slow F_e's direction
}

TEST(HybridController, OrientationTurnDependsOnTheForceNotOnTheMeasuredPose) {
  // The turn is Eq. (45) of the force in SS, applied to the previous target (Eq. 48):
  // a measured pose that lags or is stale (a late monitor frame) changes nothing.
  Parameters p;
  p.friction.mu_k = 0.0;
  ControllerConfig cfg = plain_config();
  HybridController a(cfg, p), b(cfg, p);
  const Pose upright = start_pose();
  Pose lagging = upright;
  lagging.q = Quat(Eigen::AngleAxisd(0.02, Vec3::UnitY())) * upright.q;  // 1.1° off
  const Vec3 F_SS(5.0 * std::sin(0.08), 0.0, -5.0 * std::cos(0.08));
  a.step(make_input(0.0, upright, F_SS), kDt);
  b.step(make_input(0.0, upright, F_SS), kDt);
  const ControllerOutput oa = a.step(make_input(kDt, upright, F_SS), kDt);
  const ControllerOutput ob = b.step(make_input(kDt, lagging, F_SS), kDt);
  ASSERT_EQ(oa.safety, SafetyReason::kOk);
  ASSERT_EQ(ob.safety, SafetyReason::kOk);
  EXPECT_LT(oa.cmd_RB.q.angularDistance(ob.cmd_RB.q), 1e-12);
  // Two turns of gain·angle (0.2·0.08 rad) about the same axis.
  EXPECT_NEAR(oa.cmd_RB.q.angularDistance(upright.q), 2 * 0.2 * 0.08, 1e-12);
}

TEST(HybridController, TeleoperationOnlyUsesEq2AndEq4) {
  ControllerConfig cfg = plain_config();
  cfg.mode = ControlMode::kTeleoperation;
  HybridController c(cfg, Parameters{});
  HapticSample h;
  h.button = true;
  c.step(make_input(0.0, start_pose(), Vec3::Zero(), h), kDt);
  h.p_TB = Vec3(0.0005, 0.0005, 0.0);
  h.q_TB_TT = Quat(Eigen::AngleAxisd(0.01, Vec3::UnitX()));
  const ControllerOutput out = c.step(make_input(0.02, start_pose(), Vec3(0, 0, -3.0), h), kDt);
  const Vec3 expected_d = cfg.teleoperation.R_RB_TB * Vec3(0.002, 0.002, 0.0);
  EXPECT_LT((out.cmd_RB.p - start_pose().p - expected_d).norm(), 1e-15);
  const Quat expected_q = Quat(Eigen::AngleAxisd(0.01, cfg.teleoperation.R_RB_TB * Vec3::UnitX())) * start_pose().q;
  EXPECT_LT(out.cmd_RB.q.angularDistance(expected_q), 1e-12);
}

TEST(HybridController, CompensatesTheLoadBeforeControl) {
  Parameters p;
  p.load.gravity_n = 4.9;
  p.load.com_SS = Vec3(0, 0, 0.05);
  p.load.force_bias_SS = Vec3(0.2, -0.1, 0.4);
  HybridController c(plain_config(), p);
  const LoadCompensator comp(p.load);
  const Mat3 R = start_pose().q.toRotationMatrix();
  ControllerInput in = make_input(0.0, start_pose());
  in.ft_SS = comp.expected_reading_SS(R);  // a loaded sensor in free space
  const ControllerOutput out = c.step(in, kDt);
  EXPECT_LT(out.external_SS.force.norm(), 1e-12);
  EXPECT_LT(out.external_SS.torque.norm(), 1e-12);
}

TEST(HybridController, SameInputsGiveBitIdenticalOutputs) {
  HybridController a(ControllerConfig{}, Parameters{});
  HybridController b(ControllerConfig{}, Parameters{});
  for (int k = 0; k < 100; ++k) {
    const auto in = make_input(k * kDt, start_pose(), Vec3(0.3 * std::sin(k), 0.1, -4.0 + std::cos(k)));
    const auto oa = a.step(in, kDt);
    const auto ob = b.step(in, kDt);
    ASSERT_EQ(oa.cmd_RB.p, ob.cmd_RB.p);
    ASSERT_EQ(oa.cmd_RB.q.coeffs(), ob.cmd_RB.q.coeffs());
    ASSERT_EQ(oa.stiffness_kv, ob.stiffness_kv);
  }
}

// A latency schedule (ForceGains::by_latency): at each latency the controller runs exactly
// what the set for it would run alone — the first set up to its own latency, the second
// beyond it — bit for bit; in contact the sets differ.
TEST(HybridController, RunsTheSetOfItsLatencyFromALatencySchedule) {
  Parameters schedule;
  static_cast<GainSet&>(schedule.gains) = GainSet{1.3, 32.0, 0.0, 23.0, 0.0, 0.02};
  schedule.gains.by_latency[0] = GainSet{1.4, 0.5, 0.05, 100.0, 1000.0, 0.06};
  schedule.gains.by_latency_count = 1;
  Parameters first = schedule, second = schedule;
  first.gains.by_latency_count = second.gains.by_latency_count = 0;
  static_cast<GainSet&>(second.gains) = schedule.gains.by_latency[0];
  const auto run = [](const Parameters& p, double latency) {
    ControllerConfig c;
    c.command_latency_s = latency;
    HybridController h(c, p);
    std::vector<double> z;
    Pose tcp = start_pose();         // the robot one tick behind its targets
    for (int k = 0; k < 200; ++k) {  // free space, then pressing on a 2000 N/m surface below 0.298 m
      const double depth = std::max(0.0, 0.298 - tcp.p.z());
      const ControllerOutput out = h.step(make_input(k * kDt, tcp, Vec3(0, 0, -2000.0 * depth)), kDt);
      tcp = out.cmd_RB;
      z.push_back(tcp.p.z());
    }
    return z;
  };
  for (const double latency : {0.0, 0.01, 0.02}) EXPECT_EQ(run(schedule, latency), run(first, latency)) << latency;
  for (const double latency : {0.021, 0.04, 0.06, 0.2})
    EXPECT_EQ(run(schedule, latency), run(second, latency)) << latency;
  EXPECT_NE(run(first, 0.06), run(second, 0.06));
}

}  // namespace
}  // namespace hrcscan

namespace hrcscan {
namespace {

TEST(HybridController, FrictionOfEitherSignIsRemovedBeforeTheFilterSoTheToolStaysNormal) {
  // Sliding back and forth on a flat surface under Coulomb friction (Eq. 21), with the
  // default low-pass filter: the friction estimate must match the force of the same tick,
  // or the orientation adjustment chases friction at every reversal.
  ControllerConfig cfg;        // default: 2 Hz low-pass
  cfg.orientation.gain = 1.0;  // Eq. (45) literally, 0.5° per tick: the figures below are for these
  cfg.orientation.max_step_rad = 0.5 * M_PI / 180.0;
  Parameters p;
  p.friction.mu_k = 0.6;
  HybridController c(cfg, p);
  Pose pose = test::start_pose();
  double worst_tilt = 0.0, mean_tilt = 0.0;
  for (int k = 0; k < 1000; ++k) {
    const double t = k * kDt;
    const double v = 0.03 * std::cos(2 * M_PI * 0.25 * t);  // along RB x, reversing every 2 s
    pose.p.x() = 0.45 + 0.03 / (2 * M_PI * 0.25) * std::sin(2 * M_PI * 0.25 * t);
    const double normal = 1000.0 * std::max(0.0, 0.305 - pose.p.z());  // a 1000 N/m surface at z = 0.305 m
    const Vec3 F_RB(std::abs(v) > 0.002 ? -0.6 * normal * (v > 0 ? 1 : -1) : 0.0, 0.0, normal);  // on the tool
    const Vec3 F_SS = pose.q.conjugate() * F_RB;
    const ControllerOutput out = c.step(test::make_input(t, pose, F_SS), kDt);
    ASSERT_EQ(out.safety, SafetyReason::kOk) << t;
    pose.q = out.cmd_RB.q;
    pose.p.z() = out.cmd_RB.p.z();
    const double tilt = pose.q.angularDistance(test::tool_down());
    if (t > 2.0) {
      worst_tilt = std::max(worst_tilt, tilt);
      mean_tilt += tilt / 900.0;
    }
  }
  // Only the ticks at a reversal, where the reading (this instant) and the measured velocity
  // (the mean over the last tick) disagree about static vs sliding, turn the tool (~3°), and it
  // returns within a second. With the filter before the compensation the tool sat 4° off for
  // the whole first stroke.
  EXPECT_LT(worst_tilt, 3.5 * M_PI / 180.0);
  EXPECT_LT(mean_tilt, 0.5 * M_PI / 180.0);
}

}  // namespace
}  // namespace hrcscan
