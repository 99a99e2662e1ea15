#include "core/drivers/elite_robot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <thread>

#include "core/control/euler_angles.hpp"
#include "core/io/input_error.hpp"

namespace hrcscan::drivers {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
/// The monitor's frame period (Elite SDK: a frame every 8 ms).
constexpr double kMonitorFrameS = 0.008;

/// Why a monitor frame does not allow streaming (nullptr: it does). The whitelist:
/// running (3), servo on, remote mode (2), motors synchronised, no e-stop, no collision.
/// `stopped_ok`: state 0 (stop) is allowed too (right after an init, while TT is set up
/// again after a clear that ended it, and during a relief move).
const char* stream_state_problem(const EliteMonitorFrame& f, char* text, std::size_t size, bool stopped_ok) {
  if (f.has_estop && f.estop) return "the robot reports an emergency stop";
  if (f.collision) return "the robot reports a collision";
  if (f.robot_state != 3 && !(stopped_ok && f.robot_state == 0)) {
    std::snprintf(text, size, "the robot reports state %d (%s) while streaming; expected 3 (running)%s", f.robot_state,
                  elite_robot_state_name(f.robot_state), stopped_ok ? " or 0 (stop)" : "");
    return text;
  }
  if (f.servo_ready != 1) return "the robot's servo is off";
  if (f.robot_mode != 2) {
    std::snprintf(text, size, "the robot left remote mode (mode %d)", f.robot_mode);
    return text;
  }
  if (f.motor_synced != 1) return "the robot's motors lost encoder synchronisation (can_motor_run 0)";
  return nullptr;
}

SerialChain load_chain(const EliteRobotOptions& o) {
  SerialChain chain = SerialChain::from_urdf_file(o.urdf, o.base_link, o.tip_link);
  if (chain.dof() != 6) {
    throw InputError(o.urdf.string(),
                     "expected a 6-joint chain for an Elite EC arm, got " + std::to_string(chain.dof()));
  }
  return chain;
}

int whole_ms(double seconds, int lo, int hi, const char* what) {
  const long ms = std::lround(seconds * 1000.0);
  if (ms < lo || ms > hi || std::fabs(seconds * 1000.0 - static_cast<double>(ms)) > 1e-6) {
    throw DriverError(std::string(what) + " must be a whole number of ms in [" + std::to_string(lo) + ", " +
                      std::to_string(hi) + "], got " + std::to_string(seconds * 1000.0) + " ms");
  }
  return static_cast<int>(ms);
}

std::string format_pose(const Pose& p) {
  char text[160];
  std::snprintf(text, sizeof(text), "p = (%.4f, %.4f, %.4f) m, q = (%.4f, %.4f, %.4f, %.4f)", p.p.x(), p.p.y(), p.p.z(),
                p.q.w(), p.q.x(), p.q.y(), p.q.z());
  return text;
}

}  // namespace

Pose elite_pose_to_si(const double mm_rad[6]) {
  Pose pose;
  pose.p = Vec3(mm_rad[0], mm_rad[1], mm_rad[2]) * 1e-3;
  pose.q = Quat(matrix_from_euler_zyx(EulerZyx{mm_rad[3], mm_rad[4], mm_rad[5]}));
  pose.q.normalize();
  return pose;
}

void si_pose_to_elite(const Pose& pose, double mm_rad[6]) {
  const EulerZyx e = euler_zyx_from_matrix(pose.q.toRotationMatrix());
  mm_rad[0] = pose.p.x() * 1e3;
  mm_rad[1] = pose.p.y() * 1e3;
  mm_rad[2] = pose.p.z() * 1e3;
  mm_rad[3] = e.roll;
  mm_rad[4] = e.pitch;
  mm_rad[5] = e.yaw;
}

void EliteRobotOptions::validate(const std::string& where) const {
  const auto fail = [&where](const std::string& key, const std::string& what) {
    throw InputError(where, key + ": " + what);
  };
  const auto positive = [&fail](const char* key, double v) {
    if (!(std::isfinite(v) && v > 0.0)) fail(key, "expected a finite value > 0, got " + std::to_string(v));
  };
  const auto whole_ms = [&fail](const char* key, double v, double lo_s, double hi_s) {
    if (!(std::isfinite(v) && v >= lo_s - 1e-12 && v <= hi_s + 1e-12) ||
        std::fabs(v * 1000.0 - std::round(v * 1000.0)) > 1e-6)
      fail(key, "expected whole milliseconds within " + std::to_string(std::lround(lo_s * 1000)) + "-" +
                    std::to_string(std::lround(hi_s * 1000)) + " ms, got " + std::to_string(v) + " s");
  };
  try {
    (void)ipv4_endpoint(address, 0);
  } catch (const DriverError&) {
    fail("robot.address", "expected a numeric IPv4 address, got '" + address + "'");
  }
  if (command_port == 0) fail("robot.command_port", "expected a port in 1-65535, got 0");
  if (monitor_port == 0) fail("robot.monitor_port", "expected a port in 1-65535, got 0");
  positive("robot.connect_timeout_s", connect_timeout_s);
  positive("robot.reply_timeout_s", reply_timeout_s);
  positive("robot.stream_reply_timeout_s", stream_reply_timeout_s);
  positive("robot.hold_reply_timeout_s", hold_reply_timeout_s);
  positive("robot.servo_timeout_s", servo_timeout_s);
  whole_ms("period_s", period_s, 0.002, 0.1);
  whole_ms("robot.lookahead_s", lookahead_s, 0.01, 1.0);
  if (!(smoothness >= 0.0 && smoothness <= 1.0))
    fail("robot.smoothness", "expected 0-1, got " + std::to_string(smoothness));
  positive("robot.monitor_stale_s", monitor_stale_s);
  positive("robot.state_poll_period_s", state_poll_period_s);
  positive("robot.tt_settle_timeout_s", tt_settle_timeout_s);
  positive("robot.move_timeout_margin_s", move_timeout_margin_s);
  if (!(std::isfinite(clear_alarm_wait_s) && clear_alarm_wait_s >= 0.0))
    fail("robot.clear_alarm_wait_s", "expected >= 0 s, got " + std::to_string(clear_alarm_wait_s));
  for (Eigen::Index i = 0; i < max_tracking_error_rad.size(); ++i)
    if (!(std::isfinite(max_tracking_error_rad[i]) && max_tracking_error_rad[i] > 0.0))
      fail("robot.max_tracking_error_deg",
           "expected > 0 per joint, got " + std::to_string(max_tracking_error_rad[i] * 180.0 / 3.14159265358979323846) +
               " deg for joint " + std::to_string(i + 1));
  if (!(max_joint_speed_fraction > 0.0 && max_joint_speed_fraction <= 1.0))
    fail("robot.max_joint_speed_fraction", "expected (0, 1], got " + std::to_string(max_joint_speed_fraction));
  if (!std::isfinite(tcp_check_m) || !std::isfinite(tcp_check_rad))
    fail("robot.tcp_check_m/tcp_check_deg", "expected finite tolerances (<= 0: no check)");
  if (command_channel == CommandChannel::kSpeed) {
    if (!(std::isfinite(speed_t_s) && speed_t_s >= period_s - 1e-12))
      fail("robot.speed_t_s",
           "expected at least the period (" + std::to_string(period_s) + " s), got " + std::to_string(speed_t_s));
    positive("robot.speed_acc_m_s2", speed_acc_m_s2);
    positive("robot.speed_arot_rad_s2", speed_arot_rad_s2);
    positive("robot.speed_max_m_s", speed_max_m_s);
    positive("robot.speed_max_rad_s", speed_max_rad_s);
    if (!(std::isfinite(speed_delay_s) && speed_delay_s >= 0.0))
      fail("robot.speed_delay_s", "expected >= 0 s, got " + std::to_string(speed_delay_s));
    positive("robot.max_tracking_error_m", max_tracking_error_m);
    positive("robot.speed_track_window_s", speed_track_window_s);
  }
}

