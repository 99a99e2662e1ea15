#include "tests/emulator/ec_controller_emulator.hpp"

#include <poll.h>
#include <sys/socket.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

#include "core/control/euler_angles.hpp"
#include "core/drivers/byte_order.hpp"

namespace hrcscan::emulator {

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

/// Appends big-endian fields in the SDK's order.
class FrameWriter {
 public:
  explicit FrameWriter(std::vector<std::uint8_t>& out) : out_(out) {}
  void u8(std::uint8_t v) { out_.push_back(v); }
  void u32(std::uint32_t v) { put<std::uint32_t>(v); }
  void u64(std::uint64_t v) { put<std::uint64_t>(v); }
  void i32(std::int32_t v) { put<std::uint32_t>(static_cast<std::uint32_t>(v)); }
  void f64(double v) {
    std::uint64_t bits;
    std::memcpy(&bits, &v, 8);
    put<std::uint64_t>(bits);
  }

 private:
  template <typename T>
  void put(T v) {
    const std::size_t at = out_.size();
    out_.resize(at + sizeof(T));
    drivers::store_be<T>(out_.data() + at, v);
  }
  std::vector<std::uint8_t>& out_;
};

std::string result_reply(const nlohmann::json& id, const nlohmann::json& result) {
  // The controller encodes every result as a JSON string.
  return nlohmann::json{{"jsonrpc", "2.0"}, {"result", result.dump()}, {"id", id}}.dump();
}

std::string error_reply(const nlohmann::json& id, int code, const std::string& message) {
  return nlohmann::json{{"jsonrpc", "2.0"}, {"error", {{"code", code}, {"message", message}}}, {"id", id}}.dump();
}

bool send_text(int fd, const std::string& text) {
  std::string error;
  return drivers::send_all(fd, text.data(), text.size(), 0.5, error);
}

}  // namespace

EcTtBehaviour ec_tt_model(const std::string& name) {
  EcTtBehaviour b;
  if (name == "keeps") return b;
  if (name == "v3_11_2" || name == "strict") {
    b.clear_ends_tt = true;
    b.idle_until_queued = true;
    b.put_off_answers_false = name == "v3_11_2";
    b.underflow_ends_tt = name == "strict";
    return b;
  }
  throw std::invalid_argument("HRCSCAN_EC_MODEL: unknown EC model '" + name + "' (expected keeps, v3_11_2 or strict)");
}

std::string ec_tt_model_name() {
  const char* name = std::getenv("HRCSCAN_EC_MODEL");
  return name && *name ? name : "keeps";
}

EcTtBehaviour ec_tt_model_from_env() { return ec_tt_model(ec_tt_model_name()); }

EcControllerEmulator::EcControllerEmulator(EcEmulatorOptions options)
    : options_(std::move(options)),
      chain_(SerialChain::from_urdf_file(options_.urdf, "", options_.tip_link)),
      start_(Clock::now()),
      motors_synced_(options_.motors_synced),
      servo_on_(options_.servo_on),
      speed_(
          SpeedChannelLimits{options_.speed.delay_s, options_.speed.acc_limit_m_s2, options_.speed.arot_limit_rad_s2}) {
  command_listener_ = drivers::tcp_listen("127.0.0.1", options_.command_port);
  monitor_listener_ = drivers::tcp_listen("127.0.0.1", options_.monitor_port);
  command_port_ = drivers::local_port(command_listener_);
  monitor_port_ = drivers::local_port(monitor_listener_);
  q_prev_ = options_.q0_rad;
  q_now_ = options_.q0_rad;
  robot_mode_ = options_.robot_mode;
  robot_state_ = options_.robot_state;
  estop_ = robot_state_ == 2 || (robot_state_ == 4 && options_.estop_reads_as_alarm);
  collision_ = robot_state_ == 5;
  command_thread_ = std::thread([this] { command_loop(); });
  monitor_thread_ = std::thread([this] { monitor_loop(); });
}

EcControllerEmulator::~EcControllerEmulator() {
  stop_ = true;
  if (command_thread_.joinable()) command_thread_.join();
  if (monitor_thread_.joinable()) monitor_thread_.join();
}

