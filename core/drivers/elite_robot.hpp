#pragma once
// hrcscan::RobotInterface on an Elite EC (EC63 / EC66 / EC612) controller:
// JSON-RPC commands on port 8055, the 8 ms state frames of port 8056, and
// transparent-transmission (TT) streaming of joint targets.
//
// Start-up (connect()): getRobotMode must be 2 (remote); getRobotState: an
// e-stop (2) refuses, a latched alarm (4) or collision (5) refuses and names
// it unless the operator asked for `clear_alarm` (deploy's --clear-alarm), then
// clearAlarm and the state must read 0; nothing clears an alarm by itself.
// getMotorStatus, and syncMotorStatus if the encoders are not synchronised;
// getServoStatus, and set_servo_status {"status":1} then poll getServoStatus;
// getRobotState must be 0 (stop); get_joint_pos and get_tcp_pose (checked
// against our URDF's forward kinematics); transparent_transmission_init
// {lookahead, t, smoothness, response_enable: 1}; then a monitor frame that
// passes the streaming whitelist below.
//
// Streaming: send_target() turns the Cartesian TCP target into joints by IK
// on the URDF chain and sends tt_put_servo_joint_to_buf {"targetPos": [deg]}
// without awaiting a reply; its reply (response_enable 1) is matched by id on
// later ticks: an error reply is a rejected target and stops, no reply within
// stream_reply_timeout_s stops. (With tt_response = false the controller sends
// none, as Elite documents for response_enable 0, and a rejected target is seen
// only by the tracking reflex below.) Every state_poll_period_s it asks
// get_transparent_transmission_state and collects that reply on later ticks.
//
// Reflexes, checked on every read_state() while streaming — each stops the
// stream, every later call returns false with the reason in last_error():
// - the monitor frame must show running (robotState 3), servo on, remote mode
//   (2), motors synchronised, no e-stop and no collision flag: a whitelist;
// - the monitor timestamp must advance (a frozen controller is stale);
// - |commanded − measured| per joint within max_tracking_error_rad, where
//   "commanded" is what the TT model says the arm plays at the frame's time
//   (see TargetTimeline below), not the newest target. Chosen over a bound by
//   the joint speed limits over the lookahead: at the EC66's 2.6 rad/s and a
//   0.1 s lookahead that bound is ~15°, blind to a stalled or refused joint,
//   while the due-now range is one point when holding still and about one
//   control period of motion wide when moving (± one period + one frame);
// - any error reply, malformed JSON, dropped connection, stale or truncated
//   monitor frame.
// The robot-state codes (0 stop, 1 pause, 2 e-stop, 3 running, 4 error/alarm,
// 5 collision) and that TT streaming reads as running are from Elite's public
// SDK / JSON-RPC documentation; unverified on a real controller here.
//
// Threads: every call is serialised by one mutex, so hold() may come from the
// Session's watchdog thread while the control thread is in (or between) the other
// calls; it then waits for the call in progress, whose every wait is bounded by
// its reply timeout (at most reply_timeout_s).
//
// hold(): tt_clear_servo_joint_buf and stop are sent independently on the open
// connection (a failed clear never keeps stop from being sent); only a dead command
// connection is reconnected, once, for them (a real EC accepts a second client on
// 8055 and closes it at once). Their replies are matched by id within
// hold_reply_timeout_s; hold_report() says what each got.
//
// What TT does is not settled (DESIGN.md "Robot timing"), so no step depends on one
// model: after a tt_clear_servo_joint_buf (brake) the driver asks
// get_transparent_transmission_state. TT still on: the stream goes on. TT ended (as
// firmware V3.11.2 is reported to do): no target goes out until the robot reads state
// 0 (it reads 3 until in position) and transparent_transmission_init has answered true,
// then streaming resumes; tt_clears_ended() counts what was seen. After any init the
// whitelist takes state 0 as well as 3 until the first queued point is due (a forum
// report: the arm starts once lookahead/t points wait). A put answered "false" is a
// rejected target (a stop, named), never accepted silently.
//
// relieve(): tt_clear_servo_joint_buf and stop, then (the robot at state 0)
// moveByLine to the relief pose at the relief speed: a point-to-point motion that does
// not depend on TT. read_state() supervises it (monitor: no e-stop, collision, alarm or
// pause; the move answered true; state 0 again within distance / speed +
// move_timeout_margin_s); hold() ends it.
//
// Speed channel (command_channel kSpeed; issue 22): no TT. Each send_target() turns the target
// into the TCP twist the controller asked for, (target − reference) / period in RB (reference:
// the previous target, or the measured pose with speed_from_measured, as the controller's
// target_base builds it; the measured pose after a brake), and sends moveBySpeedl {"v": [vx, vy,
// vz mm/s, wx, wy, wz], "acc": mm/s², "arot", "t": s} without awaiting its reply (matched by id
// later, like the TT puts: an error or "false" is a rejected command and stops). Elite's
// manual (§2.2.3.16–19, as issue 22 quotes it) gives the rotation in rad/s; Elite's Python SDK
// (JunJie-zhang-o/eliterobot, elite/_move.py, move_speed_l) documents deg/s and arot in deg/s²:
// speed_rotation_in_degrees chooses. A twist holds `speed_t_s` on the robot: if the ticks stop
// (a killed process) the arm decelerates to rest by itself. hold(): stopl {"acc"} and stop.
// brake(): nothing to discard (no buffer): the next twist is taken from the measured pose.
// The whitelist takes state 0 (at rest) as well as 3 (moving). The tracking reflex compares
// the measured TCP against the speed-channel model (core/robot/speed_channel.hpp: delay
// speed_delay_s, the commanded acc/arot, t) integrated from the measured pose, anchored again
// every speed_track_window_s: within max_tracking_error_m (and max_tracking_error_rad's
// largest entry for the orientation) plus what one period + one frame at the modelled speed moves.
// Which frame moveBySpeedl's v is in is not documented; RB is assumed (as UR's speedl; the SDK's
// keyboard example turns its command by a fixed rotation first). Unverified on a real EC.
//
// Units on the wire: joints in degrees; get_tcp_pose with unit_type 1 and the
// monitor's machinePose give x,y,z in mm and rx,ry,rz in rad, where
// R = Rz(rz)·Ry(ry)·Rx(rx). Everything here is SI with quaternions.

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <mutex>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/drivers/elite_monitor_stream.hpp"
#include "core/drivers/elite_rpc_client.hpp"
#include "core/robot/interfaces.hpp"
#include "core/robot/kinematics.hpp"
#include "core/robot/robot_timing.hpp"
#include "core/robot/speed_channel.hpp"

