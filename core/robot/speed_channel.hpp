#pragma once
// How an Elite EC plays its speed commands (JSON-RPC `moveBySpeedl`, manual §2.2.3.16–19): a
// TCP twist in RB that the arm holds for `t` seconds after the command takes effect, reached
// from the current twist at a bounded acceleration, then decelerated to rest unless a newer
// command replaced it; `stopl` decelerates to rest at its `acc`; the newest command always
// replaces the one before (no buffer). The model of the EC emulator
// (tests/emulator/ec_controller_emulator), of the simulator's arm (sim::World with
// timing.command_channel speed) and of the driver's tracking reflex (EliteRobot): one
// implementation, tested against each of them.
//
//   command k arrives at a_k, takes effect at a_k + delay; from then the twist moves toward
//   v_k on a straight line in velocity space at min(acc_k, acc_limit) (translation, m/s²)
//   and min(arot_k, arot_limit) (rotation, rad/s²), independently; at a_k + delay + t_k the
//   target becomes 0 (same rates).
//
// What a real EC does between these points (jerk limits, a blend, whether `t` counts from
// arrival or from when the motion starts) is not documented: `hrcscan identify-latency
// --channel speed` fits `delay` and the acceleration limit of this model to a robot.
//
// Real-time safe: fixed-size ring of pending commands, no allocation after construction.

#include <array>
#include <cstddef>

#include "core/control/types.hpp"

namespace hrcscan {

/// A TCP twist in RB: [vx, vy, vz] m/s, then [wx, wy, wz] rad/s.
using Twist = Eigen::Matrix<double, 6, 1>;

/// The arm's side of the channel (what the robot does, whatever the command asks).
struct SpeedChannelLimits {
  double delay_s = 0.0;              ///< from a command's arrival to the twist starting to change (s)
  double acc_limit_m_s2 = 1e300;     ///< largest translational acceleration the arm uses (m/s²)
  double arot_limit_rad_s2 = 1e300;  ///< largest rotational acceleration (rad/s²)
};

class SpeedChannel {
 public:
  explicit SpeedChannel(SpeedChannelLimits limits = {});

  /// At rest at `t_s`, nothing pending.
  void reset(double t_s);
  /// A moveBySpeedl arriving at `arrival_s` (non-decreasing): twist `v`, accelerations
  /// `acc_m_s2` / `arot_rad_s2` (> 0), held for `hold_s` after it takes effect. False if the
  /// pending ring is full (commands arriving faster than they take effect: a bug upstream).
  bool command(double arrival_s, const Twist& v, double acc_m_s2, double arot_rad_s2, double hold_s);
  /// stopl arriving at `arrival_s`: to rest at `acc_m_s2` (translation) and `arot_rad_s2`.
  bool stop(double arrival_s, double acc_m_s2, double arot_rad_s2);
  /// Moves the model to `tau_s` (non-decreasing); `dp_RB` (m) and `dtheta_RB` (rad, a rotation
  /// vector: the sum of ω·dt) are the TCP's motion since the previous call.
  void advance(double tau_s, Vec3& dp_RB, Vec3& dtheta_RB);

  /// The twist at the last advance().
  const Twist& twist() const { return v_; }
  /// True while the twist is not zero or a command is pending or active with a non-zero target.
  bool moving() const;
  const SpeedChannelLimits& limits() const { return limits_; }
  double time_s() const { return t_; }

 private:
  struct Command {
    double effective_s = 0.0;
    Twist v = Twist::Zero();
    double acc = 0.0, arot = 0.0;
    double end_s = 0.0;  ///< the target becomes zero from here
  };
  /// Integrates from t_ to `until` (no event inside), accumulating into dp/dth.
  void integrate(double until, Vec3& dp, Vec3& dth);

  SpeedChannelLimits limits_;
  static constexpr std::size_t kCapacity = 64;
  std::array<Command, kCapacity> pending_;
  std::size_t head_ = 0, size_ = 0;
  Command active_;
  bool have_active_ = false;
  double t_ = 0.0;
  Twist v_ = Twist::Zero();
};

}  // namespace hrcscan