void EcControllerEmulator::inject(EcFault fault) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto now = Clock::now();
  update_arm(now);
  switch (fault) {
    case EcFault::kErrorReply:
    case EcFault::kMalformedJson:
    case EcFault::kTruncatedFrame:
      armed_ = fault;
      return;
    case EcFault::kDropConnection:
      ++drop_generation_;
      break;
    case EcFault::kEstop:
      estop_ = true;
      robot_state_ = 2;
      tt_active_ = false;
      halt_arm(now);
      break;
    case EcFault::kCollision:
      collision_ = true;
      robot_state_ = 5;
      tt_active_ = false;
      halt_arm(now);
      break;
    case EcFault::kAlarm:
      robot_state_ = 4;
      tt_active_ = false;
      halt_arm(now);
      break;
    case EcFault::kPause:
      robot_state_ = 1;
      halt_arm(now);
      break;
    case EcFault::kStopped:
      robot_state_ = 0;
      tt_active_ = false;
      halt_arm(now);
      break;
    case EcFault::kServoOff:
      servo_on_ = false;
      servo_requested_ = false;
      halt_arm(now);
      break;
    case EcFault::kModeChange:
      robot_mode_ = 1;
      break;
    case EcFault::kMotorUnsync:
      motors_synced_ = false;
      break;
    case EcFault::kFrozenTimestamp:
      frozen_ = true;
      break;
    case EcFault::kRejectTargets:
      reject_targets_ = true;
      break;
    case EcFault::kNoReply:
      no_reply_ = true;
      break;
    case EcFault::kTtEnds:
      tt_active_ = false;
      break;
  }
  fault_time_ = now;
}

void EcControllerEmulator::halt_arm(Clock::time_point now) {
  q_prev_ = q_now_;
  p_prev_s_ = seconds(now);
  points_.clear();
  last_due_s_ = -1e9;
  moving_ = false;
  speed_.reset(seconds(now));
  if (speed_active_) speed_rest_ = now;
  speed_active_ = false;
}

void EcControllerEmulator::end_tt(double t_s) {
  tt_active_ = false;
  // The arm comes to rest where its set-point is: robotState 3 until it is "in position".
  settle_until_s_ = t_s + options_.tt.clear_settle_s;
}

bool EcControllerEmulator::speed_moving() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return speed_active_;
}

std::vector<std::pair<EcControllerEmulator::Clock::time_point, Twist>> EcControllerEmulator::speed_commands() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return speed_commands_;
}

std::optional<EcControllerEmulator::Clock::time_point> EcControllerEmulator::speed_rest_time() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return speed_rest_;
}

bool EcControllerEmulator::moving() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return moving_;
}

std::string EcControllerEmulator::start_move(const std::string& method, const nlohmann::json& params,
                                             Clock::time_point now) {
  if (tt_active_) return method + ": the robot is in transparent transmission";
  if (robot_state_ != 0) return method + ": the robot is not stopped (state " + std::to_string(robot_state_) + ")";
  if (!servo_on_) return method + ": servo is off";
  if (!params.contains("targetPos") || !params["targetPos"].is_array() || params["targetPos"].size() < 6 ||
      !params.contains("speed") || !params["speed"].is_number()) {
    return method + ": targetPos (>= 6 joints, deg) and speed expected";
  }
  JointVector target;
  for (int i = 0; i < 6; ++i) {
    const auto& v = params["targetPos"][static_cast<std::size_t>(i)];
    if (!v.is_number()) return method + ": targetPos holds a non-number";
    target[i] = v.get<double>() * kDeg;
  }
  const double speed = params["speed"].get<double>();
  move_from_q_ = q_now_;
  move_to_q_ = target;
  move_line_ = method == "moveByLine";
  double duration = 0.0;
  if (move_line_) {
    if (!(speed >= 1.0 && speed <= 3000.0)) return method + ": speed must be 1..3000 mm/s";
    move_from_tcp_ = chain_.fk(Eigen::VectorXd(q_now_));
    move_to_tcp_ = chain_.fk(Eigen::VectorXd(target));
    duration = (move_to_tcp_.p - move_from_tcp_.p).norm() / (speed * 1e-3);
  } else {
    if (!(speed > 0.0 && speed <= 100.0)) return method + ": speed must be in (0, 100] %";
    for (int i = 0; i < 6; ++i) {
      const double v = chain_.chain().joints()[static_cast<std::size_t>(i)].velocity_rad_s;
      duration = std::max(duration, std::fabs(target[i] - q_now_[i]) / ((v > 0.0 ? v : 3.0) * speed * 0.01));
    }
  }
  moving_ = true;
  move_t0_s_ = seconds(now);
  move_dur_s_ = std::max(duration, options_.frame_period_s);
  robot_state_ = 3;
  return "";
}