namespace {
/// The options, validated (before the URDF is read).
EliteRobotOptions validated(EliteRobotOptions options) {
  options.validate("Elite robot");
  return options;
}
}  // namespace

EliteRobot::EliteRobot(EliteRobotOptions options)
    : options_(validated(std::move(options))), chain_(load_chain(options_)), ws_(chain_), monitor_(options_.epoch) {
  q_seed_ = Eigen::VectorXd::Zero(6);
  q_solution_ = Eigen::VectorXd::Zero(6);
  q_measured_ = Eigen::VectorXd::Zero(6);
  q_relief_ = Eigen::VectorXd::Zero(6);
  max_step_rad_ = Eigen::VectorXd::Zero(6);
  for (int i = 0; i < 6; ++i) {
    const double v = chain_.joints()[static_cast<std::size_t>(i)].velocity_rad_s;
    max_step_rad_[i] = (v > 0.0 ? v : 3.0) * options_.max_joint_speed_fraction * options_.period_s;
  }
  error_.reserve(256);
  scratch_.reserve(256);
  // The timeline holds the points due within the lookahead plus the comparison window
  // either side; the pending puts, the targets of stream_reply_timeout_s (both with room).
  const double t = std::max(options_.period_s, 0.002);
  const auto timeline = static_cast<std::size_t>((options_.lookahead_s + 4.0 * (t + kMonitorFrameS)) / t) + 16;
  timeline_.due_s.assign(2 * timeline, 0.0);
  timeline_.q.assign(2 * timeline, JointVector::Zero());
  const auto puts = static_cast<std::size_t>(std::max(options_.stream_reply_timeout_s, 0.0) / t) + 16;
  puts_.id.assign(2 * puts, -1);
  puts_.sent_s.assign(2 * puts, 0.0);
  puts_.target.assign(2 * puts, 0);
  track_ =
      SpeedChannel(SpeedChannelLimits{options_.speed_delay_s, options_.speed_acc_m_s2, options_.speed_arot_rad_s2});
  char text[64];
  std::snprintf(text, sizeof(text), "{\"acc\":%.6g}", options_.speed_acc_m_s2 * 1e3);  // stopl: mm/s²
  stopl_params_ = text;
}

EliteRobot::~EliteRobot() { close(); }

Pose EliteRobot::tcp_from_joints(const Eigen::VectorXd& q_rad) {
  const Pose tip = chain_.fk(ws_, q_rad);
  Pose tcp;
  tcp.q = (tip.q * options_.tool_in_tip.q).normalized();
  tcp.p = tip.p + tip.q * options_.tool_in_tip.p;
  return tcp;
}

