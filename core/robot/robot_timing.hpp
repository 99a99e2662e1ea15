#pragma once
// What a real robot adds between a target and its effect, and between the
// world and the controller's view of it (DESIGN.md, "Robot timing"). The
// simulator plays it (sim::World), `hrcscan identify-latency` measures it on a
// robot, and tuned gains record the range they were validated for.
//
// Command path (Elite EC transparent transmission, TT): the k-th target is
// due at  due_k = max(arrival_k + lookahead, due_(k−1) + t)  (t = the control
// period) and the arm moves linearly to it during the t before due_k; with an
// empty buffer it holds. State path: the joints are sampled in monitor frames
// every `monitor_period_s`; a frame reaches the controller `monitor_age_s`
// later. F/T: one record every `ft_period_s`, the tick reading is the mean of
// the tick's records.
//
// Speed channel (timing.command_channel speed; JSON-RPC moveBySpeedl, core/robot/speed_channel.hpp):
// each tick's TCP twist takes effect `speed_delay_s` after it is sent, is reached at the arm's
// acceleration limits (`speed_acc_m_s2`, `speed_arot_rad_s2`) and held for `speed_t_s`, then
// the arm decelerates to rest unless a newer command replaced it. The TT keys do not apply.

#include "core/control/controller_config.hpp"

namespace hrcscan {

/// How targets reach the arm: transparent-transmission joint targets (TT, the default) or a
/// TCP speed per tick (moveBySpeedl).
enum class CommandChannel { kTt, kSpeed };

struct RobotTiming {
  /// TT lookahead (s): the EC accepts 0.01–1.0. The shipped deploy file's 0.1.
  double lookahead_s = 0.1;
  double monitor_period_s = 0.008;  ///< the EC's 8056 state frames (8 ms)
  double monitor_age_s = 0.0;       ///< transport age of a frame when it is read (s)
  double ft_period_s = 0.001;       ///< F/T record period (the Net F/T's 1 kHz here)
  /// Each target arrives up to this much later than sent (uniform in [0, jitter_s],
  /// seeded): network and scheduling jitter. 0: none.
  double jitter_s = 0.0;
  /// What TT does where public sources disagree (DESIGN.md "Robot timing"; `hrcscan
  /// identify-latency` probes the robot and records it). A clear (the brake at the touch)
  /// ends TT: targets are not taken for `tt_reinit_s` after it (the arm settling to state 0,
  /// then transparent_transmission_init; the driver sends none meanwhile).
  bool tt_clear_ends = false;
  double tt_reinit_s = 0.1;
  /// The robot state right after transparent_transmission_init (3, or 0 until points are
  /// queued): recorded, no effect on the motion.
  int tt_state_after_init = 3;
  /// The buffer running dry (no point within t after the last was reached) ends TT: later
  /// targets are refused (a driver stops).
  bool tt_underflow_ends = false;

  CommandChannel command_channel = CommandChannel::kTt;
  /// Speed channel: from a moveBySpeedl leaving the controller to the twist starting to change (s).
  double speed_delay_s = 0.02;
  /// Speed channel: the translational / rotational acceleration the arm reaches a new twist with
  /// (m/s², rad/s²): the smaller of the commanded acc/arot and the arm's limit.
  double speed_acc_m_s2 = 1.0;
  double speed_arot_rad_s2 = 5.0;
  /// Speed channel: each command's `t` (s): how long a twist holds without a newer command.
  double speed_t_s = 0.06;

  /// The delay from a target leaving the controller to the arm reaching it,
  /// on average (s): the lookahead plus half the jitter. What a gain set's
  /// validated latency range is compared with.
  /// With the speed channel: its delay plus half the jitter.
  double command_latency_s() const { return channel_latency_s() + 0.5 * jitter_s; }
  /// The channel's own latency (s): the TT lookahead, or the speed channel's delay — what a
  /// scenario's or a tune's latency condition sets.
  double channel_latency_s() const { return command_channel == CommandChannel::kSpeed ? speed_delay_s : lookahead_s; }
  double& channel_latency_s() { return command_channel == CommandChannel::kSpeed ? speed_delay_s : lookahead_s; }
  /// How long the arm goes on towards the surface after a brake while approaching at
  /// `speed_m_s` (s): TT 0 (the brake drops the queue and the arm stops where it is: the
  /// emulator's truth shows the force flat from the brake's tick); speed, the delay plus half
  /// the jitter before the stop acts, plus half the deceleration's time, v / (2·acc).
  double brake_coast_s(double speed_m_s) const {
    if (command_channel != CommandChannel::kSpeed) return 0.0;
    return speed_delay_s + 0.5 * jitter_s + (speed_acc_m_s2 > 0.0 ? 0.5 * speed_m_s / speed_acc_m_s2 : 0.0);
  }
  /// The TT lookahead with the same effect, what gains are chosen by (s): TT, command_latency_s();
  /// speed, one control period more: a tick's twist moves the arm during the period after its
  /// delay, where a TT point due at lookahead is reached by then (the arm moving during the
  /// period before it).
  double equivalent_latency_s(double period_s) const {
    return command_latency_s() + (command_channel == CommandChannel::kSpeed ? period_s : 0.0);
  }
};

/// The EC's accepted lookahead range (s).
inline constexpr double kMinLookaheadS = 0.01;
inline constexpr double kMaxLookaheadS = 1.0;

/// "tt" / "speed".
inline const char* command_channel_name(CommandChannel c) { return c == CommandChannel::kSpeed ? "speed" : "tt"; }

/// The robot's timing as the controller takes it, for a control period of `period_s`: the
/// command latency its gains are chosen and scaled by (RobotTiming::equivalent_latency_s) and
/// how long the arm goes on after a brake at the approach speed (RobotTiming::brake_coast_s).
inline void apply_robot_timing(ControllerConfig& c, const RobotTiming& timing, double period_s) {
  c.command_latency_s = timing.equivalent_latency_s(period_s);
  c.force.brake_coast_s = timing.brake_coast_s(c.force.max_approach_speed_m_s);
}

}  // namespace hrcscan
