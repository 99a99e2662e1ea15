#pragma once
// The counters the live view shows beside the plot, and the window of tick
// lateness its p99 is taken over (the records the view could read: it may miss some).

#include <cstddef>
#include <limits>
#include <vector>

namespace hrcscan::live {

struct LiveCounters {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  long ticks = 0;                 ///< ticks so far (records pushed into the ring)
  double lateness_p99_s = kNaN;   ///< tick start lateness p99 over the last LatenessWindow records read
  long ft_records_dropped = -1;   ///< F/T records the driver dropped; -1: not reported (simulation)
  long haptic_packets_lost = -1;  ///< haptic packets lost (sequence gaps); -1: not reported (simulation)
  long view_missed = 0;           ///< ticks the view could not read before the producer overwrote them
};

/// The last `size` lateness figures; p99 by selection over a copy (server thread only).
class LatenessWindow {
 public:
  explicit LatenessWindow(std::size_t size = 500) : values_(size < 1 ? 1 : size) {}
  void push(double lateness_s) {
    values_[next_ % values_.size()] = lateness_s;
    ++next_;
  }
  /// The 99th percentile (nearest rank) of what the window holds; NaN when empty.
  double p99() const;

 private:
  std::vector<double> values_;
  std::size_t next_ = 0;
};

}  // namespace hrcscan::live
