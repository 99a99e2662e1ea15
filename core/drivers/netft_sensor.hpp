#pragma once
// hrcscan::ForceTorqueSensor on an ATI Net F/T (the paper's mini45 sits on
// one) over its RDT protocol: UDP port 49152.
//
//   request (8 bytes):  uint16 0x1234, uint16 command, uint32 sample count
//                       command 0x0002 start real-time streaming (count 0 = endless),
//                       0x0000 stop, 0x0042 software bias (zero the readings)
//   record (36 bytes):  uint32 rdt_sequence, uint32 ft_sequence, uint32 status,
//                       int32 Fx, Fy, Fz, Tx, Ty, Tz in counts
//   all fields in network byte order; force = counts / counts_per_force (N),
//   torque = counts / counts_per_torque (N·m), both from the sensor's
//   configuration page. A datagram may carry several records.
//
// A receiver thread accumulates the ~1 kHz records; read() returns their mean
// since the previous read (the tick's mean) stamped with the newest record's
// arrival, and the per-axis min and max of the raw force over those records.
// rdt_sequence gaps are counted as dropped records; records that go backwards
// by less than 64 are counted as out of order and discarded (one that fills a
// gap of the last 64 is then no longer counted as dropped). read() fails:
// - once no record has come for stale_s;
// - once ft_sequence (the sensor's own sample counter, which ATI's manual says
//   advances at the internal rate whatever the RDT rate) has not advanced for
//   stale_s while records keep coming: the data froze behind a live stream;
// - on a sequence restart: rdt_sequence back by 64 or more, or ft_sequence
//   backwards (the sensor rebooted, or another client restarted the stream);
// - on a record whose status word is not 0. ATI documents 0 as healthy and bit
//   31 as the summary error bit; any bit stops here (unverified on a sensor).
// start() first reads the sensor's configuration page (netft_config_page.hpp)
// where it answers, and refuses counts per unit that disagree with it.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>

#include "core/drivers/posix_socket.hpp"
#include "core/io/seqlock_value.hpp"
#include "core/robot/interfaces.hpp"

namespace hrcscan::drivers {

namespace rdt {
inline constexpr std::uint16_t kHeader = 0x1234;
inline constexpr std::uint16_t kStop = 0x0000;
inline constexpr std::uint16_t kStartRealTime = 0x0002;
inline constexpr std::uint16_t kSoftwareBias = 0x0042;
inline constexpr std::size_t kRequestBytes = 8;
inline constexpr std::size_t kRecordBytes = 36;
inline constexpr std::uint32_t kStatusErrorBit = 0x80000000u;
}  // namespace rdt

/// Counters of the record stream.
struct NetFtStats {
  long records = 0;       ///< records accepted
  long dropped = 0;       ///< records missing from rdt_sequence (late arrivals excluded)
  long out_of_order = 0;  ///< records whose rdt_sequence went backwards or repeated (discarded)
  long malformed = 0;     ///< datagrams that were not whole records
  std::uint32_t last_status = 0;
};

struct NetFtOptions {
  std::string address = "127.0.0.1";  ///< the sensor's IPv4 address
  std::uint16_t port = 49152;
  std::string local_address = "127.0.0.1";  ///< the local address to bind (the NIC facing the sensor)
  double counts_per_force = 1e6;            ///< counts per N
  double counts_per_torque = 1e6;           ///< counts per N·m
  double stale_s = 0.01;                    ///< no record for this long: stale (10 records at 1 kHz)
  bool bias_on_start = false;               ///< send the software bias command after starting
  double start_timeout_s = 1.0;             ///< for the first record
  /// The configuration page (HTTP, netftapi2.xml) on the sensor's address: 0 = not read.
  std::uint16_t config_port = 80;
  double config_timeout_s = 0.5;  ///< for its reply
  /// Relative disagreement of cfgcpf / cfgcpt with counts_per_force / _torque that refuses to start.
  double config_tolerance = 1e-6;
  std::chrono::steady_clock::time_point epoch = std::chrono::steady_clock::now();

  /// Throws InputError("<where>: ft.<key>: ...") for options the driver cannot run: numeric
  /// IPv4 addresses, a port, counts per unit and timeouts finite and > 0, a tolerance >= 0.
  /// NetFtSensor's constructor calls it.
  void validate(const std::string& where = "Net F/T options") const;
};

/// Builds the 8-byte RDT request.
void encode_rdt_request(std::uint16_t command, std::uint32_t sample_count, std::uint8_t out[8]);

class NetFtSensor final : public ForceTorqueSensor {
 public:
  explicit NetFtSensor(NetFtOptions options);
  ~NetFtSensor() override;
  NetFtSensor(const NetFtSensor&) = delete;
  NetFtSensor& operator=(const NetFtSensor&) = delete;

  /// Binds, asks for endless streaming (and a bias), waits for the first record. Throws DriverError.
  void start();
  /// Asks the sensor to stop streaming and joins the receiver.
  void stop();

  bool read(FtSample& sample) override;
  const std::string& last_error() const override { return error_; }

  /// The counters as of the last datagram. Lock-free (a seqlock copy the receiver
  /// publishes after each datagram): a reader never takes the mutex read() takes, so
  /// the live view may call it every frame without ever delaying the control thread.
  NetFtStats stats() const { return published_.load(); }
  /// What the receiver thread does with one datagram that arrived at `rx_s` (s since
  /// the epoch): checks it is whole records, the sequences and status, and adds the
  /// records to the tick's mean. Locks the mutex. Public for the protocol's fuzzer and
  /// tests, which feed datagrams without a socket.
  void ingest(const std::uint8_t* packet, std::size_t size, double rx_s);
  /// What start() learnt of the configuration page: "" (not asked), or one line for the log.
  const std::string& config_note() const { return config_note_; }
  /// Records averaged by the last successful read(), and the newest rdt_sequence among them.
  long last_read_count() const { return last_read_count_; }
  std::uint32_t last_read_sequence() const { return last_read_sequence_; }

 private:
  void run();
  void check_configuration();
  bool fail(const std::string& why);
  void thread_fail(const std::string& why);  // mutex held
  double now_s() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - options_.epoch).count();
  }

  NetFtOptions options_;
  Socket socket_;
  std::thread thread_;
  std::atomic<bool> stop_{false};

  mutable std::mutex mutex_;
  Wrench sum_;
  long count_ = 0;
  Vec3 force_min_SS_, force_max_SS_;  ///< over the records in sum_
  Wrench last_record_;
  double last_rx_s_ = -1.0;
  bool have_sequence_ = false;
  std::uint32_t last_sequence_ = 0;
  std::uint64_t seen_mask_ = 0;  ///< bit i: record last_sequence_ - i arrived (or came before the first)
  std::uint32_t last_ft_sequence_ = 0;
  double ft_advance_rx_s_ = -1.0;  ///< when ft_sequence last advanced
  NetFtStats stats_;
  SeqlockValue<NetFtStats> published_;  ///< stats_, stored under mutex_ after each change
  bool thread_failed_ = false;
  std::string thread_error_;

  bool failed_ = false;
  std::string error_;
  std::string config_note_;
  long last_read_count_ = 0;
  std::uint32_t last_read_sequence_ = 0;
};

}  // namespace hrcscan::drivers
