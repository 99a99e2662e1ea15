#pragma once
// How an Elite EC plays speed commands (moveBySpeedl; timing.command_channel speed) as the
// simulated arm's joint set-point: the TCP twist of core/robot/speed_channel.hpp (the delay,
// the acceleration limits, the hold t, then to rest) integrated from where the set-point is,
// turned into joints by IK at every physics step. The same model as the EC emulator's.

#include "core/robot/interfaces.hpp"
#include "core/robot/kinematics.hpp"
#include "core/robot/robot_timing.hpp"
#include "core/robot/speed_channel.hpp"

namespace hrcscan::sim {

class SpeedPlayback {
 public:
  /// \param[in] chain  the arm, its tip the TCP (the model is shared; the IK's workspace is this one's)
  /// \param[in] timing the speed channel's delay, accelerations (the commands' and the limit) and t
  SpeedPlayback(const SerialChain& chain, const RobotTiming& timing, const JointVector& q0, double t0_s);

  /// A moveBySpeedl arriving at `arrival_s` (non-decreasing): twist `v` in RB (m/s, rad/s).
  void command(double arrival_s, const Twist& v);
  /// stopl arriving at `tau_s`: to rest at the timing's accelerations.
  void stop(double tau_s);
  /// The set-point at `tau_s` (non-decreasing across calls) and its velocity.
  void setpoint(double tau_s, JointVector& q, JointVector& qd);
  bool moving() const { return channel_.moving(); }

 private:
  SerialChain chain_;
  ChainWorkspace ws_;
  RobotTiming timing_;
  SpeedChannel channel_;
  Pose tcp_;
  JointVector q_;
  double t_;
  Eigen::VectorXd seed_, out_;
};

}  // namespace hrcscan::sim
