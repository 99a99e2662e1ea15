#pragma once
// A background reader of the Elite monitor port (8056): one thread receives
// the size-prefixed frames, keeps the newest, and latches the first failure
// (connection dropped, a frame whose size differs from the first frame's — a
// truncated frame desynchronises the stream — or one that does not parse).

#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "core/drivers/elite_monitor_frame.hpp"
#include "core/drivers/posix_socket.hpp"

namespace hrcscan::drivers {

/// The newest frame and when it came.
struct MonitorSnapshot {
  EliteMonitorFrame frame;
  double rx_s = 0.0;               ///< when the newest frame arrived (s since the epoch)
  double fresh_rx_s = 0.0;         ///< when a frame whose timestamp advanced last arrived
  long frames = 0;                 ///< frames received so far
  std::size_t partial_bytes = 0;   ///< bytes of an unfinished frame
  std::size_t expected_bytes = 0;  ///< the frame size of this connection (0: none yet)
};

class EliteMonitorStream {
 public:
  /// \param[in] epoch  time origin of the stamps (the session clock's start)
  explicit EliteMonitorStream(std::chrono::steady_clock::time_point epoch) : epoch_(epoch) {}
  ~EliteMonitorStream() { stop(); }
  EliteMonitorStream(const EliteMonitorStream&) = delete;
  EliteMonitorStream& operator=(const EliteMonitorStream&) = delete;

  /// Connects and starts the reader thread. Throws DriverError.
  void start(const std::string& address, std::uint16_t port, double connect_timeout_s);
  void stop();

  /// Copies the newest state. Returns false with `error` once the stream has failed.
  bool snapshot(MonitorSnapshot& out, std::string& error) const;

  /// Seconds since the epoch, on the stream's clock.
  double now_s() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - epoch_).count(); }

 private:
  void run();
  void fail(const std::string& why);

  std::chrono::steady_clock::time_point epoch_;
  Socket socket_;
  std::thread thread_;
  std::atomic<bool> stop_{false};

  mutable std::mutex mutex_;
  MonitorSnapshot snap_;
  bool failed_ = false;
  std::string error_;
};

}  // namespace hrcscan::drivers
