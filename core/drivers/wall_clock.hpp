#pragma once
// The real-time Clock of a deployment: CLOCK_MONOTONIC (std::chrono::steady_clock
// on Linux), seconds since construction. The drivers stamp their readings against
// epoch(), so every stamp is on this clock. sleep_until() is an absolute-time
// sleep (clock_nanosleep with TIMER_ABSTIME), so a tick's wake-up does not drift
// with the time the previous tick took.

#include <chrono>

#include "core/robot/interfaces.hpp"

namespace hrcscan::drivers {

class WallClock final : public Clock {
 public:
  WallClock() : epoch_(std::chrono::steady_clock::now()) {}
  explicit WallClock(std::chrono::steady_clock::time_point epoch) : epoch_(epoch) {}

  /// Seconds since the epoch (any thread).
  double now() override;
  /// Sleeps until epoch + t_s on CLOCK_MONOTONIC, absolute (returns at once if that
  /// has passed; resumes after a signal).
  void sleep_until(double t_s) override;
  bool wall_time() const override { return true; }

  std::chrono::steady_clock::time_point epoch() const { return epoch_; }

 private:
  std::chrono::steady_clock::time_point epoch_;
};

}  // namespace hrcscan::drivers
