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
//                  with response_enable 1, silence with 0; every later moveBySpeedl: an error reply
//   kNoReply       requests are still carried out (stop too) but never answered
//   kTtEnds        TT ends while robotState stays 3 (a controller that drops the stream
//                  without a state change): later puts are refused per EcTtBehaviour
// `stop` ends TT (and a point-to-point move) and returns a running or paused robot
// to state 0; it leaves a latched e-stop, alarm or collision in place (only
// clearAlarm, or releasing the e-stop, would).
//
// Where public sources disagree on what a real EC does, EcTtBehaviour chooses
// (README "Elite conformance" cites each source); the environment variable
// HRCSCAN_EC_MODEL picks a named model for a whole test binary (ctest -L
// conformance runs the emulator tests under each).
//
// Point-to-point motion (Elite's JSON-RPC moveByJoint / moveByLine, as Elite's
// Python SDK sends them: targetPos joints in degrees, speed in % of the joint
// speed limits / in mm/s): refused while TT is on or the robot is not stopped;
// robotState 3 while moving, 0 once there. moveByJoint interpolates the joints;
// moveByLine moves the TCP on the straight line (orientation by slerp) by IK.
//
// Speed commands (Elite's JSON-RPC moveBySpeedl / stopl, manual §2.2.3.16–19; the params as
// Elite's Python SDK sends them, JunJie-zhang-o/eliterobot elite/_move.py: {"v": [6], "acc",
// "arot", "t"}, stopl {"acc"}): the TCP twist in RB, v[0..2] in mm/s and acc in mm/s²; v[3..5]
// and arot in rad/s and rad/s² (issue 22, after the manual) or deg/s and deg/s² (the SDK's
// docstring) as EcSpeedBehaviour chooses. The arm plays them as core/robot/speed_channel.hpp
// models (a delay, acceleration limits, the hold t, then to rest): robotState 3 while it moves,
// 0 once at rest. Refused while TT is on or a point-to-point move runs; `stop` halts at once.
//
// A second client on the command port while one is served is accepted and closed
// at once (as a real controller does); the first goes on being served.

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
#include "core/robot/speed_channel.hpp"

