#include "core/drivers/haptic_send_thread.hpp"

namespace hrcscan::drivers {

static_assert((HapticSendThread::kCapacity & (HapticSendThread::kCapacity - 1)) == 0, "a power of two");

HapticSendThread::HapticSendThread(HapticUdpSender& sender) : sender_(sender) {
  thread_ = std::thread([this] { run(); });
}

HapticSendThread::~HapticSendThread() { stop(); }

bool HapticSendThread::post(const HapticSample& sample, double time_s, std::uint32_t buttons) noexcept {
  const std::uint32_t head = head_.load(std::memory_order_relaxed);
  const std::uint32_t tail = tail_.load(std::memory_order_acquire);
  if (head - tail >= kCapacity) {
    dropped_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  Item& item = ring_[head % kCapacity];
  item.sample = sample;
  item.time_s = time_s;
  item.buttons = buttons;
  head_.store(head + 1, std::memory_order_release);
  wake_.fetch_add(1, std::memory_order_release);
  wake_.notify_one();  // a futex wake, only if the sender waits
  return true;
}

void HapticSendThread::stop() {
  if (!thread_.joinable()) return;
  stop_.store(true, std::memory_order_release);
  wake_.fetch_add(1, std::memory_order_release);
  wake_.notify_all();
  thread_.join();
}

void HapticSendThread::run() {
  std::string error;
  std::uint32_t tail = tail_.load(std::memory_order_relaxed);
  for (;;) {
    // Read wake_ before looking at the ring: a post() or stop() after this changes it, so
    // the wait below cannot miss one.
    const std::uint32_t wake = wake_.load(std::memory_order_acquire);
    const std::uint32_t head = head_.load(std::memory_order_acquire);
    if (head == tail) {
      if (stop_.load(std::memory_order_acquire)) return;
      wake_.wait(wake, std::memory_order_acquire);
      continue;
    }
    const Item item = ring_[tail % kCapacity];
    tail_.store(++tail, std::memory_order_release);
    if (sender_.send(item.sample, item.time_s, item.buttons, error)) {
      sent_.fetch_add(1, std::memory_order_relaxed);
    } else {
      send_errors_.fetch_add(1, std::memory_order_relaxed);
    }
  }
}

}  // namespace hrcscan::drivers