namespace hrcscan::drivers {

struct EliteRobotOptions {
  std::string address = "127.0.0.1";  ///< controller IPv4 address (numeric)
  std::uint16_t command_port = 8055;
  std::uint16_t monitor_port = 8056;
  double connect_timeout_s = 2.0;
  double reply_timeout_s = 0.5;         ///< every start-up command reply, and the TT state poll while streaming
  double stream_reply_timeout_s = 0.1;  ///< each TT target's reply while streaming (tt_response)
  double hold_reply_timeout_s = 0.1;    ///< hold(): the replies to tt_clear_servo_joint_buf and stop
  double servo_timeout_s = 5.0;         ///< set_servo_status until getServoStatus reports on
  double period_s = 0.02;               ///< the control period = TT sample time t (whole ms, 2–100)
  double lookahead_s = 0.1;             ///< TT lookahead (whole ms, 10–1000)
  double smoothness = 0.1;              ///< TT smoothness gain (0–1)
  /// No monitor frame with an advancing timestamp for this long: stale (the frames come every 8 ms).
  double monitor_stale_s = 0.04;
  double state_poll_period_s = 0.2;  ///< get_transparent_transmission_state while streaming
  /// A clear that ended TT: the robot must read state 0 within this long (then TT is initialised
  /// again), and relieve()'s stop likewise before its move.
  double tt_settle_timeout_s = 1.0;
  /// relieve(): the move must end within its distance / speed plus this (s).
  double move_timeout_margin_s = 1.0;
  /// clearAlarm: how long the controller takes to clear before the state is read again (the
  /// vendor's examples wait 0.5 s), and then re-read for at most this long in all.
  double clear_alarm_wait_s = 0.5;
  /// TT response_enable: true (1) = every target is answered, so a rejected one is seen at the next tick.
  bool tt_response = true;
  /// Per joint, the largest |commanded − measured| (rad) allowed while streaming (default 1 deg).
  JointVector max_tracking_error_rad = JointVector::Constant(3.14159265358979323846 / 180.0);
  /// The operator's explicit decision (deploy --clear-alarm) to clear a latched alarm or collision at start.
  bool clear_alarm = false;
  std::filesystem::path urdf;  ///< the arm's URDF (data/robots/elite_ec66.urdf)
  std::string base_link;       ///< "" = the URDF root
  std::string tip_link;        ///< "" = the single leaf (the tcp link of our URDF)
  Pose tool_in_tip;            ///< TCP in the tip link (identity when the URDF ends at the TCP)
  /// Where read_state's TCP pose comes from: our FK of the measured joints
  /// (consistent with our IK), or the controller's machinePose.
  bool pose_from_controller = false;
  /// Start-up check: FK of get_joint_pos vs get_tcp_pose must agree within these (<= 0: no check).
  double tcp_check_m = 0.002;
  double tcp_check_rad = 0.0175;
  /// IK of each target (tight: the wire carries 1e-9 deg, and the arm should get what the controller asked).
  IkOptions ik = IkOptions{100, 1e-9, 1e-9, 1e-3};
  /// An IK solution may move no joint faster than this fraction of its URDF velocity limit.
  double max_joint_speed_fraction = 1.0;
  /// TT (transparent transmission of joint targets) or speed (moveBySpeedl per tick).
  CommandChannel command_channel = CommandChannel::kTt;
  /// Speed channel: each command's t (s): the twist holds this long without a newer one.
  double speed_t_s = 0.06;
  /// Speed channel: the acc / arot of each moveBySpeedl and of stopl (m/s², rad/s²).
  double speed_acc_m_s2 = 1.0;
  double speed_arot_rad_s2 = 5.0;
  /// Speed channel: rotation on the wire in deg/s, deg/s² (Elite's Python SDK) instead of rad (the manual).
  bool speed_rotation_in_degrees = false;
  /// Speed channel: the twist is taken from the measured pose (target_base current_pose), not the previous target.
  bool speed_from_measured = false;
  /// Speed channel: a twist faster than these stops (m/s, rad/s).
  double speed_max_m_s = 0.25;
  double speed_max_rad_s = 1.0;
  /// Speed channel, tracking reflex: the model's delay (timing.speed_delay_s, identify-latency),
  /// the TCP position tolerance (m) and how often the model is anchored on the measured pose (s).
  double speed_delay_s = 0.02;
  double max_tracking_error_m = 0.002;
  double speed_track_window_s = 0.25;
  /// Time origin of the stamps (the session clock's start).
  std::chrono::steady_clock::time_point epoch = std::chrono::steady_clock::now();

