#pragma once
// A protocol-faithful stand-in for an Elite EC controller, for tests: the
// JSON-RPC command port (8055 role) and the 8 ms monitor port (8056 role),
// both on 127.0.0.1 with ephemeral ports, and a kinematic arm that follows
// the transparent-transmission joint targets at the configured lookahead.
//
// Arm model: the k-th TT point (joints q_k) is due at
//   P_k = max(arrival_k + lookahead, P_{k-1} + t)
// and the arm moves linearly to it during the t before P_k; with an empty
// buffer it holds. Monitor frames follow the SDK's field order (607 bytes,
// plus `frame_extra_bytes` of trailing data as newer firmware would send).
//
// TT replies: with response_enable 1 every tt_put_servo_joint_to_buf is
// answered; with 0 none is (Elite's documented behaviour), not even a
// rejection.
//
// Faults (inject()): drop both connections (once: later connections are
// served again); answer the next request with an error or with malformed JSON;
// send the next monitor frame truncated (then carry on with whole frames,
// desynchronising the stream). And, at once and latched as a controller would:
//   kEstop         robotState 2 and emergencyStopState 1; the arm halts; clearAlarm does not clear it
//   kCollision     robotState 5 and the collision flag; the arm halts; clearAlarm clears it
//   kAlarm         robotState 4 (error); the arm halts; clearAlarm clears it
//   kPause         robotState 1; the arm halts (TT stays active)
//   kStopped       robotState 0, TT inactive; the arm halts
//   kServoOff      servoReady 0; the arm halts
//   kModeChange    robotMode 1 (play: the pendant switched away from remote)
//   kMotorUnsync   can_motor_run 0
//   kFrozenTimestamp  every later monitor frame repeats the last one, timestamp included
//   kRejectTargets every later TT target is refused and not played: an error reply
//                  with response_enable 1, silence with 0
//   kNoReply       requests are still carried out (stop too) but never answered
// `stop` ends TT and returns a running or paused robot to state 0; it leaves a
// latched e-stop, alarm or collision in place (only clearAlarm, or releasing the
// e-stop, would).

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <condition_variable>
#include <deque>
#include <filesystem>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/drivers/posix_socket.hpp"
#include "core/robot/interfaces.hpp"
#include "core/robot/kinematics.hpp"

namespace hrcscan::emulator {

struct EcEmulatorOptions {
  std::filesystem::path urdf;
  std::string tip_link;                    ///< "" = the single leaf
  JointVector q0_rad = JointVector::Zero();  ///< the arm's start joints
  int robot_mode = 2;                      ///< 0 teach, 1 play, 2 remote
  int robot_state = 0;                     ///< at start: 0 stop, or a latched 4 (alarm) / 5 (collision) / 2 (e-stop)
  bool motors_synced = false;              ///< false: the driver must call syncMotorStatus
  bool servo_on = false;                   ///< false: the driver must call set_servo_status
  double servo_on_delay_s = 0.03;          ///< set_servo_status takes effect after this
  std::size_t frame_extra_bytes = 0;       ///< trailing bytes after the 607 known ones
  double frame_period_s = 0.008;
  std::uint16_t command_port = 0;  ///< 0: ephemeral (tests); 8055 for a loopback demo
  std::uint16_t monitor_port = 0;  ///< 0: ephemeral; 8056 for a loopback demo
};

enum class EcFault {
  kDropConnection, kErrorReply, kMalformedJson, kTruncatedFrame,
  kEstop, kCollision, kAlarm, kPause, kStopped, kServoOff, kModeChange, kMotorUnsync,
  kFrozenTimestamp, kRejectTargets, kNoReply
};

class EcControllerEmulator {
 public:
  using Clock = std::chrono::steady_clock;

  explicit EcControllerEmulator(EcEmulatorOptions options);
  ~EcControllerEmulator();
  EcControllerEmulator(const EcControllerEmulator&) = delete;
  EcControllerEmulator& operator=(const EcControllerEmulator&) = delete;

  std::uint16_t command_port() const { return command_port_; }
  std::uint16_t monitor_port() const { return monitor_port_; }

  /// Arms a fault; it takes effect at once (drop) or at the next request / frame.
  void inject(EcFault fault);
  /// When the armed fault took effect (nullopt: not yet).
  std::optional<Clock::time_point> fault_time() const;

  /// Methods called so far, in order.
  std::vector<std::string> methods() const;
  /// The params of the last call of `method` (null if never called).
  nlohmann::json last_params(const std::string& method) const;
  /// How often `method` was called so far.
  long calls(const std::string& method) const;
  /// The controller's robotState now.
  int robot_state() const;
  /// TT joint targets received (degrees, as on the wire).
  std::vector<std::vector<double>> tt_targets_deg() const;
  /// When each TT target arrived.
  std::vector<Clock::time_point> tt_target_times() const;
  /// When `method` was last called (nullopt: never).
  std::optional<Clock::time_point> last_call_time(const std::string& method) const;
  /// The arm's joints now (rad).
  JointVector joints_rad();
  bool tt_active() const;

  /// Hands the arm to an outside model (a simulator): from now on the monitor
  /// and get_joint_pos report these joints, and TT targets are only recorded.
  void set_measured_joints(const JointVector& q_rad);
  /// Waits up to `timeout_s` for TT target number `index` (0-based); copies it (degrees).
  bool wait_target(std::size_t index, std::vector<double>& deg, double timeout_s) const;

 private:
  void command_loop();
  void monitor_loop();
  std::string handle(const nlohmann::json& request, bool& reply);
  void update_arm(Clock::time_point now);  // mutex held
  void halt_arm(Clock::time_point now);    // mutex held: hold where it is, buffer cleared
  std::vector<std::uint8_t> make_frame(Clock::time_point now);  // mutex held
  double seconds(Clock::time_point t) const { return std::chrono::duration<double>(t - start_).count(); }

  EcEmulatorOptions options_;
  SerialChain chain_;
  Clock::time_point start_;
  drivers::Socket command_listener_;
  drivers::Socket monitor_listener_;
  std::uint16_t command_port_ = 0;
  std::uint16_t monitor_port_ = 0;
  std::thread command_thread_;
  std::thread monitor_thread_;
  std::atomic<bool> stop_{false};
  std::atomic<int> drop_generation_{0};  ///< incremented by each kDropConnection

  mutable std::mutex mutex_;
  mutable std::condition_variable target_cv_;
  bool external_ = false;
  std::optional<EcFault> armed_;
  std::optional<Clock::time_point> fault_time_;
  std::vector<std::string> methods_;
  std::vector<std::pair<std::string, nlohmann::json>> params_;
  std::vector<std::vector<double>> targets_;
  std::vector<Clock::time_point> target_times_;
  std::vector<Clock::time_point> call_times_;
  // Controller state.
  bool motors_synced_;
  bool servo_requested_ = false;
  Clock::time_point servo_request_time_;
  bool servo_on_;
  int robot_state_ = 0;
  bool tt_active_ = false;
  int robot_mode_ = 2;
  bool estop_ = false;
  bool collision_ = false;
  bool frozen_ = false;
  std::vector<std::uint8_t> last_frame_;
  bool reject_targets_ = false;
  bool no_reply_ = false;
  bool tt_response_enable_ = true;
  double tt_t_s_ = 0.01;
  double tt_lookahead_s_ = 0.4;
  // Arm.
  JointVector q_prev_;
  double p_prev_s_ = 0.0;
  std::deque<std::pair<double, JointVector>> points_;  // (due time s, joints rad)
  double last_due_s_ = -1e9;
  JointVector q_now_;
};

}  // namespace hrcscan::emulator