void EliteRobot::connect() {
  const auto& o = options_;
  const int t_ms = whole_ms(o.period_s, 2, 100, "the TT sample time (period)");
  const int lookahead_ms = whole_ms(o.lookahead_s, 10, 1000, "the TT lookahead");
  if (!(o.smoothness >= 0.0 && o.smoothness <= 1.0)) throw DriverError("TT smoothness must be in [0, 1]");
  if (speed() && !(o.speed_t_s > 0.0 && o.speed_acc_m_s2 > 0.0 && o.speed_arot_rad_s2 > 0.0 && o.speed_max_m_s > 0.0 &&
                   o.speed_max_rad_s > 0.0 && o.max_tracking_error_m > 0.0 && o.speed_track_window_s > 0.0))
    throw DriverError(
        "speed channel: speed_t_s, the accelerations, the speed limits, max_tracking_error_m and the "
        "tracking window must be > 0");
  failed_ = false;
  held_ = false;
  error_.clear();
  cleared_alarm_.clear();
  hold_report_.clear();
  link_ = Link::kOn;
  relief_ = Relief::kNone;
  clears_ended_tt_ = clears_kept_tt_ = 0;
  state_after_init_ = -1;
  rpc_.connect(o.address, o.command_port, o.connect_timeout_s);
  // The monitor from the start: the alarm check reads its e-stop flag.
  monitor_.start(o.address, o.monitor_port, o.connect_timeout_s);
  const double rt = o.reply_timeout_s;
  const nlohmann::json none = nlohmann::json::object();

  const long mode = rpc_int(rpc_.call("getRobotMode", none, rt), "getRobotMode");
  if (mode != 2) {
    static const char* names[] = {"teach", "play", "remote"};
    throw DriverError("getRobotMode: the robot is in " + std::string(mode >= 0 && mode <= 2 ? names[mode] : "unknown") +
                      " mode (" + std::to_string(mode) + "); switch the pendant to remote mode (2)");
  }
  check_alarm_at_start();
  if (!rpc_bool(rpc_.call("getMotorStatus", none, rt), "getMotorStatus")) {
    rpc_.call("syncMotorStatus", none, rt);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(o.servo_timeout_s);
    while (!rpc_bool(rpc_.call("getMotorStatus", none, rt), "getMotorStatus")) {
      if (std::chrono::steady_clock::now() > deadline) {
        throw DriverError("syncMotorStatus: encoders not synchronised within " + std::to_string(o.servo_timeout_s) +
                          " s");
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  if (!rpc_bool(rpc_.call("getServoStatus", none, rt), "getServoStatus")) {
    rpc_.call("set_servo_status", {{"status", 1}}, rt);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(o.servo_timeout_s);
    while (!rpc_bool(rpc_.call("getServoStatus", none, rt), "getServoStatus")) {
      if (std::chrono::steady_clock::now() > deadline) {
        throw DriverError("set_servo_status: servo not on within " + std::to_string(o.servo_timeout_s) + " s");
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  const long state = rpc_int(rpc_.call("getRobotState", none, rt), "getRobotState");
  if (state != 0) {
    throw DriverError("getRobotState: the robot is in state " + std::to_string(state) + " (" +
                      elite_robot_state_name(static_cast<std::int32_t>(state)) + "), expected 0 (stop)");
  }

  const nlohmann::json joints = rpc_.call("get_joint_pos", none, rt);
  if (!joints.is_array() || joints.size() < 6)
    throw DriverError("get_joint_pos: expected >= 6 numbers, got " + joints.dump());
  for (int i = 0; i < 6; ++i) {
    if (!joints[static_cast<std::size_t>(i)].is_number())
      throw DriverError("get_joint_pos: not a number: " + joints.dump());
    q_measured_[i] = joints[static_cast<std::size_t>(i)].get<double>() * kDeg;
  }
  q_seed_ = q_measured_;
  const nlohmann::json tcp =
      rpc_.call("get_tcp_pose", {{"coordinate_num", -1}, {"tool_num", -1}, {"unit_type", 1}}, rt);
  if (!tcp.is_array() || tcp.size() < 6) throw DriverError("get_tcp_pose: expected 6 numbers, got " + tcp.dump());
  double mm_rad[6];
  for (int i = 0; i < 6; ++i) mm_rad[i] = tcp[static_cast<std::size_t>(i)].get<double>();
  const Pose controller_tcp = elite_pose_to_si(mm_rad);
  const Pose our_tcp = tcp_from_joints(q_measured_);
  const double dp = (controller_tcp.p - our_tcp.p).norm();
  const double da = controller_tcp.q.angularDistance(our_tcp.q);
  if ((o.tcp_check_m > 0.0 && dp > o.tcp_check_m) || (o.tcp_check_rad > 0.0 && da > o.tcp_check_rad)) {
    throw DriverError("get_tcp_pose: the controller's TCP (" + format_pose(controller_tcp) +
                      ") differs from the URDF's (" + format_pose(our_tcp) + ") by " + std::to_string(dp * 1e3) +
                      " mm / " + std::to_string(da / kDeg) +
                      " deg: check the controller's tool and the URDF tip/tool offset");
  }

  if (rpc_bool(rpc_.call("get_transparent_transmission_state", none, rt), "get_transparent_transmission_state")) {
    rpc_.call("tt_clear_servo_joint_buf", {{"clear", 0}}, rt);
  }
  if (!speed()) {
    const nlohmann::json init = rpc_.call("transparent_transmission_init",
                                          {{"lookahead", lookahead_ms},
                                           {"t", t_ms},
                                           {"smoothness", o.smoothness},
                                           {"response_enable", o.tt_response ? 1 : 0}},
                                          rt);
    if (!rpc_bool(init, "transparent_transmission_init")) {
      throw DriverError("transparent_transmission_init answered " + init.dump() +
                        ": the controller did not enter transparent transmission");
    }
  }
  streaming_ = true;
  const double init_s = monitor_.now_s();

  // A frame that passes the streaming whitelist (the first ones may predate the init: the
  // state right after it is read from a frame received two frame periods after its reply).
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(o.connect_timeout_s);
  MonitorSnapshot snap;
  std::string error;
  char text[160];
  for (;;) {
    if (!monitor_.snapshot(snap, error)) throw DriverError("monitor port: " + error);
    // State 0 too: some firmware reads 0 until lookahead/t points are queued (none is yet).
    const char* problem = snap.frames > 0 ? stream_state_problem(snap.frame, text, sizeof(text), true) : "no frame";
    if (problem == nullptr && snap.rx_s > init_s + 2.0 * kMonitorFrameS) break;
    if (std::chrono::steady_clock::now() > deadline) {
      throw DriverError(std::string(speed() ? "speed channel start" : "after transparent_transmission_init") + ": " +
                        std::string(problem ? problem : "no monitor frame received since") + " (waited " +
                        std::to_string(o.connect_timeout_s) + " s)");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  // The arm holds where it is until the first target is due.
  timeline_.head = 0;
  timeline_.size = 1;
  timeline_.due_s[0] = -1e300;
  for (int i = 0; i < 6; ++i) timeline_.q[0][i] = snap.frame.joints_deg[static_cast<std::size_t>(i)] * kDeg;
  timeline_.last_due_s = -1e300;
  puts_.head = puts_.size = 0;
  last_poll_s_ = monitor_.now_s();
  pending_poll_id_ = -1;
  state_after_init_ = snap.frame.robot_state;
  running_by_s_ = 1e300;
  first_after_init_ = true;
  // Speed channel: at rest; the first twist is taken from the measured pose.
  for (int i = 0; i < 6; ++i) q_measured_[i] = snap.frame.joints_deg[static_cast<std::size_t>(i)] * kDeg;
  speed_ref_ = tcp_from_joints(q_measured_);
  speed_ref_measured_ = true;
  track_.reset(snap.rx_s);
  anchor_s_ = -1.0;
}

void EliteRobot::check_alarm_at_start() {
  const double rt = options_.reply_timeout_s;
  const nlohmann::json none = nlohmann::json::object();
  const long state = rpc_int(rpc_.call("getRobotState", none, rt), "getRobotState");
  const std::string name = elite_robot_state_name(static_cast<std::int32_t>(state));
  if (state == 2) {
    throw DriverError(
        "getRobotState: the robot is in emergency stop (state 2): release the e-stop and recover "
        "on the pendant; deploy does not clear it");
  }
  if (state != 4 && state != 5) return;
  const std::string what = state == 5 ? "collision" : "alarm (error state)";
  if (!options_.clear_alarm) {
    throw DriverError("getRobotState: the robot has a latched " + what + " (state " + std::to_string(state) + ", " +
                      name +
                      "); nothing clears it without the operator: find its cause, then clear it on "
                      "the pendant or start deploy with --clear-alarm");
  }
  cleared_alarm_ = "the latched " + what + " (state " + std::to_string(state) + ", " + name + ")";
  // An e-stop pressed can read as an alarm (state 4): the monitor's flag says which.
  MonitorSnapshot snap;
  std::string error;
  const auto seen = std::chrono::steady_clock::now() + std::chrono::duration<double>(options_.connect_timeout_s);
  while (monitor_.snapshot(snap, error) && snap.frames == 0 && std::chrono::steady_clock::now() < seen)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  if (snap.frames > 0 && snap.frame.has_estop && snap.frame.estop) {
    throw DriverError("getRobotState: state " + std::to_string(state) + " (" + name +
                      ") is an emergency stop (the monitor's emergencyStopState is 1): release the e-stop and "
                      "recover on the pendant; deploy does not clear it");
  }
  rpc_.call("clearAlarm", none, rt);
  // As the vendor's examples do: give the controller its time, then read the state again.
  std::this_thread::sleep_for(std::chrono::duration<double>(options_.clear_alarm_wait_s));
  const long after = rpc_int(rpc_.call("getRobotState", none, rt), "getRobotState");
  if (after != 0) {
    throw DriverError("clearAlarm: the robot still reports state " + std::to_string(after) + " (" +
                      elite_robot_state_name(static_cast<std::int32_t>(after)) + ") after clearing " + cleared_alarm_);
  }
}

std::string EliteRobot::tt_behaviour_note() const {
  if (speed()) {
    char text[320];
    std::snprintf(text, sizeof(text),
                  "speed channel (moveBySpeedl, no TT): each twist holds t = %.3f s (the arm decelerates to rest "
                  "by itself when commands stop), acc %.3f m/s^2, arot %.3f rad/s^2, rotation sent in %s; hold: "
                  "stopl + stop; a stop in contact is relieved by stop + moveByLine",
                  options_.speed_t_s, options_.speed_acc_m_s2, options_.speed_arot_rad_s2,
                  options_.speed_rotation_in_degrees ? "deg/s" : "rad/s");
    return text;
  }
  std::string note = "transparent transmission: robot state " + std::to_string(state_after_init_) +
                     " right after init" +
                     (state_after_init_ == 0 ? " (this firmware starts once points are queued: 0 is accepted until "
                                               "the first is due)"
                                             : "") +
                     "; after each brake (tt_clear_servo_joint_buf) the driver reads TT's state and initialises TT "
                     "again if the clear ended it; a stop in contact is relieved by stop + moveByLine";
  if (clears_ended_tt_ + clears_kept_tt_ > 0) {
    note += "; clears so far: " + std::to_string(clears_ended_tt_) + " ended TT, " + std::to_string(clears_kept_tt_) +
            " kept it";
  }
  return note;
}

bool EliteRobot::fail(const std::string& why) {
  if (!failed_) {
    failed_ = true;
    error_ = why;
  }
  return false;
}

bool EliteRobot::handle_reply() {
  char text[200];
  const char* put = speed() ? "moveBySpeedl" : "tt_put_servo_joint_to_buf";
  // A TT target's (or speed command's) reply: replies come in request order, so one to a later target
  // means the earlier ones went unanswered.
  std::size_t k = 0;
  while (k < puts_.size && puts_.id[(puts_.head + k) % puts_.id.size()] != reply_.id) ++k;
  if (k < puts_.size) {
    if (k > 0) {
      std::snprintf(text, sizeof(text), "no reply to %s (target #%ld), a later one was answered", put,
                    puts_.target[puts_.head]);
      return fail(text);
    }
    const long target = puts_.target[puts_.head];
    puts_.head = (puts_.head + 1) % puts_.id.size();
    --puts_.size;
    if (!reply_.ok) {
      std::snprintf(text, sizeof(text), "controller error reply to %s (target #%ld rejected): ", put, target);
      return fail(text + reply_.error);
    }
    if (reply_.result.is_boolean() && !reply_.result.get<bool>()) {
      // Not an error reply, but not taken either (firmware answers so while TT is off).
      if (speed()) {
        std::snprintf(text, sizeof(text), "moveBySpeedl answered false (command #%ld rejected)", target);
        return fail(text);
      }
      std::snprintf(text, sizeof(text),
                    "tt_put_servo_joint_to_buf answered false (target #%ld rejected: the controller is not in "
                    "transparent transmission)",
                    target);
      return fail(text);
    }
    return true;
  }
  if (reply_.id == pending_poll_id_) {
    pending_poll_id_ = -1;
    if (!reply_.ok) return fail("controller error reply to get_transparent_transmission_state: " + reply_.error);
    bool on = false;
    if (reply_.result.is_boolean())
      on = reply_.result.get<bool>();
    else if (reply_.result.is_number())
      on = reply_.result.get<double>() != 0.0;
    else
      return fail("malformed reply to get_transparent_transmission_state: " + reply_.result.dump());
    // Off is expected while TT is set up again or a relief moves; otherwise the stream has ended.
    if (!on && link_ == Link::kOn && relief_ == Relief::kNone)
      return fail("the controller left transparent-transmission mode");
    return true;
  }
  if (reply_.id == init_id_) {
    init_id_ = -1;
    if (!reply_.ok)
      return fail("controller error reply to transparent_transmission_init (after a clear ended TT): " + reply_.error);
    if (reply_.result.is_boolean() && !reply_.result.get<bool>())
      return fail("transparent_transmission_init answered false (after a clear ended TT)");
    link_ = Link::kOn;
    running_by_s_ = 1e300;
    first_after_init_ = true;
    last_reinit_s_ = monitor_.now_s() - brake_s_;
    return true;
  }
  if (reply_.id == relief_stop_id_) {
    relief_stop_id_ = -1;
    if (!reply_.ok) return fail("relief: controller error reply to stop: " + reply_.error);
    relief_stop_ok_ = true;
    return true;
  }
  if (reply_.id == relief_move_id_) {
    relief_move_id_ = -1;
    if (!reply_.ok) return fail("relief: controller error reply to moveByLine (refused): " + reply_.error);
    if (reply_.result.is_boolean() && !reply_.result.get<bool>())
      return fail("relief: moveByLine answered false (refused)");
    relief_move_ok_ = true;
    return true;
  }
  // Not ours to await: an error without a request we know of is still the controller's
  // complaint; an ok reply to an earlier (timed-out) request is stale and skipped.
  if (!reply_.ok) return fail("controller error reply: " + reply_.error);
  return true;
}

bool EliteRobot::drain_replies(double timeout_margin_s) {
  char text[200];
  for (;;) {
    const auto status = rpc_.read_reply(0.0, reply_, scratch_);
    if (status == EliteRpcClient::ReadStatus::kTimeout) break;
    if (status != EliteRpcClient::ReadStatus::kReply) return fail(scratch_);
    if (!handle_reply()) return false;
  }
  const double now = monitor_.now_s();
  if (puts_.size > 0 && now - puts_.sent_s[puts_.head] > options_.stream_reply_timeout_s + timeout_margin_s) {
    std::snprintf(text, sizeof(text), "no reply to %s (target #%ld) within %.0f ms",
                  speed() ? "moveBySpeedl" : "tt_put_servo_joint_to_buf", puts_.target[puts_.head],
                  options_.stream_reply_timeout_s * 1e3);
    return fail(text);
  }
  if (pending_poll_id_ >= 0 && now - pending_since_s_ > options_.reply_timeout_s + timeout_margin_s) {
    return fail("no reply to get_transparent_transmission_state within " + std::to_string(options_.reply_timeout_s) +
                " s");
  }
  return true;
}

bool EliteRobot::call_in_loop(const char* method, const char* params, double timeout_s, RpcReply& out) {
  long id = -1;
  if (!rpc_.send_request(method, params, id, scratch_)) return fail(scratch_);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  for (;;) {
    const double left = std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count();
    const auto status = rpc_.read_reply(std::max(left, 0.0), reply_, scratch_);
    if (status == EliteRpcClient::ReadStatus::kTimeout) {
      char text[160];
      std::snprintf(text, sizeof(text), "no reply to %s within %.0f ms", method, timeout_s * 1e3);
      return fail(text);
    }
    if (status != EliteRpcClient::ReadStatus::kReply) return fail(scratch_);
    if (reply_.id == id) {
      out = reply_;
      return true;
    }
    if (!handle_reply()) return false;
  }
}

bool EliteRobot::send_init() {
  init_id_ = rpc_.next_id();
  const int n = std::snprintf(line_, sizeof(line_),
                              "{\"jsonrpc\":\"2.0\",\"method\":\"transparent_transmission_init\",\"params\":{"
                              "\"lookahead\":%ld,\"t\":%ld,\"smoothness\":%.6g,\"response_enable\":%d},\"id\":%ld}\n",
                              std::lround(options_.lookahead_s * 1e3), std::lround(options_.period_s * 1e3),
                              options_.smoothness, options_.tt_response ? 1 : 0, init_id_);
  if (!rpc_.send_line(line_, static_cast<std::size_t>(n), scratch_)) return fail(scratch_);
  link_ = Link::kInitialising;
  link_deadline_s_ = monitor_.now_s() + options_.reply_timeout_s;
  return true;
}

bool EliteRobot::advance(const EliteMonitorFrame& f) {
  const double now = monitor_.now_s();
  char text[200];
  if (relief_ == Relief::kStopping) {
    if (relief_stop_ok_ && f.robot_state == 0) {
      relief_move_id_ = rpc_.next_id();
      const int n = std::snprintf(line_, sizeof(line_),
                                  "{\"jsonrpc\":\"2.0\",\"method\":\"moveByLine\",\"params\":{\"targetPos\":[%.9f,%.9f,"
                                  "%.9f,%.9f,%.9f,%.9f,0,0],"
                                  "\"speed\":%.0f,\"speed_type\":0},\"id\":%ld}\n",
                                  q_relief_[0] / kDeg, q_relief_[1] / kDeg, q_relief_[2] / kDeg, q_relief_[3] / kDeg,
                                  q_relief_[4] / kDeg, q_relief_[5] / kDeg, relief_speed_mm_s_, relief_move_id_);
      if (!rpc_.send_line(line_, static_cast<std::size_t>(n), scratch_)) return fail(scratch_);
      relief_ = Relief::kMoving;
      relief_sent_s_ = now;
      relief_deadline_s_ = now + relief_move_s_ + options_.move_timeout_margin_s;
    } else if (now > relief_deadline_s_) {
      std::snprintf(text, sizeof(text), "relief: after stop the robot did not reach state 0 within %.0f ms (state %d)",
                    options_.tt_settle_timeout_s * 1e3, f.robot_state);
      return fail(text);
    }
  } else if (relief_ == Relief::kMoving) {
    if (f.robot_state == 3) relief_seen_moving_ = true;
    if (relief_move_ok_ && f.robot_state == 0 && (relief_seen_moving_ || now - relief_sent_s_ >= relief_move_s_)) {
      relief_ = Relief::kDone;
    } else if (now > relief_deadline_s_) {
      std::snprintf(text, sizeof(text), "relief: moveByLine did not end within %.0f ms (state %d)",
                    (relief_deadline_s_ - relief_sent_s_) * 1e3, f.robot_state);
      return fail(text);
    }
  }
  if (link_ == Link::kSettling) {
    if (f.robot_state == 0) return send_init();
    if (now > link_deadline_s_) {
      std::snprintf(text, sizeof(text),
                    "after tt_clear_servo_joint_buf ended transparent transmission the robot did not reach state 0 "
                    "within %.0f ms (state %d)",
                    options_.tt_settle_timeout_s * 1e3, f.robot_state);
      return fail(text);
    }
  } else if (link_ == Link::kInitialising && now > link_deadline_s_) {
    return fail("no reply to transparent_transmission_init (after a clear ended TT) within " +
                std::to_string(options_.reply_timeout_s) + " s");
  }
  return true;
}

bool EliteRobot::check_monitor(MonitorSnapshot& snap) {
  if (!monitor_.snapshot(snap, scratch_)) return fail(scratch_);
  const double now = monitor_.now_s();
  if (snap.frames == 0) return fail("no monitor frame received yet");
  char text[200];
  if (now - snap.fresh_rx_s > options_.monitor_stale_s) {
    if (snap.partial_bytes > 0) {
      std::snprintf(text, sizeof(text), "truncated monitor frame: %zu of %zu bytes, then nothing for %.1f ms",
                    snap.partial_bytes, snap.expected_bytes, (now - snap.rx_s) * 1e3);
    } else if (now - snap.rx_s <= options_.monitor_stale_s) {
      // Frames keep coming, but the controller's clock in them stands still: its state is not live.
      std::snprintf(text, sizeof(text),
                    "frozen monitor timestamp: frames keep coming but their timestamp has stayed at %llu ms for "
                    "%.1f ms (limit %.1f ms)",
                    static_cast<unsigned long long>(snap.frame.timestamp_ms), (now - snap.fresh_rx_s) * 1e3,
                    options_.monitor_stale_s * 1e3);
    } else {
      std::snprintf(text, sizeof(text), "stale monitor frame: no new frame for %.1f ms (limit %.1f ms)",
                    (now - snap.fresh_rx_s) * 1e3, options_.monitor_stale_s * 1e3);
    }
    return fail(text);
  }
  const EliteMonitorFrame& f = snap.frame;
  if (streaming_ && !held_) {
    const bool stopped_ok = speed() || link_ != Link::kOn || relief_ != Relief::kNone || snap.rx_s < running_by_s_;
    if (const char* problem = stream_state_problem(f, text, sizeof(text), stopped_ok)) return fail(problem);
    return true;
  }
  // Not streaming (before connect() finished, or held): only what forbids any use.
  if (f.has_estop && f.estop) return fail("the robot reports an emergency stop");
  if (f.collision) return fail("the robot reports a collision");
  return true;
}

bool EliteRobot::check_tracking(double t_frame_s) {
  // Where the TT model puts the arm at the frame's time, give or take one control period
  // plus one monitor frame (the frame's age, the transport, the tick's scheduling): the
  // targets due in [t − w, t + w], the last one due before, and the first one due after.
  // Between them the arm interpolates, so the measured joints must lie in their per-joint
  // range, to within max_tracking_error_rad. Holding still, the range is one point.
  // The controller's own smoothing lags the set-point behind the points (TT `smoothness`):
  // assumed at most smoothness × lookahead (a first-order lag whose constant is that share of
  // the buffer; not documented by Elite), so a clean scan is never taken for a stalled joint.
  const double w = options_.period_s + kMonitorFrameS + options_.smoothness * options_.lookahead_s;
  auto& tl = timeline_;
  const std::size_t cap = tl.due_s.size();
  while (tl.size >= 2 && tl.due_s[(tl.head + 1) % cap] <= t_frame_s - w) {
    tl.head = (tl.head + 1) % cap;
    --tl.size;
  }
  JointVector lo = tl.q[tl.head], hi = tl.q[tl.head];
  for (std::size_t k = 1; k < tl.size; ++k) {
    const std::size_t i = (tl.head + k) % cap;
    lo = lo.cwiseMin(tl.q[i]);
    hi = hi.cwiseMax(tl.q[i]);
    if (tl.due_s[i] > t_frame_s + w) break;  // the first one due after the window: included, then stop
  }
  for (int j = 0; j < 6; ++j) {
    const double q = q_measured_[j];
    const double off = q > hi[j] ? q - hi[j] : (q < lo[j] ? lo[j] - q : 0.0);
    if (off > options_.max_tracking_error_rad[j]) {
      char text[240];
      std::snprintf(text, sizeof(text),
                    "joint %d does not follow its command: measured %.3f deg, commanded %.3f..%.3f deg by now "
                    "(%.3f deg off, limit %.3f deg)",
                    j + 1, q / kDeg, lo[j] / kDeg, hi[j] / kDeg, off / kDeg, options_.max_tracking_error_rad[j] / kDeg);
      return fail(text);
    }
  }
  return true;
}

bool EliteRobot::read_state(RobotState& state) {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (failed_) return false;
  if (!rpc_.connected()) return fail("not connected");
  // The monitor first: when the robot stops itself (an e-stop, a collision) its frame names
  // why, while the error replies to the targets it then refuses would not.
  if (!check_monitor(snap_)) return false;
  if (!drain_replies()) return false;
  if (streaming_ && !held_ && !advance(snap_.frame)) return false;
  for (int i = 0; i < 6; ++i) q_measured_[i] = snap_.frame.joints_deg[static_cast<std::size_t>(i)] * kDeg;
  if (streaming_ && !held_ && relief_ == Relief::kNone &&
      !(speed() ? check_speed_tracking(snap_.rx_s) : check_tracking(snap_.rx_s)))
    return false;
  state.q = q_measured_;
  state.tcp_RB =
      options_.pose_from_controller ? elite_pose_to_si(snap_.frame.tcp_mm_rad.data()) : tcp_from_joints(q_measured_);
  state.stamp_s = snap_.rx_s;
  return true;
}

bool EliteRobot::send_target(const Pose& tcp_RB) {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (failed_) return false;
  if (held_) return fail("the robot is holding after a protective stop");
  if (!streaming_) return fail("not streaming (connect() first)");
  // A relief moves the arm by itself; while TT is set up again after a clear that ended it,
  // no target can be taken: the arm rests where it stopped (the controller integrates from
  // the measured pose), and the targets go out again once the init has answered.
  if (relief_ != Relief::kNone) return true;
  if (link_ != Link::kOn) return drain_replies(options_.period_s);
  // Replies are read here too (a caller may stream several targets between reads), but
  // the reply timeouts are judged here one period late: read_state() should find them
  // first, so that the failure reaches the controller in its tick (and the tick log's row).
  if (!drain_replies(options_.period_s)) return false;
  if (speed()) return send_speed(tcp_RB);
  // Target of the URDF tip: T_tip = T_tcp · T_tool⁻¹.
  Pose tip;
  tip.q = (tcp_RB.q * options_.tool_in_tip.q.conjugate()).normalized();
  tip.p = tcp_RB.p - tip.q * options_.tool_in_tip.p;
  if (!chain_.ik(ws_, tip, q_seed_, q_solution_, options_.ik))
    return fail("IK did not converge for the target " + format_pose(tcp_RB));
  for (int i = 0; i < 6; ++i) {
    if (std::fabs(q_solution_[i] - q_seed_[i]) > max_step_rad_[i]) {
      char text[160];
      std::snprintf(text, sizeof(text), "IK solution moves joint %d by %.3f rad in one period (limit %.3f)", i + 1,
                    q_solution_[i] - q_seed_[i], max_step_rad_[i]);
      return fail(text);
    }
  }
  if (options_.tt_response && puts_.size == puts_.id.size()) return fail("too many TT targets left unanswered");
  const long id = rpc_.next_id();
  const int n = std::snprintf(line_, sizeof(line_),
                              "{\"jsonrpc\":\"2.0\",\"method\":\"tt_put_servo_joint_to_buf\",\"params\":{\"targetPos\":"
                              "[%.9f,%.9f,%.9f,%.9f,%.9f,%.9f]},\"id\":%ld}\n",
                              q_solution_[0] / kDeg, q_solution_[1] / kDeg, q_solution_[2] / kDeg,
                              q_solution_[3] / kDeg, q_solution_[4] / kDeg, q_solution_[5] / kDeg, id);
  const double now = monitor_.now_s();
  if (!rpc_.send_line(line_, static_cast<std::size_t>(n), scratch_)) return fail(scratch_);
  q_seed_ = q_solution_;
  ++targets_sent_;
  if (options_.tt_response) {
    const std::size_t i = (puts_.head + puts_.size) % puts_.id.size();
    puts_.id[i] = id;
    puts_.sent_s[i] = now;
    puts_.target[i] = targets_sent_;
    ++puts_.size;
  }
  // The TT model: due at max(arrival + lookahead, previous due + t).
  auto& tl = timeline_;
  const std::size_t cap = tl.due_s.size();
  if (tl.size == cap) {  // not read for a long while: forget the oldest point
    tl.head = (tl.head + 1) % cap;
    --tl.size;
  }
  const double due = std::max(now + options_.lookahead_s, tl.last_due_s + options_.period_s);
  if (first_after_init_) {
    // Some firmware reads state 0 until the first point is due: accepted until then.
    first_after_init_ = false;
    running_by_s_ = due + options_.period_s + kMonitorFrameS;
  }
  const std::size_t at = (tl.head + tl.size) % cap;
  tl.due_s[at] = due;
  for (int i = 0; i < 6; ++i) tl.q[at][i] = q_solution_[i];
  ++tl.size;
  tl.last_due_s = due;
  if (pending_poll_id_ < 0 && now - last_poll_s_ >= options_.state_poll_period_s) {
    pending_poll_id_ = rpc_.next_id();
    const int m = std::snprintf(line_, sizeof(line_),
                                "{\"jsonrpc\":\"2.0\",\"method\":\"get_transparent_transmission_state\",\"params\":{},"
                                "\"id\":%ld}\n",
                                pending_poll_id_);
    if (!rpc_.send_line(line_, static_cast<std::size_t>(m), scratch_)) return fail(scratch_);
    pending_since_s_ = now;
    last_poll_s_ = now;
  }
  return true;
}

bool EliteRobot::brake() {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (speed()) {
    // No buffer to discard: the twist now is replaced by the next tick's, taken from where the arm is.
    if (!streaming_ || held_ || failed_ || relief_ != Relief::kNone) return false;
    speed_ref_measured_ = true;
    return true;
  }
  if (!streaming_ || held_ || failed_ || relief_ != Relief::kNone || link_ != Link::kOn) return false;
  // The clear, then TT's state, each awaited here (two round trips in this tick; the replies
  // to targets still owed are handled on the way): whether a clear ends TT differs between
  // sources, so nothing after it assumes either.
  if (!call_in_loop("tt_clear_servo_joint_buf", "{\"clear\":0}", options_.stream_reply_timeout_s, own_reply_))
    return false;
  if (!own_reply_.ok) return fail("controller error reply to tt_clear_servo_joint_buf: " + own_reply_.error);
  if (!call_in_loop("get_transparent_transmission_state", "{}", options_.stream_reply_timeout_s, own_reply_))
    return false;
  if (!own_reply_.ok) return fail("controller error reply to get_transparent_transmission_state: " + own_reply_.error);
  bool on = false;
  if (own_reply_.result.is_boolean())
    on = own_reply_.result.get<bool>();
  else if (own_reply_.result.is_number())
    on = own_reply_.result.get<double>() != 0.0;
  else
    return fail("malformed reply to get_transparent_transmission_state: " + own_reply_.result.dump());
  // The TT set-point now (the model of the timeline's comment), where the arm stops.
  auto& tl = timeline_;
  const std::size_t cap = tl.due_s.size();
  const double now = monitor_.now_s();
  JointVector q_stop = tl.q[(tl.head + tl.size - 1) % cap];
  for (std::size_t k = 1; k < tl.size; ++k) {
    const std::size_t i = (tl.head + k) % cap, prev = (tl.head + k - 1) % cap;
    if (tl.due_s[i] <= now) continue;
    const double begin = std::max(tl.due_s[prev], tl.due_s[i] - options_.period_s);
    const double s = now <= begin ? 0.0 : std::min(1.0, (now - begin) / (tl.due_s[i] - begin));
    q_stop = tl.q[prev] + (tl.q[i] - tl.q[prev]) * s;
    break;
  }
  tl.head = 0;
  tl.size = 1;
  tl.due_s[0] = -1e300;
  tl.q[0] = q_stop;
  tl.last_due_s = -1e300;
  for (int i = 0; i < 6; ++i) q_seed_[i] = q_stop[i];
  if (on) {
    ++clears_kept_tt_;
  } else {
    // TT ended: it reads state 3 until the arm is in position, then 0; then TT is set up again.
    ++clears_ended_tt_;
    brake_s_ = now;
    link_ = Link::kSettling;
    link_deadline_s_ = now + options_.tt_settle_timeout_s;
  }
  return true;
}

bool EliteRobot::send_speed(const Pose& tcp_RB) {
  const auto& o = options_;
  // The twist the controller asked for: from its reference to the target in one period, in RB.
  const Pose ref = o.speed_from_measured || speed_ref_measured_ ? tcp_from_joints(q_measured_) : speed_ref_;
  Twist v;
  v.head<3>() = (tcp_RB.p - ref.p) / o.period_s;
  const Eigen::AngleAxisd turn(tcp_RB.q.normalized() * ref.q.normalized().conjugate());
  v.tail<3>() = turn.axis() * (turn.angle() / o.period_s);
  const double lin = v.head<3>().norm(), rot = v.tail<3>().norm();
  char text[200];
  if (!(lin <= o.speed_max_m_s) || !(rot <= o.speed_max_rad_s)) {
    std::snprintf(text, sizeof(text),
                  "speed command of %.4f m/s, %.4f rad/s exceeds the limits (speed_max %.3f m/s, %.3f rad/s)", lin, rot,
                  o.speed_max_m_s, o.speed_max_rad_s);
    return fail(text);
  }
  if (puts_.size == puts_.id.size()) return fail("too many moveBySpeedl commands left unanswered");
  // On the wire: mm/s, mm/s²; the rotation in rad/s (the manual) or deg/s (the SDK's docstring).
  const double r = o.speed_rotation_in_degrees ? 1.0 / kDeg : 1.0;
  const long id = rpc_.next_id();
  const int n = std::snprintf(line_, sizeof(line_),
                              "{\"jsonrpc\":\"2.0\",\"method\":\"moveBySpeedl\",\"params\":{\"v\":[%.6f,%.6f,%.6f,%.9f,"
                              "%.9f,%.9f],\"acc\":%.9g,\"arot\":%.9g,\"t\":%.9g},\"id\":%ld}\n",
                              v[0] * 1e3, v[1] * 1e3, v[2] * 1e3, v[3] * r, v[4] * r, v[5] * r, o.speed_acc_m_s2 * 1e3,
                              o.speed_arot_rad_s2 * r, o.speed_t_s, id);
  const double now = monitor_.now_s();
  if (!rpc_.send_line(line_, static_cast<std::size_t>(n), scratch_)) return fail(scratch_);
  ++targets_sent_;
  const std::size_t i = (puts_.head + puts_.size) % puts_.id.size();
  puts_.id[i] = id;
  puts_.sent_s[i] = now;
  puts_.target[i] = targets_sent_;
  ++puts_.size;
  if (!track_.command(now, v, o.speed_acc_m_s2, o.speed_arot_rad_s2, o.speed_t_s))
    return fail("speed channel model: commands pending beyond its capacity");
  window_speed_m_s_ = std::max(window_speed_m_s_, lin);
  window_speed_rad_s_ = std::max(window_speed_rad_s_, rot);
  speed_ref_ = tcp_RB;
  speed_ref_measured_ = false;
  return true;
}

bool EliteRobot::check_speed_tracking(double t_frame_s) {
  const auto& o = options_;
  const Pose measured = tcp_from_joints(q_measured_);
  Vec3 dp, dth;
  const double t = std::max(t_frame_s, track_.time_s());
  if (anchor_s_ < 0.0 || t_frame_s - anchor_s_ >= o.speed_track_window_s) {
    // A new window: the model starts again from the measured pose (its error would otherwise
    // integrate without bound: nothing here measures the arm's true delay frame by frame).
    track_.advance(t, dp, dth);
    anchor_s_ = t_frame_s;
    anchor_p_ = measured.p;
    anchor_q_ = measured.q;
    model_dp_.setZero();
    model_dq_ = Quat::Identity();
    window_speed_m_s_ = track_.twist().head<3>().norm();
    window_speed_rad_s_ = track_.twist().tail<3>().norm();
    return true;
  }
  track_.advance(t, dp, dth);
  model_dp_ += dp;
  const double a = dth.norm();
  if (a > 0.0) model_dq_ = (Quat(Eigen::AngleAxisd(a, dth / a)) * model_dq_).normalized();
  window_speed_m_s_ = std::max(window_speed_m_s_, track_.twist().head<3>().norm());
  window_speed_rad_s_ = std::max(window_speed_rad_s_, track_.twist().tail<3>().norm());
  // One period + one frame at the window's fastest speed: the frame's age, the tick's scheduling.
  const double slack_s = o.period_s + kMonitorFrameS;
  const double off = (measured.p - (anchor_p_ + model_dp_)).norm();
  const double limit = o.max_tracking_error_m + slack_s * window_speed_m_s_;
  char text[240];
  if (off > limit) {
    std::snprintf(text, sizeof(text),
                  "the TCP does not follow its speed commands: %.3f mm from the speed-channel model (limit %.3f mm: "
                  "max_tracking_error_m %.3f mm + one period and frame at %.1f mm/s)",
                  off * 1e3, limit * 1e3, o.max_tracking_error_m * 1e3, window_speed_m_s_ * 1e3);
    return fail(text);
  }
  const double turn_off = measured.q.angularDistance(model_dq_ * anchor_q_);
  const double turn_limit = o.max_tracking_error_rad.maxCoeff() + slack_s * window_speed_rad_s_;
  if (turn_off > turn_limit) {
    std::snprintf(text, sizeof(text),
                  "the TCP does not turn as its speed commands say: %.3f deg from the speed-channel model (limit "
                  "%.3f deg)",
                  turn_off / kDeg, turn_limit / kDeg);
    return fail(text);
  }
  return true;
}

bool EliteRobot::relieve(const Pose& tcp_RB, double speed_m_s) {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (failed_) return false;
  if (held_ || !streaming_) return fail("relief: the robot is not streaming (held or not connected)");
  if (!(speed_m_s > 0.0)) return fail("relief: the speed must be > 0 m/s");
  Pose tip;
  tip.q = (tcp_RB.q * options_.tool_in_tip.q.conjugate()).normalized();
  tip.p = tcp_RB.p - tip.q * options_.tool_in_tip.p;
  if (!chain_.ik(ws_, tip, q_measured_, q_relief_, options_.ik))
    return fail("relief: IK did not converge for the relief pose " + format_pose(tcp_RB));
  const Pose from = tcp_from_joints(q_measured_);
  relief_speed_mm_s_ = std::clamp(speed_m_s * 1e3, 1.0, 3000.0);  // moveByLine's range (mm/s)
  relief_move_s_ = (tcp_RB.p - from.p).norm() / (relief_speed_mm_s_ * 1e-3);
  // The queue cleared and the stream stopped (in every model `stop` ends TT), then the move
  // once the robot reads state 0 (advance()). The clear's reply is not awaited: an ok one is
  // skipped as stale, an error one is the controller's complaint.
  long clear_id = -1;
  if (!rpc_.send_request(speed() ? "stopl" : "tt_clear_servo_joint_buf",
                         speed() ? stopl_params_.c_str() : "{\"clear\":0}", clear_id, scratch_))
    return fail(scratch_);
  if (!rpc_.send_request("stop", "{}", relief_stop_id_, scratch_)) return fail(scratch_);
  relief_ = Relief::kStopping;
  relief_stop_ok_ = relief_move_ok_ = relief_seen_moving_ = false;
  relief_deadline_s_ = monitor_.now_s() + options_.tt_settle_timeout_s;
  link_ = Link::kOn;
  init_id_ = -1;
  return true;
}

void EliteRobot::send_hold_request(const char* method, const char* params, long& id, std::string& outcome) {
  std::string error;
  if (rpc_.connected() && rpc_.send_request(method, params, id, error)) return;
  // The command connection is gone (or never was): one fresh connection for the hold.
  try {
    rpc_.close();
    rpc_.connect(options_.address, options_.command_port, options_.hold_reply_timeout_s);
    if (rpc_.send_request(method, params, id, error)) return;
  } catch (const DriverError& e) {
    error = e.what();
  }
  id = -1;
  outcome = "not sent (" + error + ")";
}

void EliteRobot::hold() {
  const std::lock_guard<std::mutex> lock(mutex_);
  hold_locked();
}

void EliteRobot::hold_locked() {
  if (held_ || !streaming_) return;
  held_ = true;
  streaming_ = false;
  // The clear and the stop go out independently, back to back: a failed clear (an error
  // reply, no reply, a stale reply in the way) never keeps stop from being sent. Then both
  // replies are awaited by id within one short timeout; nothing here throws.
  // What has already arrived first: a dropped connection shows here (and is reconnected).
  std::string error;
  for (int k = 0; k < 64 && rpc_.connected(); ++k) {
    const auto status = rpc_.read_reply(0.0, reply_, error);
    if (status == EliteRpcClient::ReadStatus::kTimeout) break;
    if (status == EliteRpcClient::ReadStatus::kMalformed) rpc_.discard_input();
  }
  rpc_.discard_input();
  long clear_id = -1, stop_id = -1;
  std::string clear_outcome, stop_outcome;
  bool resent = false;
  // The speed channel: stopl (decelerate at speed_acc), then stop.
  const char* first = speed() ? "stopl" : "tt_clear_servo_joint_buf";
  const char* first_params = speed() ? stopl_params_.c_str() : "{\"clear\":0}";
  send_hold_request(first, first_params, clear_id, clear_outcome);
  send_hold_request("stop", "{}", stop_id, stop_outcome);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(options_.hold_reply_timeout_s);
  while ((clear_id >= 0 && clear_outcome.empty()) || (stop_id >= 0 && stop_outcome.empty())) {
    const double left = std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count();
    const auto status = rpc_.read_reply(std::max(left, 0.0), reply_, error);
    if (status == EliteRpcClient::ReadStatus::kMalformed) {
      rpc_.discard_input();
      continue;
    }
    if (status == EliteRpcClient::ReadStatus::kClosed && !resent && stop_outcome.empty()) {
      // The connection died under the requests: once more on a fresh one.
      resent = true;
      clear_outcome.clear();
      send_hold_request(first, first_params, clear_id, clear_outcome);
      send_hold_request("stop", "{}", stop_id, stop_outcome);
      continue;
    }
    if (status != EliteRpcClient::ReadStatus::kReply) break;  // timeout or connection gone
    std::string* outcome = reply_.id == clear_id ? &clear_outcome : reply_.id == stop_id ? &stop_outcome : nullptr;
    if (outcome) *outcome = reply_.ok ? "ok" : "error reply: " + reply_.error;
    // Any other id: a stale reply to an earlier request, skipped.
  }
  const auto unanswered = [&](std::string& outcome) {
    if (outcome.empty()) {
      char text[64];
      std::snprintf(text, sizeof(text), "sent, no reply within %.0f ms", options_.hold_reply_timeout_s * 1e3);
      outcome = text;
    }
  };
  unanswered(clear_outcome);
  unanswered(stop_outcome);
  hold_report_ = std::string(first) + ": " + clear_outcome + "; stop: " + stop_outcome;
}

void EliteRobot::close() {
  const std::lock_guard<std::mutex> lock(mutex_);
  hold_locked();
  monitor_.stop();
  rpc_.close();
}

}  // namespace hrcscan::drivers