namespace hrcscan::emulator {

/// The TT behaviours the evidence allows (DESIGN.md "Robot timing").
struct EcTtBehaviour {
  /// tt_clear_servo_joint_buf while TT is on. false: empties the buffer, TT goes on (our first
  /// model). true: ends TT; robotState stays 3 until the arm is in position (`clear_settle_s`),
  /// then 0; get_transparent_transmission_state answers 0 and puts are refused until the next
  /// init (an independent MuJoCo EC emulator's record of firmware V3.11.2; Elite's Python SDK
  /// clears while the state reads 1, then inits again).
  bool clear_ends_tt = false;
  double clear_settle_s = 0.06;
  /// Right after transparent_transmission_init. false: robotState 3 at once. true: 0 until
  /// lookahead/t points are queued or the first is due (a forum report: the arm starts only then).
  bool idle_until_queued = false;
  /// A put while TT is off. false: an error reply. true: "result":"false" (V3.11.2).
  bool put_off_answers_false = false;
  /// The buffer running dry (no point for longer than t after the last was reached) while TT
  /// is on. false: TT goes on, the arm holds (the evidence). true: TT ends (state 0).
  bool underflow_ends_tt = false;
};

/// The named models: "keeps" (our first: the clear keeps TT), "v3_11_2" (the clear ends TT,
/// state 0 after init until points are queued, a put while off answers false), "strict" (as
/// v3_11_2, a put while off is an error and underflow ends TT). Throws on another name.
EcTtBehaviour ec_tt_model(const std::string& name);
/// The model HRCSCAN_EC_MODEL names ("keeps" when unset).
EcTtBehaviour ec_tt_model_from_env();
/// HRCSCAN_EC_MODEL's value, "keeps" when unset (for test output).
std::string ec_tt_model_name();

/// The speed channel's behaviour (moveBySpeedl): what the arm does, whatever the command asks.
struct EcSpeedBehaviour {
  double delay_s = 0.02;            ///< from a command's arrival to the twist starting to change
  double acc_limit_m_s2 = 2.0;      ///< the arm's translational acceleration limit
  double arot_limit_rad_s2 = 10.0;  ///< and rotational
  /// v[3..5] in deg/s and arot in deg/s² (Elite's Python SDK docstring) instead of rad/s, rad/s².
  bool rotation_in_degrees = false;
};

struct EcEmulatorOptions {
  std::filesystem::path urdf;
  std::string tip_link;                      ///< "" = the single leaf
  JointVector q0_rad = JointVector::Zero();  ///< the arm's start joints
  int robot_mode = 2;                        ///< 0 teach, 1 play, 2 remote
  int robot_state = 0;                       ///< at start: 0 stop, or a latched 4 (alarm) / 5 (collision) / 2 (e-stop)
  /// The e-stop pressed while robotState reads 4 (alarm), as some firmware reports it: the
  /// monitor's emergencyStopState is 1 and clearAlarm does not clear it.
  bool estop_reads_as_alarm = false;
  bool motors_synced = false;         ///< false: the driver must call syncMotorStatus
  bool servo_on = false;              ///< false: the driver must call set_servo_status
  double servo_on_delay_s = 0.03;     ///< set_servo_status takes effect after this
  std::size_t frame_extra_bytes = 0;  ///< trailing bytes after the 607 known ones
  double frame_period_s = 0.008;
  std::uint16_t command_port = 0;  ///< 0: ephemeral (tests); 8055 for a loopback demo
  std::uint16_t monitor_port = 0;  ///< 0: ephemeral; 8056 for a loopback demo
  EcTtBehaviour tt = ec_tt_model_from_env();
  EcSpeedBehaviour speed;
};

enum class EcFault {
  kDropConnection,
  kErrorReply,
  kMalformedJson,
  kTruncatedFrame,
  kEstop,
  kCollision,
  kAlarm,
  kPause,
  kStopped,
  kServoOff,
  kModeChange,
  kMotorUnsync,
  kFrozenTimestamp,
  kRejectTargets,
  kNoReply,
  kTtEnds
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
  /// When `method` was first called (nullopt: never).
  std::optional<Clock::time_point> first_call_time(const std::string& method) const;
  /// When `method` was last called (nullopt: never).
  std::optional<Clock::time_point> last_call_time(const std::string& method) const;
  /// The arm's joints now (rad).
  JointVector joints_rad();
  bool tt_active() const;
  /// True while a moveByJoint / moveByLine is under way.
  bool moving() const;
  /// True while the arm moves under speed commands (moveBySpeedl): not yet at rest.
  bool speed_moving() const;
  /// The moveBySpeedl commands received: arrival and the twist in SI (m/s, rad/s), in order.
  std::vector<std::pair<Clock::time_point, Twist>> speed_commands() const;
  /// When the arm last came to rest after speed commands (nullopt: not since the last one).
  std::optional<Clock::time_point> speed_rest_time() const;
  /// Second command-port clients accepted and closed at once so far.
  long refused_clients() const { return refused_clients_.load(); }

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
  void halt_arm(Clock::time_point now);    // mutex held: hold where it is, buffer cleared, no move
  /// mutex held: starts a point-to-point move (returns the error text, "" if started).
  std::string start_move(const std::string& method, const nlohmann::json& params, Clock::time_point now);
  void end_tt(double t_s);                                      // mutex held: TT off (a clear that ends it, underflow)
  std::vector<std::uint8_t> make_frame(Clock::time_point now);  // mutex held
  double seconds(Clock::time_point t) const { return std::chrono::duration<double>(t - start_).count(); }

  EcEmulatorOptions options_;
  ChainKinematics chain_;  ///< under mutex_
  Clock::time_point start_;
  drivers::Socket command_listener_;
  drivers::Socket monitor_listener_;
  std::uint16_t command_port_ = 0;
  std::uint16_t monitor_port_ = 0;
  std::thread command_thread_;
  std::thread monitor_thread_;
  std::atomic<bool> stop_{false};
  std::atomic<int> drop_generation_{0};  ///< incremented by each kDropConnection
  std::atomic<long> refused_clients_{0};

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
  double settle_until_s_ = -1.0;  ///< a clear that ended TT: robotState 3 until then, then 0
  bool tt_played_ = false;        ///< a point was reached since the init (underflow is judged after)
  // Point-to-point move: from q_prev_ (joints) or the start TCP (line), over [move_t0_s_, + move_dur_s_].
  bool moving_ = false;
  bool move_line_ = false;
  double move_t0_s_ = 0.0, move_dur_s_ = 0.0;
  JointVector move_from_q_, move_to_q_;
  Pose move_from_tcp_, move_to_tcp_;
  // Arm.
  JointVector q_prev_;
  double p_prev_s_ = 0.0;
  std::deque<std::pair<double, JointVector>> points_;  // (due time s, joints rad)
  double last_due_s_ = -1e9;
  JointVector q_now_;
  // Speed channel: the model, the TCP it integrates (from where the arm was at the first command).
  SpeedChannel speed_;
  bool speed_active_ = false;
  Pose speed_tcp_;
  std::vector<std::pair<Clock::time_point, Twist>> speed_commands_;
  std::optional<Clock::time_point> speed_rest_;
};

}  // namespace hrcscan::emulator
