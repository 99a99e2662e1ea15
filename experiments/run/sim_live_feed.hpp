#pragma once
// The live view's feed of a simulated run: a TickTap that paces the simulation to
// `realtime_factor` × real time (0: as fast as it goes) and copies each tick, with
// its truth angle and its lateness against the paced deadline, into a TickRing that
// only lossy readers (the live server) read. The ring has no primary consumer, so
// the feed discards its oldest record itself when it is full: it never waits.

#include <chrono>
#include <cstddef>

#include "core/log/tick_ring.hpp"
#include "experiments/run/scenario_run.hpp"

namespace hrcscan::live {

class SimLiveFeed final : public experiments::TickTap {
 public:
  /// `ring_ticks` records; `realtime_factor` > 0 paces (1: real time), 0 does not.
  SimLiveFeed(std::size_t ring_ticks, double realtime_factor);
  void tick(const ControllerInput& in, const ControllerOutput& out, double normal_angle_rad) override;
  const TickRing& ring() const { return ring_; }

 private:
  TickRing ring_;
  double realtime_factor_;
  bool started_ = false;
  double t0_ = 0.0;
  std::chrono::steady_clock::time_point wall0_;
};

}  // namespace hrcscan::live