long EcControllerEmulator::calls(const std::string& method) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return static_cast<long>(std::count(methods_.begin(), methods_.end(), method));
}

int EcControllerEmulator::robot_state() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return robot_state_;
}

std::optional<EcControllerEmulator::Clock::time_point> EcControllerEmulator::fault_time() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return fault_time_;
}

std::vector<std::string> EcControllerEmulator::methods() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return methods_;
}

nlohmann::json EcControllerEmulator::last_params(const std::string& method) const {
  std::lock_guard<std::mutex> lock(mutex_);
  for (auto it = params_.rbegin(); it != params_.rend(); ++it) {
    if (it->first == method) return it->second;
  }
  return nullptr;
}

std::vector<std::vector<double>> EcControllerEmulator::tt_targets_deg() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return targets_;
}

std::vector<EcControllerEmulator::Clock::time_point> EcControllerEmulator::tt_target_times() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return target_times_;
}

std::optional<EcControllerEmulator::Clock::time_point> EcControllerEmulator::first_call_time(
    const std::string& method) const {
  std::lock_guard<std::mutex> lock(mutex_);
  for (std::size_t i = 0; i < methods_.size(); ++i) {
    if (methods_[i] == method) return call_times_[i];
  }
  return std::nullopt;
}

std::optional<EcControllerEmulator::Clock::time_point> EcControllerEmulator::last_call_time(
    const std::string& method) const {
  std::lock_guard<std::mutex> lock(mutex_);
  for (std::size_t i = methods_.size(); i-- > 0;) {
    if (methods_[i] == method) return call_times_[i];
  }
  return std::nullopt;
}

JointVector EcControllerEmulator::joints_rad() {
  std::lock_guard<std::mutex> lock(mutex_);
  update_arm(Clock::now());
  return q_now_;
}

bool EcControllerEmulator::tt_active() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return tt_active_;
}

void EcControllerEmulator::set_measured_joints(const JointVector& q_rad) {
  std::lock_guard<std::mutex> lock(mutex_);
  external_ = true;
  q_now_ = q_rad;
}

bool EcControllerEmulator::wait_target(std::size_t index, std::vector<double>& deg, double timeout_s) const {
  std::unique_lock<std::mutex> lock(mutex_);
  if (!target_cv_.wait_for(lock, std::chrono::duration<double>(timeout_s), [&] { return targets_.size() > index; })) {
    return false;
  }
  deg = targets_[index];
  return true;
}

void EcControllerEmulator::update_arm(Clock::time_point now) {
  const double tau = seconds(now);
  // The controller's state, whoever moves the arm.
  if (!tt_active_ && settle_until_s_ >= 0.0 && tau >= settle_until_s_) {
    settle_until_s_ = -1.0;
    if (robot_state_ == 3 && !moving_) robot_state_ = 0;
  }
  if (tt_active_ && robot_state_ == 0 && !points_.empty()) {
    // idle_until_queued: running once lookahead/t points wait or the first one is due.
    const auto wanted = static_cast<std::size_t>(std::ceil(tt_lookahead_s_ / tt_t_s_ - 1e-9));
    if (points_.size() >= wanted || points_.front().first <= tau) robot_state_ = 3;
  }
  if (moving_) {
    const double s = std::clamp((tau - move_t0_s_) / move_dur_s_, 0.0, 1.0);
    if (external_) {
      // moved by the outside model
    } else if (!move_line_) {
      q_now_ = move_from_q_ + (move_to_q_ - move_from_q_) * s;
    } else {
      Pose p;
      p.p = move_from_tcp_.p + (move_to_tcp_.p - move_from_tcp_.p) * s;
      p.q = move_from_tcp_.q.slerp(s, move_to_tcp_.q);
      Eigen::VectorXd q(6);
      if (chain_.ik(p, Eigen::VectorXd(q_now_), q, IkOptions{100, 1e-9, 1e-9, 1e-3})) q_now_ = q;
    }
    if (s >= 1.0) {
      moving_ = false;
      if (!external_) q_now_ = move_line_ ? q_now_ : move_to_q_;
      q_prev_ = q_now_;
      p_prev_s_ = tau;
      if (robot_state_ == 3) robot_state_ = 0;
    }
    return;
  }
  if (speed_active_) {
    Vec3 dp, dth;
    speed_.advance(tau, dp, dth);
    if (!external_) {
      speed_tcp_.p += dp;
      const double angle = dth.norm();
      if (angle > 0.0) speed_tcp_.q = (Quat(Eigen::AngleAxisd(angle, dth / angle)) * speed_tcp_.q).normalized();
      Eigen::VectorXd q(6);
      if (chain_.ik(speed_tcp_, Eigen::VectorXd(q_now_), q, IkOptions{100, 1e-9, 1e-9, 1e-3})) q_now_ = q;
      q_prev_ = q_now_;
      p_prev_s_ = tau;
    }
    if (!speed_.moving()) {
      speed_active_ = false;
      // Stamped at the update that found the arm at rest (one comes with every monitor frame).
      speed_rest_ = now;
      if (robot_state_ == 3) robot_state_ = 0;
    }
    return;
  }
  if (external_) return;
  while (!points_.empty() && points_.front().first <= tau) {
    p_prev_s_ = points_.front().first;
    q_prev_ = points_.front().second;
    points_.pop_front();
    tt_played_ = true;
  }
  if (points_.empty()) {
    q_now_ = q_prev_;
    if (options_.tt.underflow_ends_tt && tt_active_ && tt_played_ && tau > p_prev_s_ + tt_t_s_) {
      end_tt(tau);
      robot_state_ = 0;
      settle_until_s_ = -1.0;
    }
    return;
  }
  const auto& [due, q_next] = points_.front();
  const double begin = std::max(p_prev_s_, due - tt_t_s_);
  const double s = tau <= begin ? 0.0 : std::clamp((tau - begin) / (due - begin), 0.0, 1.0);
  q_now_ = q_prev_ + (q_next - q_prev_) * s;
}

