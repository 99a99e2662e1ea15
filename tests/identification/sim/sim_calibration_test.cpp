// End to end in the simulator: collect calibration samples on the simulated
// EC66 (well-conditioned orientations, settled and averaged readings),
// calibrate, then check the compensated wrench over 100 new random poses in
// free space, against the simulator's own truth (probe mass and CoG from the
// URDF, sensor bias from its model).

#include <gtest/gtest.h>

#include <cstdio>
#include <numbers>
#include <random>

#include "identification/calibration_collection.hpp"
#include "identification/calibration_poses.hpp"
#include "identification/ceres_calibration.hpp"
#include "identification/least_squares_calibration.hpp"
#include "identification/load_model.hpp"
#include "sim/world.hpp"
#include "tests/identification/identification_fixtures.hpp"

namespace hrcscan::identification {
namespace {

struct SimRig {
  sim::WorldConfig config;
  std::unique_ptr<sim::World> world;
  Vec3 tcp_in_SS;
  Vec3 p_SS;
  Eigen::VectorXd q0 = Eigen::VectorXd::Zero(6);
  Quat start_q_RB_SS;

  explicit SimRig(std::uint64_t seed)
      : config(sim::make_world_config("belly", "volunteer_a", sim::ScanMode::kHybrid, seed)) {
    config.start_height_m = 0.25;  // free space: no orientation brings the probe near the phantom
    world = std::make_unique<sim::World>(config);
    const auto& arm = world->arm();
    tcp_in_SS = arm.R_probe_SS().transpose() * arm.tcp_in_probe.p;
    RobotState s;
    world->read_state(s);
    p_SS = s.tcp_RB.p - s.tcp_RB.q * tcp_in_SS;
    start_q_RB_SS = s.tcp_RB.q;
    for (int i = 0; i < 6; ++i) q0[i] = s.q[i];
  }

  LoadParameters truth() const {
    LoadParameters L;
    L.gravity_n = world->arm().load_mass_kg() * sim::PhysicsOptions().gravity_m_s2;
    L.com_SS = world->arm().load_com_SS();
    L.force_bias_SS = config.ft.force_bias_n;
    L.torque_bias_SS = config.ft.torque_bias_nm;
    return L;
  }
};

TEST(SimCalibration, CollectCalibrateAndCompensateOverNewPoses) {
  SimRig rig(5);
  const CalibrationPlan plan = plan_calibration_poses(rig.world->chain(), rig.q0, rig.p_SS, rig.tcp_in_SS);
  ASSERT_EQ(plan.orientations_RB_SS.size(), 24u);
  EXPECT_LT(plan.condition_number, 3.0);
  const CalibrationSamples samples =
      collect_calibration(*rig.world, *rig.world, *rig.world, plan.orientations_RB_SS, rig.p_SS, rig.tcp_in_SS);
  const LoadParameters truth = rig.truth();
  const auto ceres = calibrate_ceres(samples);
  const auto ls = calibrate_least_squares(samples);
  const auto ec = testing::load_errors(ceres.load, truth);
  const auto el = testing::load_errors(ls.load, truth);
  std::printf("sim calibration, %zu poses (condition %.3f): errors ls / ceres\n", samples.samples.size(),
              plan.condition_number);
  std::printf("  G rel %.2e / %.2e, CoG %.2e / %.2e m, F0 %.2e / %.2e N, M0 %.2e / %.2e N·m\n", el.gravity_rel,
              ec.gravity_rel, el.com_m, ec.com_m, el.force_bias_n, ec.force_bias_n, el.torque_bias_nm,
              ec.torque_bias_nm);
  EXPECT_TRUE(testing::within_targets(ec));
  EXPECT_TRUE(testing::within_targets(el));

  // 100 new random orientations, as the controller would see them: one tick's
  // mean reading after a short settle. A random walk (steps up to 0.6 rad, tool
  // within 100° of straight down) whose every move was checked along its path
  // with IK seeded continuously, as the simulated robot tracks it.
  std::mt19937_64 rng(99);
  std::normal_distribution<double> n01(0.0, 1.0);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  // Return to the start pose: the walk starts from its joints.
  CollectionOptions quick;
  quick.settle_s = 0.3;
  quick.average_s = 0.02;  // a single control tick
  quick.via_start = false;
  collect_calibration(*rig.world, *rig.world, *rig.world, {rig.start_q_RB_SS}, rig.p_SS, rig.tcp_in_SS, quick);
  std::vector<Quat> fresh;
  Quat at = rig.start_q_RB_SS;
  Eigen::VectorXd q_at = rig.q0;
  Eigen::VectorXd q(6);
  ChainKinematics kin(rig.world->chain());
  while (fresh.size() < 100) {
    const Vec3 axis = Vec3(n01(rng), n01(rng), n01(rng)).normalized();
    const Quat o = (Quat(Eigen::AngleAxisd(0.15 + 0.45 * u01(rng), axis)) * at).normalized();
    if (-(o * Vec3::UnitZ()).z() < std::cos(100.0 * std::numbers::pi / 180.0)) continue;
    Eigen::VectorXd seed = q_at;
    bool ok = true;
    for (int k = 1; k <= 10 && ok; ++k) {
      ok = kin.ik(tcp_pose_for_sensor(rig.p_SS, at.slerp(0.1 * k, o), rig.tcp_in_SS), seed, q);
      seed = q;
    }
    if (!ok) continue;
    fresh.push_back(o);
    at = o;
    q_at = q;
  }
  const CalibrationSamples check =
      collect_calibration(*rig.world, *rig.world, *rig.world, fresh, rig.p_SS, rig.tcp_in_SS, quick);
  double sf = 0.0;
  double sm = 0.0;
  double sf_raw = 0.0;
  for (const auto& s : check.samples) {
    const Wrench e = compensate_load(ceres.load, s.q_RB_SS, s.ft_SS);
    sf += e.force.squaredNorm();
    sm += e.torque.squaredNorm();
    sf_raw += s.ft_SS.force.squaredNorm();
  }
  const double rms_f = std::sqrt(sf / 100.0);
  const double rms_m = std::sqrt(sm / 100.0);
  std::printf("100 new poses: compensated |F_e| RMS %.4f N (raw %.3f N), |M_e| RMS %.5f N·m\n", rms_f,
              std::sqrt(sf_raw / 100.0), rms_m);
  EXPECT_LT(rms_f, 0.1);
  EXPECT_LT(rms_m, 0.005);
}

}  // namespace
}  // namespace hrcscan::identification
