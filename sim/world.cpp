#include "sim/world.hpp"

#include <cmath>
#include <stdexcept>

#include "core/io/input_error.hpp"
#include "sim/phantom_file.hpp"
#include "sim/seed.hpp"

namespace hrcscan::sim {

WorldConfig make_world_config(const std::string& phantom, const std::string& operator_name, ScanMode mode,
                              std::uint64_t seed) {
  WorldConfig c;
  c.phantom = load_shipped_phantom(phantom);
  c.operator_profile = load_shipped_operator(operator_name);
  c.mode = mode;
  c.seed = seed;
  return c;
}

namespace {
PhantomSpec effective_spec(const WorldConfig& c) {
  PhantomSpec s = c.phantom;
  if (c.stiffness_override_n_per_m > 0.0) s.stiffness_n_per_m = c.stiffness_override_n_per_m;
  return s;
}
}  // namespace

World::World(const WorldConfig& config, std::shared_ptr<const RobotModel> robot)
    : config_(config), robot_(std::move(robot)) {
  const double ratio = config.control_period_s / config.physics_dt_s;
  steps_per_tick_ = std::lround(ratio);
  if (config.physics_dt_s <= 0.0 || steps_per_tick_ < 1 || std::abs(ratio - steps_per_tick_) > 1e-6)
    throw InputError("world config", "control_period_s must be a whole multiple of physics_dt_s");
  steps_per_ft_sample_ = std::max<long>(1, std::lround(config.timing.ft_period_s / config.physics_dt_s));
  const RobotTiming& timing = config.timing;
  if (!(timing.lookahead_s > 0.0) || !(timing.monitor_period_s > 0.0) || !(timing.monitor_age_s >= 0.0) ||
      !(timing.jitter_s >= 0.0) ||
      !std::isfinite(timing.lookahead_s + timing.monitor_period_s + timing.monitor_age_s + timing.jitter_s))
    throw InputError("world config", "timing: lookahead and monitor period must be > 0, age and jitter >= 0");

  if (!robot_) {
    robot_ = load_robot_model(config);
  } else if (!robot_model_matches(*robot_, config)) {
    throw std::invalid_argument("sim::World: the shared robot model was read from " + robot_->urdf.string() +
                                " (tool " + robot_->tcp_link + ", F/T joint " + robot_->ft_joint +
                                "), not from the config's " + world_urdf_path(config).string());
  }
  ArmModel model = robot_->arm;
  ArmBody& load = model.bodies.back();
  if (config.load_mass_kg > 0.0) {
    load.inertia *= config.load_mass_kg / load.mass_kg;
    load.mass_kg = config.load_mass_kg;
  }
  if (config.load_com_SS.allFinite()) load.com = model.R_probe_SS() * config.load_com_SS;
  const SerialChain& chain = robot_->chain;
  ws_ = std::make_unique<ChainWorkspace>(chain);
  phantom_ =
      std::make_unique<Phantom>(effective_spec(config), derive_seed(config.seed, kPhantomPose), config.stiffness_scale);
  PhysicsOptions opt;
  opt.dt_s = config.physics_dt_s;
  opt.solver_iterations = config.solver_iterations;
  opt.servo_frequency_hz = config.servo_frequency_hz;
  physics_ = make_physics_engine(config.engine, model, phantom_.get(), opt);
  sensor_ = std::make_unique<FtSensorModel>(config.ft, derive_seed(config.seed, kSensorNoise));
  operator_ =
      std::make_unique<OperatorModel>(config.operator_profile, config.mode, config.teleoperation, config.stroke_start_s,
                                      config.physics_dt_s, derive_seed(config.seed, kOperator));
  ik_seed_ = Eigen::VectorXd::Zero(6);
  ik_out_ = Eigen::VectorXd::Zero(6);

  // Start pose: above the true skin, tool Z straight down, tool X along RB x.
  const double x = std::isnan(config.start_x_m) ? config.phantom.position_RB.x() : config.start_x_m;
  const double y = std::isnan(config.start_y_m) ? config.phantom.position_RB.y() : config.start_y_m;
  const SurfacePoint skin = phantom_->surface_at_RB(x, y);
  Pose start;
  start.p = Vec3(x, y, skin.point_RB.z() + config.start_height_m);
  start.q = Quat(Mat3(Vec3(1, -1, -1).asDiagonal()));
  for (int i = 0; i < 6; ++i) ik_seed_[i] = model.home_q[i];
  if (!chain.ik(*ws_, start, ik_seed_, ik_out_))
    throw InputError("world config", "start pose not reachable (start_height_m / start_x_m / start_y_m)");
  for (int i = 0; i < 6; ++i) start_q_[i] = ik_out_[i];
  physics_->reset(start_q_);
  jitter_rng_.seed(derive_seed(config.seed, kTiming));
  tt_ = std::make_unique<TtPlayback>(timing.lookahead_s, config.control_period_s, start_q_, -config.settle_s);
  tt_->set_behaviour(timing.tt_clear_ends, timing.tt_reinit_s, timing.tt_underflow_ends);
  if (timing.command_channel == CommandChannel::kSpeed)
    speed_ = std::make_unique<SpeedPlayback>(chain, timing, start_q_, -config.settle_s);
  monitor_ = std::make_unique<MonitorFrames>(timing.monitor_period_s, timing.monitor_age_s, config.physics_dt_s);

  // Settle at the start pose, then start the clock at 0 with one tick's mean ready.
  const long settle = std::max<long>(steps_per_tick_, std::lround(config.settle_s / config.physics_dt_s));
  for (long k = 0; k < settle; ++k) {
    if (k == settle - steps_per_tick_) finish_window();
    step_physics();
  }
  finish_window();
  steps_ = 0;
  tt_ = std::make_unique<TtPlayback>(timing.lookahead_s, config.control_period_s, start_q_, 0.0);
  tt_->set_behaviour(timing.tt_clear_ends, timing.tt_reinit_s, timing.tt_underflow_ends);
  if (speed_) speed_ = std::make_unique<SpeedPlayback>(chain, timing, start_q_, 0.0);
  speed_ref_measured_ = true;
  for (int i = 0; i < 6; ++i) ik_seed_[i] = start_q_[i];
  measured_tcp_ = chain.fk(*ws_, ik_seed_);
  monitor_->reset(0.0, physics_->q());
}

World::~World() = default;

void World::step_physics() {
  // The set-point at the end of this step, as the EC plays its TT buffer.
  JointVector q_d, qd_d;
  if (speed_)
    speed_->setpoint(static_cast<double>(steps_ + 1) * config_.physics_dt_s, q_d, qd_d);
  else
    tt_->setpoint(static_cast<double>(steps_ + 1) * config_.physics_dt_s, q_d, qd_d);
  physics_->set_motor_targets(q_d, qd_d);
  physics_->step();
  ++steps_;
  monitor_->record(now(), physics_->q());

  if (steps_ % steps_per_ft_sample_ == 0) {
    const Wrench w = sensor_->sample(physics_->sensor_wrench_SS());
    ft_sum_.force += w.force;
    ft_sum_.torque += w.torque;
    ++ft_count_;
  }
  const ContactState c = physics_->contact();
  ++truth_steps_;
  if (c.in_contact) {
    truth_fn_sum_ += c.normal_force_n;
    truth_ft_sum_ += c.tangential_force_RB.norm();
    ++truth_contact_steps_;
  }
  if (step_observer_) step_observer_(now(), c);
  if (config_.mode == ScanMode::kTeleoperation) {
    OperatorObservation obs;
    const SurfacePoint s = surface_under_tool(obs.gap_m);
    obs.normal_RB = s.normal_RB;
    obs.tool_z_RB = physics_->tcp_pose_RB().q * Vec3::UnitZ();
    operator_->observe(obs);
  }
}

void World::finish_window() {
  if (ft_count_ > 0) {
    ft_mean_.force = ft_sum_.force / static_cast<double>(ft_count_);
    ft_mean_.torque = ft_sum_.torque / static_cast<double>(ft_count_);
  }
  if (truth_steps_ > 0) {
    const double n = static_cast<double>(truth_steps_);
    tick_truth_.normal_force_n = truth_fn_sum_ / n;
    tick_truth_.tangential_force_n = truth_ft_sum_ / n;
    tick_truth_.contact_fraction = static_cast<double>(truth_contact_steps_) / n;
    tick_truth_.penetration_m = physics_->contact().penetration_m;
  }
  ft_sum_ = Wrench();
  ft_count_ = 0;
  truth_steps_ = 0;
  truth_fn_sum_ = truth_ft_sum_ = 0.0;
  truth_contact_steps_ = 0;
}

double World::time_s() const { return static_cast<double>(steps_) * config_.physics_dt_s; }

double World::now() { return time_s(); }

void World::sleep_until(double t_s) {
  const double half = 0.5 * config_.physics_dt_s;
  bool stepped = false;
  while (static_cast<double>(steps_) * config_.physics_dt_s < t_s - half) {
    step_physics();
    stepped = true;
  }
  if (stepped) finish_window();
}

bool World::read_state(RobotState& state) {
  double stamp = 0.0;
  if (!monitor_->latest(now(), stamp, state.q)) {
    error_ = "no monitor frame has arrived yet";
    return false;
  }
  state.stamp_s = stamp;
  for (int i = 0; i < 6; ++i) ik_seed_[i] = state.q[i];
  state.tcp_RB = robot_->chain.fk(*ws_, ik_seed_);
  measured_tcp_ = state.tcp_RB;
  return true;
}

bool World::send_target(const Pose& tcp_RB) {
  if (speed_) {
    // The speed channel (as EliteRobot sends it): the twist from the reference to the target in one period.
    const Pose& ref = speed_ref_measured_ ? measured_tcp_ : speed_ref_;
    const double T = config_.control_period_s;
    Twist v;
    v.head<3>() = (tcp_RB.p - ref.p) / T;
    const Eigen::AngleAxisd turn(tcp_RB.q.normalized() * ref.q.normalized().conjugate());
    v.tail<3>() = turn.axis() * (turn.angle() / T);
    double arrival = now();
    if (config_.timing.jitter_s > 0.0)
      arrival += std::uniform_real_distribution<double>(0.0, config_.timing.jitter_s)(jitter_rng_);
    speed_->command(arrival, v);
    speed_ref_ = tcp_RB;
    speed_ref_measured_ = false;
    error_.clear();
    return true;
  }
  const JointVector& seed = tt_->last_target();
  for (int i = 0; i < 6; ++i) ik_seed_[i] = seed[i];
  if (!robot_->chain.ik(*ws_, tcp_RB, ik_seed_, ik_out_)) {
    const Pose reached = robot_->chain.fk(*ws_, ik_out_);
    const double dp = (reached.p - tcp_RB.p).norm();
    const double dr = reached.q.angularDistance(tcp_RB.q);
    if (dp > 1e-4 || dr > 1e-3) {
      error_ = "IK did not converge for the target (" + std::to_string(tcp_RB.p.x()) + ", " +
               std::to_string(tcp_RB.p.y()) + ", " + std::to_string(tcp_RB.p.z()) + ")";
      return false;
    }
  }
  double arrival = now();
  if (config_.timing.jitter_s > 0.0)
    arrival += std::uniform_real_distribution<double>(0.0, config_.timing.jitter_s)(jitter_rng_);
  JointVector q;
  for (int i = 0; i < 6; ++i) q[i] = ik_out_[i];
  if (!tt_->accepting()) {
    error_ = "the robot left transparent transmission (its buffer ran dry: timing.tt_underflow_ends)";
    return false;
  }
  tt_->push(arrival, q);  // NaN: dropped while TT is set up again after a brake (tt_clear_ends)
  error_.clear();
  return true;
}

void World::hold() {
  if (speed_) speed_->stop(now());  // stopl
  tt_->clear(now());
}

bool World::taking_targets() const { return tt_->taking(time_s()); }

bool World::brake() {
  if (speed_) {
    speed_ref_measured_ = true;  // no buffer: the next twist is taken from the measured pose
    return true;
  }
  tt_->brake(now());  // the arm goes on taking targets (after tt_reinit_s if the clear ends TT)
  return true;
}

bool World::read(FtSample& sample) {
  sample.stamp_s = now();
  sample.wrench_SS = ft_mean_;
  // No per-record extremes (NaN: the supervisor checks the tick mean): the simulated
  // contact's 1 kHz records carry solver spikes of up to 4x the tick mean (22 N against
  // 5 N over the chest's ribs, even through a 20-record running mean), which would
  // false-stop a clean scan. The Net F/T driver reports a real sensor's extremes.
  return true;
}

bool World::read(HapticReading& reading) {
  reading.stamp_s = now();
  reading.sample = operator_->sample(reading.stamp_s);
  return true;
}

SessionResult World::run_ticks(HybridController& controller, long ticks, TickSink* sink, bool end_on_stop) {
  SessionOptions options;
  options.period_s = config_.control_period_s;
  options.duration_s = static_cast<double>(ticks) * config_.control_period_s;
  options.end_on_stop = end_on_stop;
  Session session(*this, *this, *this, *this, controller, options);
  session.set_sink(sink);
  return session.run();
}

ContactState World::true_contact() const { return physics_->contact(); }
Wrench World::true_sensor_wrench_SS() const { return physics_->sensor_wrench_SS(); }

SurfacePoint World::surface_under_tool() const { return phantom_->project_RB(physics_->tip_center_RB(), nullptr); }

SurfacePoint World::surface_under_tool(double& gap_m) const {
  double d = 0.0;
  const SurfacePoint s = phantom_->project_RB(physics_->tip_center_RB(), &d);
  gap_m = d - physics_->model().tip_radius_m;
  return s;
}

double World::tip_gap_m() const {
  double gap = 0.0;
  surface_under_tool(gap);
  return gap;
}

double World::tool_normal_angle_rad() const {
  const Vec3 z = physics_->tcp_pose_RB().q * Vec3::UnitZ();
  const Vec3 n = surface_under_tool().normal_RB;
  return std::atan2(z.cross(-n).norm(), z.dot(-n));
}

Pose World::true_tcp_pose_RB() const { return physics_->tcp_pose_RB(); }

}  // namespace hrcscan::sim
