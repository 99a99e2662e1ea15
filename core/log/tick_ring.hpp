#pragma once
// A ring of preallocated tick records between the control thread and the threads
// that look at its ticks, so that nothing on the control path formats, allocates,
// locks or writes. One producer (the control thread: try_push); one consumer that
// must see every record (the tick log writer: try_pop) — the producer never
// overwrites a record it has not taken, so a full ring is reported, not hidden;
// and any number of lossy readers (a live view: read / read_latest), which copy a
// record under its per-slot version (a seqlock) and are told when the producer
// has lapped them: they never hold the producer back and may miss records.
// A slot holds its record as atomic words (release stores, acquire loads, checked
// against the version; no fences, which ThreadSanitizer does not model), so a reader overlapping the producer reads a torn copy it then discards,
// never racing on plain memory (no data race in the C++ sense; ThreadSanitizer-clean).
// All storage is allocated in the constructor.

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <type_traits>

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
    TickRecord record;
    record.index = h;
    record.in = in;
    record.out = out;
    record.timing = timing;
    record.normal_angle_rad = normal_angle_rad;
    Words w{};
    std::memcpy(w.data(), static_cast<const void*>(&record), sizeof(TickRecord));
    Slot& s = slots_[h % capacity_];
    s.version.store(2 * h + 1, std::memory_order_relaxed);  // odd: being written
    // Release stores (as SeqlockValue): a reader that loads a new word also sees the odd version.
    for (std::size_t i = 0; i < kWords; ++i) s.words[i].store(w[i], std::memory_order_release);
    s.version.store(2 * h + 2, std::memory_order_release);  // even: record h complete
    head_.store(h + 1, std::memory_order_release);
    return true;
  }

  /// Primary consumer only: takes the oldest record. False when there is none.
  bool try_pop(TickRecord& record) noexcept {
    const std::uint64_t t = tail_.load(std::memory_order_relaxed);
    if (t == head_.load(std::memory_order_acquire)) return false;  // acquire: record t is complete
    copy_out(slots_[t % capacity_], record);
    tail_.store(t + 1, std::memory_order_release);
    return true;
  }

  /// A lossy reader: copies record `index` if it is still in the ring. False when it
  /// is not written yet or the producer has overwritten it (then read a newer one).
  bool read(std::uint64_t index, TickRecord& record) const noexcept {
    const Slot& s = slots_[index % capacity_];
    const std::uint64_t v1 = s.version.load(std::memory_order_acquire);
    if (v1 != 2 * index + 2) return false;
    Words w;
    for (std::size_t i = 0; i < kWords; ++i) w[i] = s.words[i].load(std::memory_order_acquire);
    if (s.version.load(std::memory_order_relaxed) != v1) return false;  // overwritten meanwhile: torn, discarded
    std::memcpy(static_cast<void*>(&record), w.data(), sizeof(TickRecord));
    return true;
  }
  /// A lossy reader: the newest record. False when there is none (or it was being replaced).
  bool read_latest(TickRecord& record) const noexcept {
    const std::uint64_t h = head_.load(std::memory_order_acquire);
    return h > 0 && read(h - 1, record);
  }

 private:
  // A record is copied as its bytes: it owns nothing (fixed-size Eigen types, numbers, enums).
  static_assert(std::is_trivially_destructible_v<TickRecord> && std::is_standard_layout_v<TickRecord>,
                "TickRecord is copied through atomic words: it must own no resource");
  static constexpr std::size_t kWords = (sizeof(TickRecord) + sizeof(std::uint64_t) - 1) / sizeof(std::uint64_t);
  using Words = std::array<std::uint64_t, kWords>;
  struct Slot {
    std::atomic<std::uint64_t> version{0};  ///< 2i+1 while record i is written, 2i+2 once it is complete
    std::array<std::atomic<std::uint64_t>, kWords> words{};
  };
  static void copy_out(const Slot& s, TickRecord& record) noexcept {
    Words w;
    for (std::size_t i = 0; i < kWords; ++i) w[i] = s.words[i].load(std::memory_order_relaxed);
    std::memcpy(static_cast<void*>(&record), w.data(), sizeof(TickRecord));
  }
  std::size_t capacity_;
  std::unique_ptr<Slot[]> slots_;
  alignas(64) std::atomic<std::uint64_t> head_{0};  ///< records pushed (producer)
  alignas(64) std::atomic<std::uint64_t> tail_{0};  ///< records taken (primary consumer)
};

}  // namespace hrcscan
