// The sensor's wrench comes from the physics, not from the contact: shaking
// the probe in free space, the reading is m·(g − a) of the load, with a the
// acceleration of the load's centre of mass (finite differences of the bodies).

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/robot/kinematics.hpp"
#include "sim/arm_physics.hpp"
#include "sim/phantom_file.hpp"
#include "sim/world.hpp"
#include "core/control/hybrid_controller.hpp"

namespace hrcscan::sim {
namespace {

TEST(SensorInertia, ReadingIsMassTimesGravityMinusAcceleration) {
  const auto urdf = shipped_data_dir() / "robots" / "elite_ec66.urdf";
  const ArmModel model = load_arm_model(urdf);
  ChainKinematics chain(SerialChain::from_urdf_file(urdf, "", "tcp"));
  ArmPhysics arm(model, nullptr, PhysicsOptions{});
  Eigen::VectorXd q(6), out(6);
  for (int i = 0; i < 6; ++i) q[i] = model.home_q[i];
  const Pose home = chain.fk(q);
  const double dt = arm.dt(), amp = 0.01, w = 2.0 * 3.14159265358979323846 * 2.0;
  const double m = model.load_mass_kg();
  std::vector<Vec3> com, reading;
  for (int k = 1; k <= 2000; ++k) {
    const double t = k * dt;
    Pose target = home;
    target.p += Vec3(0.5, 0.3, 1.0).normalized() * amp * std::sin(w * t);
    ASSERT_TRUE(chain.ik(target, q, out));
    JointVector qt, qdt;
    for (int i = 0; i < 6; ++i) {
      qt[i] = out[i];
      qdt[i] = (out[i] - q[i]) / dt;
    }
    q = out;
    arm.set_motor_targets(qt, qdt);
    arm.step();
    const Pose probe = arm.probe_pose_RB();
    com.push_back(probe.p + probe.q * model.bodies.back().com);
    const Mat3 R_RB_SS = probe.q.toRotationMatrix() * model.R_probe_SS();
    reading.push_back(R_RB_SS * arm.sensor_wrench_SS().force);
  }
  double worst = 0.0, peak_inertia = 0.0;
  for (std::size_t k = 1000; k + 1 < com.size(); ++k) {  // after the start transient
    const Vec3 a = (com[k + 1] - 2.0 * com[k] + com[k - 1]) / (dt * dt);
    const Vec3 expected = m * (Vec3(0, 0, -9.81) - a);
    worst = std::max(worst, (reading[k] - expected).norm());
    peak_inertia = std::max(peak_inertia, m * a.norm());
  }
  EXPECT_GT(peak_inertia, 0.5 * m * amp * w * w);  // the shaking is really felt ...
  EXPECT_LT(worst, 0.02 * peak_inertia);           // ... and it is m·(g − a)
}

}  // namespace
}  // namespace hrcscan::sim

namespace hrcscan::sim {
namespace {

// The controller's inertia compensation (core/control/inertia_compensation) in the
// physics: the operator moves the probe in free space (teleoperation with tremor),
// so the compensated reading should be zero but for the load's m·a; predicted from
// the controller's own targets, it removes most of it.
double free_space_rms_force(bool compensate, double* touched) {
  WorldConfig cfg = make_world_config("belly", "volunteer_b", ScanMode::kTeleoperation, 3);
  cfg.start_height_m = 0.15;
  cfg.timing.lookahead_s = cfg.control_period_s;  // the arm one tick behind: delay_ticks 1
  World w(cfg);
  ControllerConfig cc;
  cc.mode = ControlMode::kTeleoperation;
  cc.ft_filter.type = FtFilterType::kNone;
  cc.inertia.enabled = compensate;
  cc.inertia.tcp_in_SS_m = w.arm().R_probe_SS().transpose() * w.arm().tcp_in_probe.p;
  Parameters p;
  p.load.gravity_n = w.arm().load_mass_kg() * 9.81;
  p.load.com_SS = w.arm().load_com_SS();
  p.load.force_bias_SS = cfg.ft.force_bias_n;
  p.load.torque_bias_SS = cfg.ft.torque_bias_nm;
  HybridController controller(cc, p);
  struct Rms : TickSink {
    World* w = nullptr;
    long n = 0, k = 0;
    double sum = 0.0, contact = 0.0;
    void write(const ControllerInput&, const ControllerOutput& out) override {
      if (++k < 25) return;  // after the stylus is engaged
      sum += out.external_SS.force.squaredNorm();
      contact += w->last_tick_truth().contact_fraction;
      ++n;
    }
  } sink;
  sink.w = &w;
  w.run_ticks(controller, 150, &sink, false);
  *touched = sink.contact;
  return std::sqrt(sink.sum / static_cast<double>(sink.n));
}

TEST(SensorInertia, ControllerInertiaCompensationRemovesMostOfTheLoadsInertialForce) {
  double touched_off = 0.0, touched_on = 0.0;
  const double off = free_space_rms_force(false, &touched_off);
  const double on = free_space_rms_force(true, &touched_on);
  std::printf("free-space |F_e| RMS: %.4f N uncompensated, %.4f N with the inertia compensation\n", off, on);
  EXPECT_EQ(touched_off, 0.0);  // really free space
  EXPECT_EQ(touched_on, 0.0);
  EXPECT_GT(off, 0.05);      // the operator's motion is felt ...
  EXPECT_LT(on, 0.5 * off);  // ... and mostly removed
}

}  // namespace
}  // namespace hrcscan::sim
