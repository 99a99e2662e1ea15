#pragma once
// A ring of preallocated tick records between the control thread and the threads
// that look at its ticks, so that nothing on the control path formats, allocates,
// locks or writes. One producer (the control thread: try_push); one consumer that
// must see every record (the tick log writer: try_pop) — the producer never
// overwrites a record it has not taken, so a full ring is reported, not hidden;
// and any number of lossy readers (a live view: read / read_latest), which copy a
// record under its per-slot version (a seqlock) and are told when the producer
// has lapped them: they never hold the producer back and may miss records.
// All storage is allocated in the constructor.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>

#include "core/control/controller_io.hpp"
#include "core/robot/session.hpp"

namespace hrcscan {

/// One tick: what the controller saw and did, and the tick's timing.
struct TickRecord {
  std::uint64_t index = 0;  ///< 0-based record number since the ring was made
  ControllerInput in;
  ControllerOutput out;
  TickTiming timing;
  /// Tool Z to the surface normal (rad) where it is known, i.e. the simulation's truth;
  /// NaN on the real robot.
  double normal_angle_rad = std::numeric_limits<double>::quiet_NaN();
};

class TickRing {
 public:
  /// `capacity` records (>= 2), allocated here.
  explicit TickRing(std::size_t capacity)
      : capacity_(capacity < 2 ? 2 : capacity), slots_(std::make_unique<Slot[]>(capacity_)) {}
  TickRing(const TickRing&) = delete;
  TickRing& operator=(const TickRing&) = delete;

  std::size_t capacity() const noexcept { return capacity_; }
  /// Records pushed so far (any thread).
  std::uint64_t pushed() const noexcept { return head_.load(std::memory_order_acquire); }
  /// Records the primary consumer has not taken yet (any thread; a snapshot).
  std::size_t backlog() const noexcept {
    return static_cast<std::size_t>(head_.load(std::memory_order_acquire) - tail_.load(std::memory_order_acquire));
  }

  /// Producer only. False (nothing written) when the primary consumer is `capacity` behind.
  bool try_push(const ControllerInput& in, const ControllerOutput& out, const TickTiming& timing,
                double normal_angle_rad = std::numeric_limits<double>::quiet_NaN()) noexcept {
    const std::uint64_t h = head_.load(std::memory_order_relaxed);
    if (h - tail_.load(std::memory_order_acquire) >= capacity_) return false;
    Slot& s = slots_[h % capacity_];
    s.version.store(2 * h + 1, std::memory_order_relaxed);  // odd: being written
    std::atomic_thread_fence(std::memory_order_release);
    s.record.index = h;
    s.record.in = in;
    s.record.out = out;
    s.record.timing = timing;
    s.record.normal_angle_rad = normal_angle_rad;
    s.version.store(2 * h + 2, std::memory_order_release);  // even: record h complete
    head_.store(h + 1, std::memory_order_release);
    return true;
  }

  /// Primary consumer only: takes the oldest record. False when there is none.
  bool try_pop(TickRecord& record) noexcept {
    const std::uint64_t t = tail_.load(std::memory_order_relaxed);
    if (t == head_.load(std::memory_order_acquire)) return false;
    record = slots_[t % capacity_].record;
    tail_.store(t + 1, std::memory_order_release);
    return true;
  }

  /// A lossy reader: copies record `index` if it is still in the ring. False when it
  /// is not written yet or the producer has overwritten it (then read a newer one).
  bool read(std::uint64_t index, TickRecord& record) const noexcept {
    const Slot& s = slots_[index % capacity_];
    const std::uint64_t v1 = s.version.load(std::memory_order_acquire);
    if (v1 != 2 * index + 2) return false;
    record = s.record;
    std::atomic_thread_fence(std::memory_order_acquire);
    return s.version.load(std::memory_order_relaxed) == v1;
  }
  /// A lossy reader: the newest record. False when there is none (or it was being replaced).
  bool read_latest(TickRecord& record) const noexcept {
    const std::uint64_t h = head_.load(std::memory_order_acquire);
    return h > 0 && read(h - 1, record);
  }

 private:
  struct Slot {
    std::atomic<std::uint64_t> version{0};  ///< 2i+1 while record i is written, 2i+2 once it is complete
    TickRecord record;
  };
  std::size_t capacity_;
  std::unique_ptr<Slot[]> slots_;
  alignas(64) std::atomic<std::uint64_t> head_{0};  ///< records pushed (producer)
  alignas(64) std::atomic<std::uint64_t> tail_{0};  ///< records taken (primary consumer)
};

}  // namespace hrcscan
