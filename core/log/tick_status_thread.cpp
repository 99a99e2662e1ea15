#include "core/log/tick_status_thread.hpp"

namespace hrcscan {

TickStatusThread::TickStatusThread(const TickRing& ring, std::chrono::milliseconds period,
                                   std::function<void(const TickRecord&)> print)
    : ring_(ring), period_(period), print_(std::move(print)) {
  thread_ = std::thread([this] { run(); });
}

TickStatusThread::~TickStatusThread() { stop(); }

void TickStatusThread::stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    quit_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void TickStatusThread::print_newest() {
  TickRecord record;
  if (!ring_.read_latest(record) || record.index < next_) return;
  next_ = record.index + 1;
  if (print_) print_(record);
  printed_.fetch_add(1);
}

void TickStatusThread::run() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (!quit_) {
    wake_.wait_for(lock, period_, [this] { return quit_; });
    lock.unlock();
    print_newest();  // without the lock: a blocked print never delays stop()'s flag
    lock.lock();
  }
}

}  // namespace hrcscan
