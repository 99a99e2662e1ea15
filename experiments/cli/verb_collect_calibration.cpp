// hrcscan collect-calibration: drive the robot through well-conditioned static
// orientations, average the settled F/T reading at each, write the samples CSV.
// --robot sim: the simulated EC66; --robot DEPLOY.yaml: the Elite robot and the
// Net F/T of that deploy file (core/deploy/deploy_devices.hpp), turning about
// the sensor's position at the start.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <stdexcept>

#include "core/io/atomic_file.hpp"
#include "core/io/input_error.hpp"
#include "experiments/cli/interrupt_guard.hpp"
#include "experiments/cli/verb.hpp"
#include "core/deploy/deploy_devices.hpp"
#include "identification/calibration_collection.hpp"
#include "identification/calibration_poses.hpp"
#ifndef HRCSCAN_ROBOT_ONLY
#include "sim/world.hpp"
#endif

namespace hrcscan::cli {

namespace {

/// The mean turning speed (rad/s) for collect_calibration's moves (slerp from
/// `start` to each orientation and back, with the sensor held at `p_SS_RB`)
/// at which no joint exceeds `fraction` of its URDF velocity limit — what the
/// Elite driver refuses mid-move. Near a wrist singularity a joint turns much
/// faster than the tool; the smooth start-stop profile peaks at 1.5× its mean
/// speed; 20 % margin on top. Throws std::runtime_error if IK fails on a path.
double joint_safe_angular_speed(const SerialChain& chain, const Eigen::VectorXd& q_start, const Vec3& p_SS_RB,
                                const Vec3& tip_in_SS, const Quat& start, const std::vector<Quat>& orientations,
                                double fraction) {
  constexpr double kStepRad = 0.01;  // path resolution
  constexpr double kProfilePeak = 1.5, kMargin = 0.8;
  double worst = 0.0;  // max over paths and joints of |dq_i/dθ| / limit_i (s)
  ChainWorkspace ws(chain);
  Eigen::VectorXd q, next;
  for (std::size_t n = 0; n < orientations.size(); ++n) {
    const double angle = start.angularDistance(orientations[n]);
    const int steps = std::max(1, static_cast<int>(std::ceil(angle / kStepRad)));
    q = q_start;
    for (int k = 1; k <= steps; ++k) {
      const Quat qk = start.slerp(static_cast<double>(k) / steps, orientations[n]);
      if (!chain.ik(ws, identification::tcp_pose_for_sensor(p_SS_RB, qk, tip_in_SS), q, next))
        throw std::runtime_error("no IK solution on the way to orientation " + std::to_string(n + 1));
      for (int i = 0; i < static_cast<int>(q.size()); ++i) {
        const double v = chain.joints()[static_cast<std::size_t>(i)].velocity_rad_s;
        worst = std::max(worst, std::fabs(next[i] - q[i]) / (angle / steps) / (v > 0.0 ? v : 3.0));
      }
      q = next;
    }
  }
  return worst > 0.0 ? kMargin * fraction / (kProfilePeak * worst) : std::numeric_limits<double>::infinity();
}

}  // namespace

class CollectCalibrationVerb final : public Verb {
 public:
  void setup(CLI::App& app) override {
    app.add_option("--robot", robot_,
                   "the robot: sim (the simulated EC66), or a deploy YAML (any other value; e.g. a copy of "
                   "data/deploy/loopback.yaml): its Elite robot and Net F/T, turning about the sensor's "
                   "position at the start (its haptic section is not used)")
        ->required();
    app.add_option("--poses", plan_.poses, "number of orientations (>= 3)")->capture_default_str();
    app.add_option("--out", out_, "calibration samples CSV to write")->required();
    app.add_option("--seed", seed_, "simulator seed (sensor noise; sim only)")->capture_default_str();
    app.add_option("--height", height_m_, "sensor-free height of the probe tip above the phantom (m; sim only)")
        ->capture_default_str();
    app.add_option("--settle", collect_.settle_s, "hold time before averaging at each pose (s)")->capture_default_str();
    app.add_option("--average", collect_.average_s, "averaging window at each pose (s)")->capture_default_str();
    app.add_flag("--estimate-tilt", plan_.tilt, "also condition the orientations for a base-tilt estimate");
    app.add_option("--sensor-link", sensor_link_, "the URDF link of the F/T sensor frame SS (deploy only)")
        ->capture_default_str();
  }

  int run() override {
    using namespace identification;
    if (plan_.poses < 3)
      throw InputError("--poses", "need at least 3 orientations, got " + std::to_string(plan_.poses));
    if (collect_.settle_s < 0.0 || collect_.average_s <= 0.0)
      throw InputError("--settle/--average", "expected settle >= 0 and average > 0 seconds");
    return robot_ == "sim" ? run_sim() : run_deploy();
  }

