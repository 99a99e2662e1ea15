#pragma once
// sim::World: the simulated robot, F/T sensor, haptic master and clock, so the
// core Session runs over it unchanged. Its clock advances the physics: each
// sleep_until steps Bullet at physics_dt_s, the joint motors tracking the IK of
// the targets as an Elite EC plays its TT buffer at the configured lookahead
// (sim/tt_playback.hpp; the robot's inner position loop), the measured joints
// read in monitor frames (sim/monitor_frames.hpp), the F/T sensor sampled at its
// record rate and averaged over the tick (WorldConfig::timing).
// The ground truth (true contact force, skin normal, tool-to-normal angle) is
// there for the metrics.
//
// The engine (WorldConfig::engine: Bullet, or MuJoCo where built) stays behind
// PhysicsEngine. Not thread-safe: one World per thread. The robot's URDF, read once
// (sim/robot_model.hpp), may be shared by any number of Worlds on any threads.
//
//   sim::WorldConfig cfg = sim::make_world_config("belly", "volunteer_a", sim::ScanMode::kHybrid, seed);
//   cfg.start_height_m = 0.01;          // tip above the true skin at t = 0
//   sim::World world(cfg);
//   HybridController controller(controller_config, parameters);
//   world.run_ticks(controller, 1500, &tick_log_sink);  // 30 s at 20 ms
//   world.last_tick_truth(), world.tool_normal_angle_rad() ...   // for the metrics

#include <functional>
#include <memory>
#include <random>
#include <string>

#include "core/control/hybrid_controller.hpp"
#include "core/robot/interfaces.hpp"
#include "core/robot/kinematics.hpp"
#include "core/robot/session.hpp"
#include "sim/arm_model.hpp"
#include "sim/physics_engine.hpp"
#include "sim/ft_sensor_model.hpp"
#include "sim/monitor_frames.hpp"
#include "sim/operator_model.hpp"
#include "sim/phantom.hpp"
#include "sim/robot_model.hpp"
#include "sim/speed_playback.hpp"
#include "sim/tt_playback.hpp"
#include "sim/world_config.hpp"

namespace hrcscan::sim {

/// The truth averaged over the last completed clock advance (normally one control tick).
struct TickTruth {
  double normal_force_n = 0.0;      ///< mean true normal contact force (>= 0)
  double tangential_force_n = 0.0;  ///< mean |friction|
  double contact_fraction = 0.0;    ///< fraction of the steps in contact
  double penetration_m = 0.0;       ///< at the end of the tick
};

class World final : public RobotInterface, public ForceTorqueSensor, public HapticDevice, public Clock {
 public:
  /// Builds the arm, the phantom (its pose perturbed by the seed), the sensor
  /// and the operator; puts the probe at the start pose and lets it settle.
  /// `robot`: the config's robot already read (RobotModelCache::get(config)); null: read
  /// here (load_robot_model). Throws InputError for a bad URDF or an unreachable start
  /// pose, std::invalid_argument if `robot` was read from another URDF, tool or F/T joint.
  explicit World(const WorldConfig& config, std::shared_ptr<const RobotModel> robot = nullptr);
  ~World() override;
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  // RobotInterface: TCP pose through the URDF's FK of the joints of the newest
  // monitor frame that has arrived; stamped when it arrived.
  bool read_state(RobotState& state) override;
  /// IK of the target (seeded by the previous one) into the TT buffer: the joints
  /// reach it at max(now + jitter + lookahead, previous due + period). False if
  /// the IK does not converge.
  bool send_target(const Pose& tcp_RB) override;
  /// Empties the TT buffer: the set-point stops where it is (EC's stop).
  void hold() override;
  /// Empties the TT buffer too (the EC's tt_clear_servo_joint_buf): targets sent
  /// from now on play as usual.
  bool brake() override;
  bool taking_targets() const override;
  // ForceTorqueSensor: the mean of the 1 kHz samples over the last tick, SS.
  bool read(FtSample& sample) override;
  // HapticDevice: the simulated operator's stylus.
  bool read(HapticReading& reading) override;
  // Clock: simulated time; sleep_until steps the physics.
  double now() override;
  /// The simulated time (s): now() without Clock's non-const signature.
  double time_s() const;
  void sleep_until(double t_s) override;
  const std::string& last_error() const override { return error_; }

