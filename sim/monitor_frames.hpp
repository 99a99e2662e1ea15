#pragma once
// The measured joints as a robot controller reports them: sampled in state
// frames every `period_s` (the EC's 8056 monitor: 8 ms), each reaching the
// controller `age_s` later. The simulator records every physics step; a read
// returns the newest frame that has arrived.

#include <cstddef>
#include <vector>

#include "core/robot/interfaces.hpp"

namespace hrcscan::sim {

class MonitorFrames {
 public:
  /// \param[in] period_s  frame period (s), > 0
  /// \param[in] age_s     transport age (s), >= 0
  /// \param[in] step_s    the recording step (the physics step), > 0
  MonitorFrames(double period_s, double age_s, double step_s);

  /// Starts over with a frame of `q` that has arrived at `t_s` (taken age_s before).
  void reset(double t_s, const JointVector& q);
  /// Called after each physics step ending at `t_s` with the joints then; keeps a
  /// frame when a frame time is reached.
  void record(double t_s, const JointVector& q);
  /// The newest frame that has arrived by `now_s`: its time stamp (frame time +
  /// age, when the controller has it) and joints. False before the first frame arrives.
  bool latest(double now_s, double& stamp_s, JointVector& q) const;

 private:
  struct Frame {
    double t_s;
    JointVector q;
  };
  double period_s_;
  double age_s_;
  double half_step_s_;
  double next_frame_s_ = 0.0;
  std::vector<Frame> ring_;  ///< fixed size: enough frames to cover the age
  std::size_t head_ = 0;     ///< next slot to write
  std::size_t count_ = 0;
};

}  // namespace hrcscan::sim