  /// Throws InputError("<where>: robot.<key>: ...") for options the driver cannot run (keys as
  /// deploy.yaml spells them; period_s is the file's own): a numeric IPv4 address and ports;
  /// timeouts, periods and limits finite and > 0; period and lookahead whole milliseconds within
  /// the TT's 2-100 ms and 10-1000 ms; smoothness 0-1; the speed channel's t at least a period.
  /// EliteRobot's constructor calls it.
  void validate(const std::string& where = "Elite options") const;
};

/// Elite's pose [x,y,z mm, rx,ry,rz rad] as an SI pose; and back.
Pose elite_pose_to_si(const double mm_rad[6]);
void si_pose_to_elite(const Pose& pose, double mm_rad[6]);

class EliteRobot final : public RobotInterface {
 public:
  /// Reads the URDF (throws InputError); does not connect.
  explicit EliteRobot(EliteRobotOptions options);
  ~EliteRobot() override;
  EliteRobot(const EliteRobot&) = delete;
  EliteRobot& operator=(const EliteRobot&) = delete;

  /// The start-up sequence above; throws DriverError with the step and reason.
  void connect();

  bool read_state(RobotState& state) override;
  bool send_target(const Pose& tcp_RB) override;
  /// Clears the TT buffer and stops: the arm halts where it is. Best effort.
  void hold() override;
  /// tt_clear_servo_joint_buf while streaming on (no wait: its reply is matched by id
  /// like the others): the arm stops where its TT set-point is and plays the next
  /// targets as usual. The tracking reference becomes that stop.
  bool brake() override;
  bool can_relieve() const override { return true; }
  /// Read on the control thread, which alone changes the link (hold() does not).
  bool taking_targets() const override { return link_ == Link::kOn && relief_ == Relief::kNone; }
  bool relieve(const Pose& tcp_RB, double speed_m_s) override;
  const std::string& last_error() const override { return error_; }

