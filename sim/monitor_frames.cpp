#include "sim/monitor_frames.hpp"

#include <cmath>

namespace hrcscan::sim {

MonitorFrames::MonitorFrames(double period_s, double age_s, double step_s)
    : period_s_(period_s),
      age_s_(age_s),
      half_step_s_(0.5 * step_s),
      ring_(static_cast<std::size_t>(std::ceil(age_s / period_s)) + 3) {}

void MonitorFrames::reset(double t_s, const JointVector& q) {
  // The frame of `q` is taken `age` before t_s, so it has arrived at t_s.
  head_ = count_ = 0;
  next_frame_s_ = t_s - age_s_;
  record(next_frame_s_, q);
}

void MonitorFrames::record(double t_s, const JointVector& q) {
  if (t_s < next_frame_s_ - half_step_s_) return;
  ring_[head_] = {next_frame_s_, q};
  head_ = (head_ + 1) % ring_.size();
  if (count_ < ring_.size()) ++count_;
  next_frame_s_ += period_s_;
}

bool MonitorFrames::latest(double now_s, double& stamp_s, JointVector& q) const {
  for (std::size_t i = 0; i < count_; ++i) {
    const Frame& f = ring_[(head_ + ring_.size() - 1 - i) % ring_.size()];
    if (f.t_s + age_s_ <= now_s + half_step_s_) {
      stamp_s = f.t_s + age_s_;
      q = f.q;
      return true;
    }
  }
  return false;
}

}  // namespace hrcscan::sim
