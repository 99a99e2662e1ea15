#pragma once
// The tick log written off the control path: a TickSink whose write() only copies
// the tick into a TickRing of preallocated records (no formatting, allocation,
// lock or I/O on the control thread), and a writer thread that formats the rows
// (core/log/tick_log.hpp, the same bytes as TickLogWriter) and write()s them to
// the file as they come, checking every write. A full ring (the writer fell
// behind) or a failed write makes failure() name it, so the Session stops
// (kLogFailure). finish() drains the ring, fsyncs and closes the file.
//
// The writer thread is the ring's primary consumer; a second, lossy reader (a
// live view) can read the same records from ring() without ever blocking the
// control thread (TickRing::read_latest).

#include <atomic>
#include <cstddef>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "core/log/lateness_histogram.hpp"
#include "core/log/tick_ring.hpp"
#include "core/robot/session.hpp"

namespace hrcscan {

/// What the writer thread did, once finished.
struct TickLogStats {
  long rows_written = 0;  ///< rows handed to the file without an error
  long rows_dropped = 0;  ///< ticks never written: the ring was full, or after a write error
  std::string error;      ///< the first failure ("" if none): a full ring, a failed write, fsync or close
  // Tick start lateness over the rows the writer saw (s; NaN without rows): p50 and p99 to
  // 1 µs below 10 ms (LatenessHistogram, bounded memory), the maximum exact.
  double lateness_p50_s = 0.0, lateness_p99_s = 0.0, lateness_max_s = 0.0;
};

class TickLogThread final : public TickSink {
 public:
  /// Takes `fd` (an open file for writing; closed by finish()), writes the header
  /// synchronously (throws std::runtime_error naming `name` if it cannot), allocates the
  /// ring of `ring_ticks` records and starts the writer thread. `on_record` (optional)
  /// runs on the writer thread for each record, in order (e.g. a status line).
  TickLogThread(int fd, std::string name, std::size_t ring_ticks,
                std::function<void(const TickRecord&)> on_record = {});
  ~TickLogThread() override;
  TickLogThread(const TickLogThread&) = delete;
  TickLogThread& operator=(const TickLogThread&) = delete;

  // Control thread (the Session):
  void set_timing(const TickTiming& timing) override { timing_ = timing; }
  void write(const ControllerInput& in, const ControllerOutput& out) override;
  const char* failure() const override;

  /// Drains the ring, writes what is left, fsyncs and closes the file, joins the
  /// thread. Call after the Session has ended. Idempotent.
  const TickLogStats& finish();

  /// For a second, lossy reader (TickRing::read / read_latest only).
  const TickRing& ring() const { return ring_; }

 private:
  void writer_loop();
  /// Writes `buffer` fully; false (error_ set) on a failure.
  bool write_all(const std::string& buffer);
  void fail(const char* what, int err);

  int fd_;
  std::string name_;
  TickRing ring_;
  std::function<void(const TickRecord&)> on_record_;
  TickTiming timing_;
  // Control thread.
  bool full_ = false;
  long dropped_full_ = 0;
  char full_message_[160] = {};
  // Writer thread, published by failed_.
  char error_[256] = {};
  std::atomic<bool> failed_{false};
  long rows_written_ = 0;
  long dropped_after_error_ = 0;
  LatenessHistogram lateness_;  ///< fixed size, allocated here
  std::atomic<bool> quit_{false};
  std::thread thread_;
  bool finished_ = false;
  TickLogStats stats_;
};

}  // namespace hrcscan