  /// Closes both connections (holding first if streaming).
  void close();

  /// The arm's kinematic model: immutable, safe to use from any thread with a ChainWorkspace of its own.
  const SerialChain& chain() const { return chain_; }
  long targets_sent() const { return targets_sent_; }
  const EliteRobotOptions& options() const { return options_; }
  /// What connect() cleared at the operator's request ("" if nothing): for the log.
  const std::string& cleared_alarm() const { return cleared_alarm_; }
  /// What the last hold() achieved, e.g. "tt_clear_servo_joint_buf: ok; stop: ok" ("" if none).
  const std::string& hold_report() const { return hold_report_; }
  /// Brakes (tt_clear_servo_joint_buf while streaming) after which TT was found ended / still on.
  int tt_clears_ended() const { return clears_ended_tt_; }
  int tt_clears_kept() const { return clears_kept_tt_; }
  /// The robot state the first frame after the last transparent_transmission_init showed (-1: none yet).
  int state_after_init() const { return state_after_init_; }
  /// From the last brake whose clear ended TT to transparent_transmission_init's true reply (s; NaN: none).
  double last_reinit_s() const { return last_reinit_s_; }
  /// One line for the operator: what TT showed at start-up and what the driver does about what is not settled.
  std::string tt_behaviour_note() const;

 private:
  bool fail(const std::string& why);
  void hold_locked();
  /// Reads what has arrived; a reply owed for longer than its timeout + `timeout_margin_s` fails.
  bool drain_replies(double timeout_margin_s = 0.0);
  /// One reply (reply_) matched against what is owed; false on a failure.
  bool handle_reply();
  /// Sends a preformatted request and waits for its reply (others are handled on the way).
  bool call_in_loop(const char* method, const char* params, double timeout_s, RpcReply& out);
  /// Moves the TT link and a relief on (re-init after a clear that ended TT; the relief's steps).
  bool advance(const EliteMonitorFrame& f);
  bool send_init();
  bool check_monitor(MonitorSnapshot& snap);
  bool check_tracking(double t_frame_s);
  bool check_speed_tracking(double t_frame_s);
  bool send_speed(const Pose& tcp_RB);
  bool speed() const { return options_.command_channel == CommandChannel::kSpeed; }
  void check_alarm_at_start();
  void send_hold_request(const char* method, const char* params, long& id, std::string& outcome);
  Pose tcp_from_joints(const Eigen::VectorXd& q_rad);

