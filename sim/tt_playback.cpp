#include "sim/tt_playback.hpp"

#include <algorithm>
#include <limits>

namespace hrcscan::sim {

TtPlayback::TtPlayback(double lookahead_s, double period_s, const JointVector& q0, double t0_s)
    : lookahead_s_(lookahead_s),
      period_s_(period_s),
      q_prev_(q0),
      p_prev_s_(t0_s),
      last_due_s_(-std::numeric_limits<double>::infinity()),
      q_now_(q0) {}

double TtPlayback::push(double arrival_s, const JointVector& q) {
  if (ended_ || arrival_s < taking_from_s_) return std::numeric_limits<double>::quiet_NaN();
  const double due = std::max(arrival_s + lookahead_s_, last_due_s_ + period_s_);
  points_.push_back({due, q});
  last_due_s_ = due;
  return due;
}

void TtPlayback::setpoint(double tau_s, JointVector& q, JointVector& qd) {
  while (!points_.empty() && points_.front().due_s <= tau_s) {
    p_prev_s_ = points_.front().due_s;
    q_prev_ = points_.front().q;
    points_.pop_front();
    played_ = true;
  }
  qd.setZero();
  if (points_.empty()) {
    q_now_ = q_prev_;
    if (underflow_ends_ && played_ && tau_s > p_prev_s_ + period_s_) ended_ = true;
  } else {
    const Point& next = points_.front();
    const double begin = std::max(p_prev_s_, next.due_s - period_s_);
    if (tau_s <= begin) {
      q_now_ = q_prev_;
    } else {
      const double span = next.due_s - begin;
      const double s = std::clamp((tau_s - begin) / span, 0.0, 1.0);
      q_now_ = q_prev_ + (next.q - q_prev_) * s;
      qd = (next.q - q_prev_) / span;
    }
  }
  q = q_now_;
}

void TtPlayback::clear(double tau_s) {
  JointVector q, qd;
  setpoint(tau_s, q, qd);
  q_prev_ = q;
  p_prev_s_ = tau_s;
  points_.clear();
  last_due_s_ = -std::numeric_limits<double>::infinity();
}

void TtPlayback::brake(double tau_s) {
  clear(tau_s);
  if (clear_ends_) {
    taking_from_s_ = tau_s + reinit_s_;
    played_ = false;  // TT set up again: underflow is judged from its first point
  }
}

}  // namespace hrcscan::sim