  /// Runs `ticks` control ticks of `controller` through a core Session (time
  /// continues from now()). `sink` (may be null) receives every tick.
  SessionResult run_ticks(HybridController& controller, long ticks, TickSink* sink = nullptr, bool end_on_stop = true);
  /// One physics step (what sleep_until repeats).
  void step_physics();
  /// Called after every physics step with the time and the true contact: the force
  /// between ticks, for tests (a reflex's true peak). Empty (the default): none.
  void set_step_observer(std::function<void(double t_s, const ContactState& contact)> fn) {
    step_observer_ = std::move(fn);
  }

  // Ground truth.
  ContactState true_contact() const;  ///< of the last physics step
  const TickTruth& last_tick_truth() const { return tick_truth_; }
  Wrench true_sensor_wrench_SS() const;  ///< noiseless, unbiased, last step
  /// The skin point nearest the tip centre and its outward normal, RB.
  SurfacePoint surface_under_tool() const;
  /// Angle between the tool axis (RE z) and the inward skin normal under the tool (rad).
  double tool_normal_angle_rad() const;
  /// Tip height above the skin along the normal (< 0: pressed in), m.
  double tip_gap_m() const;
  Pose true_tcp_pose_RB() const;

  const WorldConfig& config() const { return config_; }
  const Phantom& phantom() const { return *phantom_; }
  const ArmModel& arm() const { return physics_->model(); }
  const SerialChain& chain() const { return robot_->chain; }
  PhysicsEngine& physics() { return *physics_; }
  OperatorModel& operator_model() { return *operator_; }
  long physics_steps() const { return steps_; }
  /// The joint positions at time 0 (the start pose).
  const JointVector& start_q() const { return start_q_; }

 private:
  void finish_window();
  /// surface_under_tool() and, in `gap_m`, tip_gap_m(): one projection for both.
  SurfacePoint surface_under_tool(double& gap_m) const;

  WorldConfig config_;
  std::unique_ptr<Phantom> phantom_;
  std::shared_ptr<const RobotModel> robot_;
  std::unique_ptr<ChainWorkspace> ws_;  ///< this World's IK and FK scratch
  std::unique_ptr<PhysicsEngine> physics_;
  std::unique_ptr<FtSensorModel> sensor_;
  std::unique_ptr<OperatorModel> operator_;
  std::string error_;
  std::function<void(double, const ContactState&)> step_observer_;

  long steps_ = 0;
  long steps_per_tick_ = 20;
  long steps_per_ft_sample_ = 1;
  JointVector start_q_ = JointVector::Zero();
  // The robot's timing: targets through the TT buffer, joints read in monitor frames.
  std::unique_ptr<TtPlayback> tt_;
  /// timing.command_channel speed: the arm plays twists instead (nullptr with TT). The twist of
  /// a target is taken from the previous one, or from the measured pose after a brake.
  std::unique_ptr<SpeedPlayback> speed_;
  Pose speed_ref_, measured_tcp_;
  bool speed_ref_measured_ = true;
  std::unique_ptr<MonitorFrames> monitor_;
  std::mt19937_64 jitter_rng_;
  Eigen::VectorXd ik_seed_, ik_out_;
  // Window accumulators (one clock advance).
  Wrench ft_sum_;
  long ft_count_ = 0;
  Wrench ft_mean_;
  double truth_fn_sum_ = 0.0, truth_ft_sum_ = 0.0;
  long truth_contact_steps_ = 0;
  long truth_steps_ = 0;
  TickTruth tick_truth_;
};

}  // namespace hrcscan::sim