  EliteRobotOptions options_;
  SerialChain chain_;
  ChainWorkspace ws_;  ///< the driver's own FK/IK scratch (under mutex_)
  std::mutex mutex_;   ///< serialises the calls (hold() may come from another thread)
  EliteRpcClient rpc_;
  EliteMonitorStream monitor_;
  bool streaming_ = false;
  bool held_ = false;
  bool failed_ = false;
  std::string error_;
  long targets_sent_ = 0;

  std::string cleared_alarm_;
  std::string hold_report_;

  /// The TT model (the emulator's, ec_controller_emulator.hpp, and Elite's documented one):
  /// target k is due at P_k = max(sent_k + lookahead, P_(k−1) + t) and reached by
  /// interpolation during the t before it. A ring of (P_k, q_k), oldest first; the hold
  /// pose at start is the first entry (due at −∞).
  struct TargetTimeline {
    std::vector<double> due_s;
    std::vector<JointVector> q;
    std::size_t head = 0, size = 0;
    double last_due_s = -1e300;
  } timeline_;
  /// Replies owed for TT targets (tt_response): id and send time, oldest first.
  struct PendingPuts {
    std::vector<long> id;
    std::vector<double> sent_s;
    std::vector<long> target;
    std::size_t head = 0, size = 0;
  } puts_;

  /// The TT link: kOn, targets go out; kSettling, a clear ended TT and the robot must reach
  /// state 0; kInitialising, transparent_transmission_init sent, its reply owed.
  enum class Link { kOn, kSettling, kInitialising } link_ = Link::kOn;
  double link_deadline_s_ = 0.0;
  long init_id_ = -1;
  /// After an init, state 0 is accepted until the first point queued since is due (+ a window).
  double running_by_s_ = 1e300;
  bool first_after_init_ = false;
  int clears_ended_tt_ = 0, clears_kept_tt_ = 0;
  int state_after_init_ = -1;
  double brake_s_ = 0.0;
  double last_reinit_s_ = std::numeric_limits<double>::quiet_NaN();
  /// relieve(): kStopping (clear and stop sent, state 0 awaited), kMoving (moveByLine sent), kDone.
  enum class Relief { kNone, kStopping, kMoving, kDone } relief_ = Relief::kNone;
  long relief_stop_id_ = -1, relief_move_id_ = -1;
  bool relief_stop_ok_ = false, relief_move_ok_ = false, relief_seen_moving_ = false;
  double relief_deadline_s_ = 0.0, relief_move_s_ = 0.0, relief_sent_s_ = 0.0;
  double relief_speed_mm_s_ = 0.0;
  Eigen::VectorXd q_relief_;

  /// Speed channel: what the twist is taken from, whether that is the measured pose next, the
  /// tracking model and its anchor (the measured TCP and the model's motion since).
  Pose speed_ref_;
  bool speed_ref_measured_ = true;
  SpeedChannel track_;
  double anchor_s_ = -1.0;
  Vec3 anchor_p_ = Vec3::Zero(), model_dp_ = Vec3::Zero();
  Quat anchor_q_ = Quat::Identity(), model_dq_ = Quat::Identity();
  double window_speed_m_s_ = 0.0, window_speed_rad_s_ = 0.0;
  std::string stopl_params_;

  long pending_poll_id_ = -1;
  double pending_since_s_ = 0.0;
  double last_poll_s_ = 0.0;

  Eigen::VectorXd q_seed_;
  Eigen::VectorXd q_solution_;
  Eigen::VectorXd q_measured_;
  Eigen::VectorXd max_step_rad_;
  MonitorSnapshot snap_;
  RpcReply reply_;
  RpcReply own_reply_;  ///< brake()'s own replies (reply_ is the one being handled)
  std::string scratch_;
  char line_[512];
};

}  // namespace hrcscan::drivers
