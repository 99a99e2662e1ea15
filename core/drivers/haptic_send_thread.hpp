#pragma once
// The Touch bridge's sending side, apart from the device: the 1 kHz servo
// callback post()s each sample into a fixed single-producer single-consumer
// ring (no lock, no allocation, no system call but a futex wake when the
// sender sleeps); a thread of its own takes them in order and sends each
// through a HapticUdpSender (which signs it with a key). A full ring (the
// sender stalled) drops the new sample and counts it: the callback never waits.

#include <array>
#include <atomic>
#include <cstdint>
#include <string>
#include <thread>

#include "core/drivers/haptic_udp.hpp"

namespace hrcscan::drivers {

class HapticSendThread {
 public:
  static constexpr std::uint32_t kCapacity = 256;  ///< samples (a power of two): 256 ms at 1 kHz

  /// Starts the thread; `sender` is borrowed and must outlive this object.
  explicit HapticSendThread(HapticUdpSender& sender);
  /// Sends what is queued, then joins.
  ~HapticSendThread();
  HapticSendThread(const HapticSendThread&) = delete;
  HapticSendThread& operator=(const HapticSendThread&) = delete;

  /// From the producer (the servo callback): queues one sample. Never blocks or
  /// allocates. Returns false (and counts it dropped) when the ring is full.
  bool post(const HapticSample& sample, double time_s, std::uint32_t buttons) noexcept;
  /// Sends everything queued, then stops the thread. Idempotent.
  void stop();

  long sent() const { return sent_.load(); }
  long send_errors() const { return send_errors_.load(); }
  long dropped() const { return dropped_.load(); }

 private:
  struct Item {
    HapticSample sample;
    double time_s = 0.0;
    std::uint32_t buttons = 0;
  };
  void run();

  HapticUdpSender& sender_;
  std::array<Item, kCapacity> ring_{};
  std::atomic<std::uint32_t> head_{0};  ///< written by the producer: items posted
  std::atomic<std::uint32_t> tail_{0};  ///< written by the consumer: items taken
  std::atomic<std::uint32_t> wake_{0};  ///< bumped by post() and stop(): what the sender waits on
  std::atomic<bool> stop_{false};
  std::atomic<long> sent_{0};
  std::atomic<long> send_errors_{0};
  std::atomic<long> dropped_{0};
  std::thread thread_;
};

}  // namespace hrcscan::drivers
