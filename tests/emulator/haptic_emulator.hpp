#pragma once
// A haptic master for tests: sends hrcscan haptic UDP packets to 127.0.0.1
// at `rate_hz` from a sample callback of time (signed, version 2, with a key). Faults: go silent (for a
// while or for good), skip sequence numbers.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <thread>

#include "core/drivers/haptic_udp.hpp"

namespace hrcscan::emulator {

struct HapticEmulatorOptions {
  std::uint16_t port = 0;   ///< the receiver's port on 127.0.0.1
  double rate_hz = 1000.0;  ///< <= 0: nothing is sent except by send_now() (a simulator paces it)
  std::function<HapticSample(double t)> sample = [](double) { return HapticSample{}; };
  std::optional<drivers::HapticKey> key;  ///< set: signed version 2 packets; unset: version 1
};

class HapticEmulator {
 public:
  using Clock = std::chrono::steady_clock;

  explicit HapticEmulator(HapticEmulatorOptions options);
  ~HapticEmulator();
  HapticEmulator(const HapticEmulator&) = delete;
  HapticEmulator& operator=(const HapticEmulator&) = delete;

  /// Stops sending for `seconds` (< 0: for good).
  void go_silent(double seconds = -1.0);
  /// The next `n` sequence numbers are skipped (packets lost).
  void skip(int n);
  /// Sends one packet now.
  void send_now(const HapticSample& sample, double time_s);
  std::optional<Clock::time_point> silence_start() const;
  long sent() const { return sent_; }

 private:
  void loop();

  HapticEmulatorOptions options_;
  drivers::HapticUdpSender sender_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<long> sent_{0};
  mutable std::mutex mutex_;
  std::optional<Clock::time_point> silence_start_;
  std::optional<Clock::time_point> silence_end_;
  bool silent_forever_ = false;
  int skip_ = 0;
  Clock::time_point start_;
};

}  // namespace hrcscan::emulator