std::string EcControllerEmulator::handle(const nlohmann::json& request, bool& reply) {
  reply = true;
  const nlohmann::json id = request.contains("id") ? request["id"] : nlohmann::json(nullptr);
  if (!request.contains("method") || !request["method"].is_string()) {
    return error_reply(id, -32600, "Invalid Request");
  }
  const std::string method = request["method"].get<std::string>();
  const nlohmann::json params = request.value("params", nlohmann::json::object());
  const auto now = Clock::now();
  std::lock_guard<std::mutex> lock(mutex_);
  methods_.push_back(method);
  call_times_.push_back(now);
  params_.emplace_back(method, params);
  update_arm(now);
  if (no_reply_) {
    reply = false;  // carried out below, never answered
  }
  if (armed_ == EcFault::kErrorReply) {
    armed_.reset();
    fault_time_ = now;
    return error_reply(id, -32000, "emulated controller error on " + method);
  }
  if (armed_ == EcFault::kMalformedJson) {
    armed_.reset();
    fault_time_ = now;
    return "{\"jsonrpc\":\"2.0\",\"result\":\"true\"\"id\":" + id.dump() + "}";
  }
  if (servo_requested_ && !servo_on_ &&
      std::chrono::duration<double>(now - servo_request_time_).count() >= options_.servo_on_delay_s) {
    servo_on_ = true;
  }
  if (method == "getRobotMode") return result_reply(id, robot_mode_);
  if (method == "clearAlarm") {
    if ((robot_state_ == 4 && !estop_) || robot_state_ == 5) robot_state_ = 0;
    collision_ = false;
    return result_reply(id, true);
  }
  if (method == "getMotorStatus") return result_reply(id, motors_synced_);
  if (method == "syncMotorStatus") {
    motors_synced_ = true;
    return result_reply(id, true);
  }
  if (method == "getServoStatus") return result_reply(id, servo_on_);
  if (method == "set_servo_status") {
    if (!params.contains("status") || !params["status"].is_number_integer()) {
      return error_reply(id, -32602, "set_servo_status: status missing");
    }
    if (robot_mode_ != 2) return error_reply(id, -32000, "not in remote mode");
    if (!motors_synced_) return error_reply(id, -32000, "motors not synchronised");
    if (params["status"].get<int>() == 1) {
      servo_requested_ = true;
      servo_request_time_ = now;
    } else {
      servo_requested_ = false;
      servo_on_ = false;
    }
    return result_reply(id, true);
  }
  if (method == "getRobotState") return result_reply(id, robot_state_);
  if (method == "get_joint_pos") {
    nlohmann::json q = nlohmann::json::array();
    for (int i = 0; i < 6; ++i) q.push_back(q_now_[i] / kDeg);
    q.push_back(0.0);
    q.push_back(0.0);
    return result_reply(id, q);
  }
  if (method == "get_tcp_pose") {
    const int unit = params.value("unit_type", 1);  // the SDK: radians unless unit_type 0
    const Pose tcp = chain_.fk(Eigen::VectorXd(q_now_));
    const EulerZyx e = euler_zyx_from_matrix(tcp.q.toRotationMatrix());
    const double a = unit == 0 ? 1.0 / kDeg : 1.0;
    return result_reply(id, nlohmann::json::array({tcp.p.x() * 1e3, tcp.p.y() * 1e3, tcp.p.z() * 1e3, e.roll * a,
                                                   e.pitch * a, e.yaw * a}));
  }
  if (method == "get_transparent_transmission_state") return result_reply(id, tt_active_ ? 1 : 0);
  if (method == "transparent_transmission_init") {
    const int t = params.value("t", -1);
    const int lookahead = params.value("lookahead", -1);
    const double smoothness = params.value("smoothness", -1.0);
    if (t < 2 || t > 100 || lookahead < 10 || lookahead > 1000 || smoothness < 0.0 || smoothness > 1.0) {
      return error_reply(id, -32602, "transparent_transmission_init: parameter out of range");
    }
    if (!servo_on_) return error_reply(id, -32000, "servo is off");
    if (robot_state_ != 0 || moving_)
      return error_reply(id, -32000, "transparent_transmission_init: robot not stopped");
    tt_t_s_ = t * 1e-3;
    tt_lookahead_s_ = lookahead * 1e-3;
    tt_active_ = true;
    tt_played_ = false;
    settle_until_s_ = -1.0;
    tt_response_enable_ = params.value("response_enable", 1) != 0;
    robot_state_ = options_.tt.idle_until_queued ? 0 : 3;
    q_prev_ = q_now_;
    p_prev_s_ = seconds(now);
    points_.clear();
    last_due_s_ = -1e9;
    return result_reply(id, true);
  }
  if (method == "tt_put_servo_joint_to_buf") {
    reply = reply && tt_response_enable_;
    if (reject_targets_) return error_reply(id, -32000, "tt_put_servo_joint_to_buf: target rejected");
    if (!tt_active_) {
      reply = !no_reply_;
      if (options_.tt.put_off_answers_false) return result_reply(id, false);
      return error_reply(id, -32000, "not in transparent transmission mode");
    }
    if (!params.contains("targetPos") || !params["targetPos"].is_array() || params["targetPos"].size() < 6) {
      reply = !no_reply_;
      return error_reply(id, -32602, "tt_put_servo_joint_to_buf: targetPos needs 6 joints");
    }
    std::vector<double> deg = params["targetPos"].get<std::vector<double>>();
    targets_.push_back(deg);
    target_times_.push_back(now);
    target_cv_.notify_all();
    JointVector q;
    for (int i = 0; i < 6; ++i) q[i] = deg[static_cast<std::size_t>(i)] * kDeg;
    const double due = std::max(seconds(now) + tt_lookahead_s_, last_due_s_ + tt_t_s_);
    if (points_.empty()) {
      // Moving from the held pose: the segment starts at the hold.
      p_prev_s_ = std::max(p_prev_s_, due - tt_t_s_);
    }
    points_.emplace_back(due, q);
    last_due_s_ = due;
    return result_reply(id, true);
  }
  if (method == "tt_clear_servo_joint_buf") {
    q_prev_ = q_now_;
    p_prev_s_ = seconds(now);
    points_.clear();
    last_due_s_ = -1e9;
    if (tt_active_ && options_.tt.clear_ends_tt) {
      end_tt(seconds(now));
      robot_state_ = robot_state_ == 0 ? 0 : 3;
    }
    return result_reply(id, true);
  }
  if (method == "moveByJoint" || method == "moveByLine") {
    const std::string refused = start_move(method, params, now);
    if (!refused.empty()) return error_reply(id, -32000, refused);
    return result_reply(id, true);
  }
  if (method == "moveBySpeedl" || method == "stopl") {
    const double rot = options_.speed.rotation_in_degrees ? kDeg : 1.0;  // the wire's rotation unit, in rad
    const auto number = [&](const char* key) {
      return params.contains(key) && params[key].is_number() ? params[key].get<double>() : -1.0;
    };
    if (reject_targets_ && method == "moveBySpeedl") return error_reply(id, -32000, "moveBySpeedl: command rejected");
    if (tt_active_) return error_reply(id, -32000, method + ": the robot is in transparent transmission");
    if (moving_) return error_reply(id, -32000, method + ": a point-to-point move is under way");
    if (!servo_on_) return error_reply(id, -32000, method + ": servo is off");
    if (robot_state_ != 0 && robot_state_ != 3)
      return error_reply(id, -32000, method + ": the robot is in state " + std::to_string(robot_state_));
    const double acc = number("acc");
    if (!(acc > 0.0)) return error_reply(id, -32602, method + ": acc (> 0, mm/s^2) expected");
    if (!speed_active_) {
      speed_.reset(seconds(now));
      speed_tcp_ = chain_.fk(Eigen::VectorXd(q_now_));
    }
    if (method == "stopl") {
      speed_.stop(seconds(now), acc * 1e-3, options_.speed.arot_limit_rad_s2);
      speed_active_ = true;
      return result_reply(id, true);
    }
    if (!params.contains("v") || !params["v"].is_array() || params["v"].size() != 6)
      return error_reply(id, -32602, "moveBySpeedl: v (6 numbers: mm/s, then rotation) expected");
    Twist v;
    for (int i = 0; i < 6; ++i) {
      const auto& x = params["v"][static_cast<std::size_t>(i)];
      if (!x.is_number()) return error_reply(id, -32602, "moveBySpeedl: v holds a non-number");
      v[i] = x.get<double>() * (i < 3 ? 1e-3 : rot);
    }
    const double t = number("t");
    if (!(t > 0.0)) return error_reply(id, -32602, "moveBySpeedl: t (> 0, s) expected");
    // arot is optional in the SDK: the arm's own limit without it.
    const double arot = params.contains("arot") ? number("arot") * rot : options_.speed.arot_limit_rad_s2;
    if (!(arot > 0.0)) return error_reply(id, -32602, "moveBySpeedl: arot must be > 0");
    speed_.command(seconds(now), v, acc * 1e-3, arot, t);
    speed_commands_.emplace_back(now, v);
    speed_active_ = true;
    speed_rest_.reset();
    robot_state_ = 3;
    return result_reply(id, true);
  }
  if (method == "stop") {
    halt_arm(now);
    tt_active_ = false;
    settle_until_s_ = -1.0;
    if (robot_state_ == 1 || robot_state_ == 3) robot_state_ = 0;  // latched 2, 4, 5 stay
    return result_reply(id, true);
  }
  return error_reply(id, -32601, "Method not found: " + method);
}