 private:
  int run_sim() {
#ifdef HRCSCAN_ROBOT_ONLY
    throw InputError("--robot",
                     "sim: this hrcscan is a robot-only build (HRCSCAN_ROBOT_ONLY, no simulator): name a "
                     "deploy YAML");
#else
    using namespace identification;
    sim::WorldConfig config = sim::make_world_config("belly", "volunteer_a", sim::ScanMode::kHybrid, seed_);
    config.start_height_m = height_m_;
    sim::World world(config);

    const auto& arm = world.arm();
    const Vec3 tcp_in_SS = arm.R_probe_SS().transpose() * arm.tcp_in_probe.p;
    RobotState state;
    if (!world.read_state(state)) throw std::runtime_error("read_state: " + world.last_error());
    const Vec3 p_SS = state.tcp_RB.p - state.tcp_RB.q * tcp_in_SS;
    Eigen::VectorXd q0(6);
    for (int i = 0; i < 6; ++i) q0[i] = state.q[i];

    const CalibrationPlan plan = plan_calibration_poses(world.chain(), q0, p_SS, tcp_in_SS, plan_);
    collect_.control_period_s = config.control_period_s;
    const CalibrationSamples samples =
        collect_calibration(world, world, world, plan.orientations_RB_SS, p_SS, tcp_in_SS, collect_, out_);
    write_file_atomically(out_, calibration_samples_csv(samples.samples));

    const Vec3 c = arm.load_com_SS();
    const auto& ft = config.ft;
    std::fprintf(stderr,
                 "collect-calibration (sim): %zu orientations of %zu reachable candidates, condition number %.3f\n"
                 "  sim truth: G %.4f N, CoG [%.5f %.5f %.5f] m, force bias [%.4f %.4f %.4f] N, "
                 "torque bias [%.5f %.5f %.5f] N·m\n"
                 "  %.1f s simulated; wrote %s\n",
                 samples.samples.size(), plan.reachable, plan.condition_number,
                 arm.load_mass_kg() * sim::PhysicsOptions().gravity_m_s2, c.x(), c.y(), c.z(), ft.force_bias_n.x(),
                 ft.force_bias_n.y(), ft.force_bias_n.z(), ft.torque_bias_nm.x(), ft.torque_bias_nm.y(),
                 ft.torque_bias_nm.z(), world.now(), out_.c_str());
    return 0;
#endif
  }

  int run_deploy() {
    using namespace identification;
    deploy::DeployConfig cfg = deploy::load_robot_option_config(robot_);
    deploy::DeployDevices devices(cfg);
    devices.connect([](const std::string& text) { std::cerr << "hrcscan collect-calibration: " << text << "\n"; });
    drivers::EliteRobot& robot = devices.robot();
    const RobotState state = devices.read_robot_state();
    Eigen::VectorXd q0(6);
    for (int i = 0; i < 6; ++i) q0[i] = state.q[i];

    // SS from the URDF; the planner's IK works on the chain's tip, the driver's on the TCP.
    ChainWorkspace ws(robot.chain());
    Pose ss;
    try {
      ss = robot.chain().fk_link(ws, q0, sensor_link_);
    } catch (const std::invalid_argument& e) {
      throw InputError("--sensor-link", e.what());
    }
    const Pose tip = robot.chain().fk(ws, q0);
    if (ss.q.angularDistance(state.tcp_RB.q) > 1e-3 || ss.q.angularDistance(tip.q) > 1e-3)
      throw InputError("--sensor-link", "link '" + sensor_link_ + "' is not aligned with the TCP and the chain's " +
                                            "tip (SS must have RE's axes, DESIGN.md)");
    const Vec3 tcp_in_SS = ss.q.conjugate() * (state.tcp_RB.p - ss.p);
    const Vec3 tip_in_SS = ss.q.conjugate() * (tip.p - ss.p);
    const CalibrationPlan plan = plan_calibration_poses(robot.chain(), q0, ss.p, tip_in_SS, plan_);
    std::fprintf(stderr,
                 "hrcscan collect-calibration: %zu orientations of %zu reachable candidates, condition number "
                 "%.3f, about the sensor at [%.4f %.4f %.4f] m\n",
                 plan.orientations_RB_SS.size(), plan.reachable, plan.condition_number, ss.p.x(), ss.p.y(), ss.p.z());

    // Moves go through the start orientation (one IK branch); the driver refuses (and stops at) an
    // IK step faster than max_joint_speed_fraction of the URDF limits: turn slowly enough for that.
    collect_.control_period_s = cfg.period_s;
    const double safe = joint_safe_angular_speed(robot.chain(), q0, ss.p, tip_in_SS, state.tcp_RB.q,
                                                 plan.orientations_RB_SS, cfg.robot.max_joint_speed_fraction);
    collect_.max_angular_speed_rad_s = std::min(collect_.max_angular_speed_rad_s, safe);
    std::fprintf(stderr, "hrcscan collect-calibration: turning at up to %.3f rad/s (joint speed limits x %.2f)\n",
                 collect_.max_angular_speed_rad_s, cfg.robot.max_joint_speed_fraction);
    const CalibrationSamples samples = collect_interruptibly(robot, [&](RobotInterface& r) {
      return collect_calibration(r, devices.ft(), devices.clock(), plan.orientations_RB_SS, ss.p, tcp_in_SS, collect_,
                                 out_);
    });
    devices.close();
    write_file_atomically(out_, calibration_samples_csv(samples.samples));
    std::fprintf(stderr, "hrcscan collect-calibration: %zu samples in %.1f s; wrote %s\n", samples.samples.size(),
                 devices.clock().now(), out_.c_str());
    return 0;
  }

  std::string robot_, out_;
  std::string sensor_link_ = "ft_sensor";
  std::uint64_t seed_ = 1;
  double height_m_ = 0.25;
  identification::CalibrationPlanOptions plan_;
  identification::CollectionOptions collect_;
};

HRCSCAN_REGISTER_VERB(CollectCalibrationVerb, "collect-calibration",
                      "Drive the robot through static orientations and record calibration samples")

}  // namespace hrcscan::cli
