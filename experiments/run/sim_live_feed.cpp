#include "experiments/run/sim_live_feed.hpp"

#include <thread>

namespace hrcscan::live {

SimLiveFeed::SimLiveFeed(std::size_t ring_ticks, double realtime_factor)
    : ring_(ring_ticks), realtime_factor_(realtime_factor) {}

void SimLiveFeed::tick(const ControllerInput& in, const ControllerOutput& out, double normal_angle_rad) {
  TickTiming timing;
  if (realtime_factor_ > 0.0) {
    const auto now = std::chrono::steady_clock::now();
    if (!started_) {
      started_ = true;
      t0_ = in.t;
      wall0_ = now;
    }
    // The tick is due when the wall clock has caught up with its simulated time.
    const auto due = wall0_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                  std::chrono::duration<double>((in.t - t0_) / realtime_factor_));
    if (now > due) {
      timing.lateness_s = std::chrono::duration<double>(now - due).count();
    } else {
      std::this_thread::sleep_until(due);
    }
  }
  TickRecord discarded;
  if (ring_.backlog() >= ring_.capacity()) ring_.try_pop(discarded);  // the feed is its own primary consumer
  ring_.try_push(in, out, timing, normal_angle_rad);
}

}  // namespace hrcscan::live
