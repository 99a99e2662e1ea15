#include "core/drivers/elite_monitor_stream.hpp"

#include <sys/socket.h>

#include <cerrno>

#include "core/drivers/elite_monitor_reassembler.hpp"

namespace hrcscan::drivers {

void EliteMonitorStream::start(const std::string& address, std::uint16_t port, double connect_timeout_s) {
  stop();
  socket_ = tcp_connect(address, port, connect_timeout_s);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    snap_ = MonitorSnapshot{};
    failed_ = false;
    error_.clear();
  }
  stop_ = false;
  thread_ = std::thread([this] { run(); });
}

void EliteMonitorStream::stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
  socket_.close();
}

bool EliteMonitorStream::snapshot(MonitorSnapshot& out, std::string& error) const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (failed_) {
    error = error_;
    return false;
  }
  out = snap_;
  return true;
}

void EliteMonitorStream::fail(const std::string& why) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!failed_) {
    failed_ = true;
    error_ = why;
  }
}

void EliteMonitorStream::run() {
  EliteMonitorReassembler reassembler;  // its one buffer, allocated here
  std::uint64_t last_timestamp = 0;
  EliteMonitorFrame parsed;
  std::string error;
  while (!stop_) {
    const WaitResult w = wait_readable(socket_.fd(), 0.01);
    if (w == WaitResult::kTimeout) continue;
    if (w == WaitResult::kError) {
      fail("monitor connection: poll failed");
      return;
    }
    // Never more than the current frame lacks: a read takes no byte of the next frame.
    const std::span<std::uint8_t> space = reassembler.space();
    const ssize_t n = ::recv(socket_.fd(), space.data(), space.size(), MSG_DONTWAIT);
    if (n == 0 || (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR)) {
      if (reassembler.received() > 0) {
        fail("truncated monitor frame: connection closed after " + std::to_string(reassembler.received()) + " of " +
             std::to_string(reassembler.needed()) + " bytes");
      } else {
        fail(n == 0 ? "monitor connection dropped by the controller" : errno_message("monitor recv"));
      }
      return;
    }
    if (n < 0) continue;
    const EliteMonitorReassembler::Status status = reassembler.commit(static_cast<std::size_t>(n));
    if (status == EliteMonitorReassembler::Status::kFailed) {
      fail(reassembler.error_message());
      return;
    }
    if (status == EliteMonitorReassembler::Status::kNeedMore) {
      const std::size_t need = reassembler.needed();
      std::lock_guard<std::mutex> lock(mutex_);
      snap_.partial_bytes = reassembler.received();
      snap_.expected_bytes = need > EliteMonitorReassembler::kHeaderBytes ? need : reassembler.connection_frame_size();
      continue;
    }
    if (!parse_elite_monitor_frame(reassembler.frame(), reassembler.frame_size(), parsed, error)) {
      fail(error);
      return;
    }
    const double t = now_s();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      snap_.frame = parsed;
      snap_.rx_s = t;
      if (parsed.timestamp_ms > last_timestamp || snap_.frames == 0) snap_.fresh_rx_s = t;
      ++snap_.frames;
      snap_.partial_bytes = 0;
      snap_.expected_bytes = reassembler.connection_frame_size();
    }
    last_timestamp = parsed.timestamp_ms;
  }
}

}  // namespace hrcscan::drivers
