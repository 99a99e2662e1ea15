#include "core/log/tick_log_thread.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "core/log/tick_log.hpp"

namespace hrcscan {
namespace {

constexpr std::size_t kFlushBytes = 64 * 1024;        // one write() per this much, or per wake-up
constexpr auto kPoll = std::chrono::milliseconds(5);  // the writer's wake-up period

}  // namespace

TickLogThread::TickLogThread(int fd, std::string name, std::size_t ring_ticks,
                             std::function<void(const TickRecord&)> on_record)
    : fd_(fd), name_(std::move(name)), ring_(ring_ticks), on_record_(std::move(on_record)) {
  std::snprintf(full_message_, sizeof full_message_,
                "its ring of %zu preallocated ticks is full: the writer thread fell behind", ring_.capacity());
  const std::string header = tick_log_header({}) + "\n";
  if (!write_all(header)) {
    ::close(fd_);
    fd_ = -1;
    throw std::runtime_error(error_);
  }
  thread_ = std::thread([this] { writer_loop(); });
}

TickLogThread::~TickLogThread() { finish(); }

void TickLogThread::write(const ControllerInput& in, const ControllerOutput& out) {
  if (ring_.try_push(in, out, timing_)) return;
  full_ = true;
  ++dropped_full_;
}

const char* TickLogThread::failure() const {
  if (full_) return full_message_;
  if (failed_.load(std::memory_order_acquire)) return error_;
  return nullptr;
}

void TickLogThread::fail(const char* what, int err) {
  if (failed_.load(std::memory_order_relaxed)) return;
  std::snprintf(error_, sizeof error_, "%s %s: %s", what, name_.c_str(), std::strerror(err));
  failed_.store(true, std::memory_order_release);
}

bool TickLogThread::write_all(const std::string& buffer) {
  const char* p = buffer.data();
  std::size_t left = buffer.size();
  while (left > 0) {
    const ssize_t n = ::write(fd_, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("cannot write", errno);
      return false;
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  return true;
}

void TickLogThread::writer_loop() {
  std::string buffer;
  buffer.reserve(kFlushBytes + 4096);
  long rows_in_buffer = 0;
  TickRecord record;
  const auto flush = [&] {
    if (buffer.empty()) return;
    if (!failed_.load(std::memory_order_relaxed) && write_all(buffer))
      rows_written_ += rows_in_buffer;
    else
      dropped_after_error_ += rows_in_buffer;
    buffer.clear();
    rows_in_buffer = 0;
  };
  for (;;) {
    const bool quit = quit_.load(std::memory_order_acquire);  // before draining: every push before finish() is seen
    while (ring_.try_pop(record)) {
      lateness_.add(record.timing.lateness_s);
      if (on_record_) on_record_(record);
      append_tick_row(buffer, record.in, record.out, record.timing, nullptr, 0);
      ++rows_in_buffer;
      if (buffer.size() >= kFlushBytes) flush();
    }
    flush();
    if (quit) break;
    std::this_thread::sleep_for(kPoll);
  }
}

const TickLogStats& TickLogThread::finish() {
  if (finished_) return stats_;
  finished_ = true;
  quit_.store(true, std::memory_order_release);
  if (thread_.joinable()) thread_.join();
  if (fd_ >= 0) {
    // A character device (/dev/null, a tty) cannot be synced: that is not a failure.
    if (::fsync(fd_) != 0 && errno != EINVAL && errno != EROFS && errno != ENOTSUP) fail("cannot fsync", errno);
    if (::close(fd_) != 0) fail("cannot close", errno);
    fd_ = -1;
  }
  stats_.rows_written = rows_written_;
  stats_.rows_dropped = dropped_full_ + dropped_after_error_;
  if (full_)
    stats_.error = full_message_;
  else if (failed_.load(std::memory_order_acquire))
    stats_.error = error_;
  stats_.lateness_max_s = lateness_.max();
  stats_.lateness_p99_s = lateness_.percentile(0.99);
  stats_.lateness_p50_s = lateness_.percentile(0.50);
  return stats_;
}

}  // namespace hrcscan
