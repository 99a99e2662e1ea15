#pragma once
// A status line off the tick log's path: a thread of its own that, every `period`, takes
// the newest tick record from the ring as a lossy reader (TickRing::read_latest) and
// hands it to `print` (e.g. one line on a terminal). The tick log writer never waits for
// it: a terminal paused with Ctrl-S, or a pipe nobody reads, blocks this thread alone
// while the writer keeps draining the ring (it used to print from the writer's thread,
// and a blocked terminal filled the ring and stopped the session). A record may be
// skipped, never printed twice.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>

#include "core/log/tick_ring.hpp"

namespace hrcscan {

class TickStatusThread {
 public:
  /// Starts the thread; `ring` is borrowed and must outlive this object.
  TickStatusThread(const TickRing& ring, std::chrono::milliseconds period,
                   std::function<void(const TickRecord&)> print);
  /// stop().
  ~TickStatusThread();
  TickStatusThread(const TickStatusThread&) = delete;
  TickStatusThread& operator=(const TickStatusThread&) = delete;

  /// Prints the newest record if it was not printed yet, then joins. A `print` that is
  /// blocked (a paused terminal) delays this call, never the ring's writer. Idempotent.
  void stop();
  /// Records printed so far.
  long printed() const { return printed_.load(); }

 private:
  void run();
  void print_newest();

  const TickRing& ring_;
  std::chrono::milliseconds period_;
  std::function<void(const TickRecord&)> print_;
  std::mutex mutex_;  ///< for the wake-up only (never taken by the ring's producer or consumer)
  std::condition_variable wake_;
  bool quit_ = false;
  std::uint64_t next_ = 0;  ///< the thread's: the lowest index not yet printed
  std::atomic<long> printed_{0};
  std::thread thread_;
};

}  // namespace hrcscan