void EcControllerEmulator::command_loop() {
  while (!stop_) {
    if (drivers::wait_readable(command_listener_.fd(), 0.01) != drivers::WaitResult::kReady) continue;
    drivers::Socket client(::accept4(command_listener_.fd(), nullptr, nullptr, SOCK_CLOEXEC));
    if (!client.valid()) continue;
    const int generation = drop_generation_;
    std::string buffer;
    char chunk[4096];
    while (!stop_) {
      if (drop_generation_ != generation) {
        client.shutdown();
        break;
      }
      pollfd fds[2] = {{client.fd(), POLLIN, 0}, {command_listener_.fd(), POLLIN, 0}};
      if (::poll(fds, 2, 5) <= 0) continue;
      if ((fds[1].revents & POLLIN) && !(fds[0].revents & (POLLIN | POLLHUP | POLLERR))) {
        // A second client while one is served (and has not just hung up: then the new one is
        // the next to serve): accepted and closed at once, as a real EC does.
        drivers::Socket other(::accept4(command_listener_.fd(), nullptr, nullptr, SOCK_CLOEXEC));
        if (other.valid()) {
          ++refused_clients_;
          other.shutdown();
        }
      }
      if (!(fds[0].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      const ssize_t n = ::recv(client.fd(), chunk, sizeof(chunk), MSG_DONTWAIT);
      if (n == 0) break;
      if (n < 0) {
        if (errno == EAGAIN || errno == EINTR) continue;
        break;
      }
      buffer.append(chunk, static_cast<std::size_t>(n));
      std::size_t eol;
      bool alive = true;
      while (alive && (eol = buffer.find('\n')) != std::string::npos) {
        const std::string line = buffer.substr(0, eol);
        buffer.erase(0, eol + 1);
        nlohmann::json request = nlohmann::json::parse(line, nullptr, false);
        bool reply = true;
        const std::string text =
            request.is_discarded() ? error_reply(nullptr, -32700, "Parse error") : handle(request, reply);
        if (reply) alive = send_text(client.fd(), text + "\n");
      }
      if (!alive) break;
    }
  }
}

std::vector<std::uint8_t> EcControllerEmulator::make_frame(Clock::time_point now) {
  update_arm(now);
  const Pose tcp = chain_.fk(Eigen::VectorXd(q_now_));
  const EulerZyx e = euler_zyx_from_matrix(tcp.q.toRotationMatrix());
  const double pose[6] = {tcp.p.x() * 1e3, tcp.p.y() * 1e3, tcp.p.z() * 1e3, e.roll, e.pitch, e.yaw};
  std::vector<std::uint8_t> out;
  out.reserve(700);
  FrameWriter w(out);
  w.u32(0);                                                                         // MessageSize, patched below
  w.u64(1'700'000'000'000ull + static_cast<std::uint64_t>(seconds(now) * 1000.0));  // TimeStamp (ms)
  w.u8(0);                                                                          // autorun_cycleMode
  for (int i = 0; i < 8; ++i) w.f64(i < 6 ? q_now_[i] / kDeg : 0.0);                // machinePos (deg)
  for (double v : pose) w.f64(v);                                                   // machinePose (mm, rad)
  for (double v : pose) w.f64(v);                                           // machineUserPose (user frame = base)
  for (int i = 0; i < 8; ++i) w.f64(0.0);                                   // torque
  w.i32(robot_state_);                                                      // robotState
  w.i32(servo_on_ ? 1 : 0);                                                 // servoReady
  w.i32(motors_synced_ ? 1 : 0);                                            // can_motor_run
  for (int i = 0; i < 8; ++i) w.i32(0);                                     // motor_speed
  w.i32(robot_mode_);                                                       // robotMode
  for (int i = 0; i < 3; ++i) w.f64(0.0);                                   // analog_ioInput
  for (int i = 0; i < 5; ++i) w.f64(0.0);                                   // analog_ioOutput
  w.u64(0);                                                                 // digital_ioInput
  w.u64(0);                                                                 // digital_ioOutput
  w.u8(collision_ ? 1 : 0);                                                 // collision
  for (double v : pose) w.f64(v);                                           // machineFlangePose (approx.)
  for (double v : pose) w.f64(v);                                           // machineUserFlangePose
  w.u8(estop_ ? 1 : 0);                                                     // emergencyStopState
  w.f64(0.0);                                                               // tcp_speed
  for (int i = 0; i < 8; ++i) w.f64(0.0);                                   // joint_speed
  w.f64(0.0);                                                               // tcpacc
  for (int i = 0; i < 8; ++i) w.f64(0.0);                                   // jointacc
  for (std::size_t i = 0; i < options_.frame_extra_bytes; ++i) w.u8(0xA5);  // newer firmware's fields
  drivers::store_be<std::uint32_t>(out.data(), static_cast<std::uint32_t>(out.size()));
  return out;
}

void EcControllerEmulator::monitor_loop() {
  const auto period =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options_.frame_period_s));
  while (!stop_) {
    if (drivers::wait_readable(monitor_listener_.fd(), 0.01) != drivers::WaitResult::kReady) continue;
    drivers::Socket client(::accept4(monitor_listener_.fd(), nullptr, nullptr, SOCK_CLOEXEC));
    if (!client.valid()) continue;
    const int generation = drop_generation_;
    auto next = Clock::now();
    while (!stop_ && drop_generation_ == generation) {
      std::this_thread::sleep_until(next);
      const auto now = Clock::now();
      next += period;
      if (now - next > 10 * period) next = now + period;  // starved: resynchronise, don't burst
      std::vector<std::uint8_t> frame;
      bool truncate = false;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (frozen_ && !last_frame_.empty()) {
          frame = last_frame_;
        } else {
          frame = make_frame(now);
          last_frame_ = frame;
        }
        if (armed_ == EcFault::kTruncatedFrame) {
          armed_.reset();
          fault_time_ = now;
          truncate = true;
        }
      }
      const std::size_t n = truncate ? 200 : frame.size();
      std::string error;
      if (!drivers::send_all(client.fd(), frame.data(), n, 0.5, error)) break;
    }
    client.shutdown();
  }
}

}  // namespace hrcscan::emulator
