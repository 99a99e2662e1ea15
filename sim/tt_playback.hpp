#pragma once
// How an Elite EC plays its transparent-transmission (TT) buffer, as the
// simulated arm's joint set-point: the k-th target is due at
//   due_k = max(arrival_k + lookahead, due_(k−1) + t)
// and the set-point moves linearly to it during the t before due_k (from
// where the previous point left it); with an empty buffer it holds. t is the
// control period. This is the model of DESIGN.md "Robot timing" and of
// tests/emulator/ec_controller_emulator (the two are tested against each other).
// With lookahead = t it is the simulator's former one-tick interpolation.
//
// Where sources disagree on what TT does (DESIGN.md "Robot timing"), the same
// switches as the EC emulator's: a brake (clear) that ends TT takes no target for
// `reinit_s` after it (a driver sends none while the arm settles and TT is set up
// again); a buffer running dry that ends TT refuses every later target.

#include <cstddef>
#include <deque>

#include "core/robot/interfaces.hpp"

namespace hrcscan::sim {

class TtPlayback {
 public:
  /// \param[in] lookahead_s  TT lookahead (s), > 0
  /// \param[in] period_s     the TT sample time t = the control period (s), > 0
  /// \param[in] q0           the held joints at the start
  TtPlayback(double lookahead_s, double period_s, const JointVector& q0, double t0_s = 0.0);

  /// A target arriving at `arrival_s` (non-decreasing). Returns its due time (NaN: dropped,
  /// TT being set up again after a brake that ended it, or refused after underflow).
  double push(double arrival_s, const JointVector& q);
  /// The set-point at `tau_s` (non-decreasing across calls) and its velocity;
  /// points reached by then leave the buffer.
  void setpoint(double tau_s, JointVector& q, JointVector& qd);
  /// Stops where the set-point is at `tau_s` and empties the buffer (EC's
  /// tt_clear_servo_joint_buf / stop).
  void clear(double tau_s);
  /// A brake (tt_clear_servo_joint_buf while streaming): clear(), and with `clear_ends`
  /// the targets arriving within `reinit_s` after it are dropped.
  void brake(double tau_s);
  /// The switches (see the header comment); off by default.
  void set_behaviour(bool clear_ends, double reinit_s, bool underflow_ends) {
    clear_ends_ = clear_ends;
    reinit_s_ = reinit_s;
    underflow_ends_ = underflow_ends;
  }
  /// False once TT has ended on underflow (every later push is refused).
  bool accepting() const { return !ended_; }
  /// False while a push arriving at `tau_s` would be dropped (TT being set up again).
  bool taking(double tau_s) const { return !ended_ && tau_s >= taking_from_s_; }

  /// The newest target (the held joints when the buffer is empty): what the
  /// next target continues from, e.g. to seed its IK.
  const JointVector& last_target() const { return points_.empty() ? q_prev_ : points_.back().q; }
  std::size_t queued() const { return points_.size(); }
  double lookahead_s() const { return lookahead_s_; }

 private:
  struct Point {
    double due_s;
    JointVector q;
  };
  double lookahead_s_;
  double period_s_;
  std::deque<Point> points_;
  JointVector q_prev_;  ///< the last point reached (or the hold)
  double p_prev_s_;     ///< when it was reached
  double last_due_s_;
  JointVector q_now_;  ///< the last set-point computed
  bool clear_ends_ = false, underflow_ends_ = false, ended_ = false, played_ = false;
  double reinit_s_ = 0.0;
  double taking_from_s_ = -1e300;  ///< targets arriving before this are dropped
};

}  // namespace hrcscan::sim
