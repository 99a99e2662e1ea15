#pragma once
// A small value (counters) that one thread at a time publishes and any thread reads
// without a lock: a seqlock over atomic words (no data race on the payload). The
// writer never waits for a reader; a reader that overlaps a store retries. Used so
// that a thread that must not disturb the control thread (the live view) can read the
// drivers' counters without the mutex the control thread's read() takes.

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <thread>
#include <type_traits>

namespace hrcscan {

template <typename T>
class SeqlockValue {
  static_assert(std::is_trivially_copyable_v<T>, "SeqlockValue holds trivially copyable values");

 public:
  SeqlockValue() noexcept : SeqlockValue(T{}) {}
  explicit SeqlockValue(const T& value) noexcept { store(value); }
  SeqlockValue(const SeqlockValue&) = delete;
  SeqlockValue& operator=(const SeqlockValue&) = delete;

  /// Publishes `value`. Stores must not overlap: one writer thread, or writers
  /// serialised by a lock of their own (never one the readers take). Never waits.
  void store(const T& value) noexcept {
    std::array<std::uint64_t, kWords> w{};
    std::memcpy(w.data(), &value, sizeof(T));
    const std::uint64_t s = seq_.load(std::memory_order_relaxed);
    seq_.store(s + 1, std::memory_order_relaxed);  // odd: being written
    // Release stores (no fence: ThreadSanitizer models these): a reader that loads a new word
    // also sees the odd count above, and retries.
    for (std::size_t i = 0; i < kWords; ++i) words_[i].store(w[i], std::memory_order_release);
    seq_.store(s + 2, std::memory_order_release);  // even: complete
  }

  /// Any thread: a consistent copy of the last store (retried while a store is in flight).
  T load() const noexcept {
    std::array<std::uint64_t, kWords> w{};
    for (int attempt = 0;; ++attempt) {
      const std::uint64_t s1 = seq_.load(std::memory_order_acquire);
      if ((s1 & 1u) == 0) {
        // Acquire loads: the count's second load stays after them, and sees the writer's odd
        // count if any word came from a store in flight.
        for (std::size_t i = 0; i < kWords; ++i) w[i] = words_[i].load(std::memory_order_acquire);
        if (seq_.load(std::memory_order_relaxed) == s1) break;
      }
      if (attempt >= 64) std::this_thread::yield();  // the writer was preempted mid-store
    }
    T value;
    std::memcpy(static_cast<void*>(&value), w.data(), sizeof(T));  // trivially copyable (checked above)
    return value;
  }

  /// Stores so far (the constructor's included).
  std::uint64_t stores() const noexcept { return seq_.load(std::memory_order_acquire) / 2; }

 private:
  static constexpr std::size_t kWords = (sizeof(T) + sizeof(std::uint64_t) - 1) / sizeof(std::uint64_t);
  std::atomic<std::uint64_t> seq_{0};
  std::array<std::atomic<std::uint64_t>, kWords> words_{};
};

/// Stores `value` into `to` when it goes out of scope: a writer updating its own copy under
/// its lock publishes it on every way out of the update, before the lock is released
/// (declare it after the lock_guard).
template <typename T>
class PublishOnExit {
 public:
  PublishOnExit(const T& value, SeqlockValue<T>& to) noexcept : value_(value), to_(to) {}
  PublishOnExit(const PublishOnExit&) = delete;
  PublishOnExit& operator=(const PublishOnExit&) = delete;
  ~PublishOnExit() { to_.store(value_); }

 private:
  const T& value_;
  SeqlockValue<T>& to_;
};

}  // namespace hrcscan
