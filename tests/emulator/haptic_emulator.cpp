#include "tests/emulator/haptic_emulator.hpp"

#include <string>

namespace hrcscan::emulator {

HapticEmulator::HapticEmulator(HapticEmulatorOptions options)
    : options_(std::move(options)), sender_("127.0.0.1", options_.port, options_.key), start_(Clock::now()) {
  if (options_.rate_hz > 0.0) thread_ = std::thread([this] { loop(); });
}

void HapticEmulator::send_now(const HapticSample& sample, double time_s) {
  std::lock_guard<std::mutex> lock(mutex_);
  std::string error;
  if (sender_.send(sample, time_s, 0, error)) ++sent_;
}

HapticEmulator::~HapticEmulator() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

void HapticEmulator::go_silent(double seconds) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto now = Clock::now();
  silence_start_ = now;
  if (seconds < 0.0) {
    silent_forever_ = true;
  } else {
    silence_end_ = now + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  }
}

void HapticEmulator::skip(int n) {
  std::lock_guard<std::mutex> lock(mutex_);
  skip_ += n;
}

std::optional<HapticEmulator::Clock::time_point> HapticEmulator::silence_start() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return silence_start_;
}

void HapticEmulator::loop() {
  const auto period =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / options_.rate_hz));
  auto next = Clock::now();
  std::string error;
  while (!stop_) {
    std::this_thread::sleep_until(next);
    const auto now = Clock::now();
    next += period;
    if (next < now) next = now + period;  // starved: no burst
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (silent_forever_ || (silence_end_ && now < *silence_end_)) continue;
      if (skip_ > 0) {
        sender_.set_next_sequence(sender_.next_sequence() + static_cast<std::uint64_t>(skip_));
        skip_ = 0;
      }
    }
    const double t = std::chrono::duration<double>(now - start_).count();
    std::lock_guard<std::mutex> lock(mutex_);
    if (sender_.send(options_.sample(t), t, 0, error)) ++sent_;
  }
}

}  // namespace hrcscan::emulator
