#pragma once
// A protocol-faithful stand-in for an ATI Net F/T, for tests: answers RDT
// requests on 127.0.0.1 (ephemeral port) and, once asked to stream, sends one
// 36-byte record per datagram at `rate_hz`, the wrench coming from a source
// callback of the record's sample time (rdt_sequence / rate). Software bias
// (0x42) zeroes the readings at the current wrench.
//
// ft_sequence counts the sensor's internal samples: here one per record, from
// `first_ft_sequence`. The configuration page netftapi2.xml (cfgcpf, cfgcpt,
// scfgfu N, scfgtu Nm) is served over HTTP/1.0 on a TCP port of 127.0.0.1
// (ephemeral unless `config_port` is set), as the real sensor does on port 80.
//
// Faults: silence_for(s) sends nothing for s seconds (the sequence keeps
// counting, as records lost on the wire would); drop_next(n) loses n records;
// swap_next_pair() sends two records in reverse order; freeze_data() keeps
// streaming records whose ft_sequence and wrench no longer change (the data
// froze behind a live RDT stream); restart_sequence() starts rdt_sequence over
// at 1 and ft_sequence at 0 (a sensor reboot); set_status(s) sends status word
// s in every later record.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <thread>

#include <netinet/in.h>

#include "core/control/types.hpp"
#include "core/drivers/posix_socket.hpp"

namespace hrcscan::emulator {

struct NetFtEmulatorOptions {
  double counts_per_force = 1e6;
  double counts_per_torque = 1e6;
  double rate_hz = 1000.0;
  std::uint32_t first_sequence = 1;
  std::uint32_t first_ft_sequence = 1000;
  /// Serve the configuration page at all.
  bool serve_config = true;
  std::uint16_t config_port = 0;  ///< 0: ephemeral
  /// The counts per unit the page states (0: counts_per_force / counts_per_torque).
  double config_counts_per_force = 0.0;
  double config_counts_per_torque = 0.0;
  /// If not empty: the whole HTTP reply sent instead of the generated one (malformed-page tests).
  std::string config_reply;
  std::uint16_t port = 0;  ///< 0: ephemeral (tests); 49152 for a loopback demo
  /// false: records are sent only by publish() (a simulator paces them).
  bool periodic = true;
  /// The wrench in SS at sample time t (s) = rdt_sequence offset / rate.
  std::function<Wrench(double t)> wrench = [](double) { return Wrench{}; };
};

class NetFtEmulator {
 public:
  using Clock = std::chrono::steady_clock;

  explicit NetFtEmulator(NetFtEmulatorOptions options);
  ~NetFtEmulator();
  NetFtEmulator(const NetFtEmulator&) = delete;
  NetFtEmulator& operator=(const NetFtEmulator&) = delete;

  std::uint16_t port() const { return port_; }
  /// The configuration page's TCP port (0 if not served).
  std::uint16_t config_port() const { return config_port_; }
  /// Configuration page requests answered so far.
  long config_requests() const { return config_requests_; }
  /// Sends `n` records of `w` at once (once streaming was requested); for periodic = false.
  void publish(const Wrench& w, int n);

  void silence_for(double seconds);
  void drop_next(int records);
  void swap_next_pair();
  void freeze_data();
  void restart_sequence();
  void set_status(std::uint32_t status);
  /// When the last freeze_data / restart_sequence / set_status took effect (nullopt: none).
  std::optional<Clock::time_point> fault_time() const;
  /// When the last silence began (nullopt: none yet).
  std::optional<Clock::time_point> silence_start() const;

  long start_requests() const { return start_requests_; }
  long stop_requests() const { return stop_requests_; }
  long bias_requests() const { return bias_requests_; }
  long records_sent() const { return records_sent_; }
  bool streaming() const { return streaming_; }

 private:
  void loop();
  void config_loop();
  void send_record(std::uint32_t sequence);
  void send_wrench(std::uint32_t sequence, const Wrench& w);  // mutex held

  NetFtEmulatorOptions options_;
  drivers::Socket socket_;
  std::uint16_t port_ = 0;
  std::thread thread_;
  drivers::Socket config_listener_;
  std::uint16_t config_port_ = 0;
  std::thread config_thread_;
  std::atomic<long> config_requests_{0};
  std::atomic<bool> stop_{false};
  std::atomic<bool> streaming_{false};
  std::atomic<long> start_requests_{0};
  std::atomic<long> stop_requests_{0};
  std::atomic<long> bias_requests_{0};
  std::atomic<long> records_sent_{0};

  mutable std::mutex mutex_;
  sockaddr_in client_{};
  double silence_until_s_ = -1.0;
  std::optional<Clock::time_point> silence_start_;
  int drop_ = 0;
  bool swap_ = false;
  bool frozen_ = false;
  bool restart_ = false;
  std::uint32_t status_ = 0;
  std::int64_t ft_offset_ = 0;  ///< ft_sequence = rdt_sequence + ft_offset_ (until frozen)
  std::uint32_t frozen_ft_ = 0;
  Wrench frozen_wrench_;
  std::optional<Clock::time_point> fault_time_;
  Wrench bias_;
  bool bias_pending_ = false;
  Clock::time_point start_;
  std::uint32_t manual_sequence_ = 0;
};

}  // namespace hrcscan::emulator
