#pragma once
// The haptic UDP packet (haptic_packet.hpp) on the wire: a receiver that is
// hrcscan's HapticDevice, and a sender for bridges and tests.
//
// The receiver binds exactly the configured address and port and applies
// decode_haptic_datagram (haptic_packet.hpp) to each datagram: with a key only
// authenticated version 2 packets of one session, strictly increasing, are
// taken; without one (allowed on a loopback bind only) version 1. It keeps the
// newest accepted packet, counts sequence gaps (lost) and every dropped
// datagram by its reason. read() fails once no packet has come for stale_s.
//
// The first read() locks the session: from then on no new session (or v1
// restart) is adopted, so the arm never follows a second sender. The receiver
// thread shares no lock with read(): it publishes the newest accepted sample,
// the counters and the last dropped datagrams through seqlocks, and allocates
// nothing per datagram (the reasons' texts are made when stats() asks).

#include <atomic>
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <thread>

#include "core/drivers/haptic_mac.hpp"
#include "core/drivers/haptic_packet.hpp"
#include "core/drivers/posix_socket.hpp"
#include "core/io/seqlock_value.hpp"
#include "core/robot/interfaces.hpp"

namespace hrcscan::drivers {

/// The receiver's counters (plain numbers: lock-free to read, HapticUdpDevice::counts()).
struct HapticUdpCounts {
  long packets = 0;          ///< packets accepted
  long lost = 0;             ///< sequence numbers skipped (saturates at LONG_MAX)
  long out_of_order = 0;     ///< dropped: the sequence went backwards (v1: or repeated)
  long malformed = 0;        ///< dropped: failed to decode (or v2 at a receiver without a key)
  long restarts = 0;         ///< the sender started over (v2: a new session id adopted)
  long unauthenticated = 0;  ///< dropped: version 1 at a receiver with a key
  long truncated = 0;        ///< dropped: a v2 datagram shorter than 128 bytes (MAC cut)
  long bad_mac = 0;          ///< dropped: the MAC does not verify (forged, altered, other key)
  long replayed = 0;         ///< dropped: v2, the last accepted sequence again
  long session_refused = 0;  ///< dropped: a new session refused (clutch held, replaced, stale time_s, or the
                             ///< run has started)

  /// Every datagram dropped by an authentication or sequence rule.
  long rejected() const { return out_of_order + unauthenticated + truncated + bad_mac + replayed + session_refused; }
};

/// The counters and why the last datagrams were dropped.
struct HapticUdpStats : HapticUdpCounts {
  std::string last_malformed;  ///< why the last malformed datagram was rejected
  std::string last_rejected;   ///< why the last dropped datagram (any reason) was rejected
};

/// True for 127.0.0.0/8 (a numeric IPv4 address; false for anything else).
bool is_loopback_ipv4(const std::string& address);

struct HapticUdpOptions {
  std::string bind_address = "127.0.0.1";  ///< the local address to listen on
  std::uint16_t port = 49200;              ///< 0: an ephemeral port (tests)
  /// Only datagrams from this IPv4 address are read ("" = from any sender; "0.0.0.0" is refused).
  std::string sender_address;
  /// The shared key: only authenticated version 2 packets are accepted. Without one the
  /// receiver takes unauthenticated version 1, and only on a loopback bind_address.
  std::optional<HapticKey> key;
  double stale_s = 0.05;         ///< no packet for this long: the device is silent
  double start_timeout_s = 5.0;  ///< wait_for_first()
  std::chrono::steady_clock::time_point epoch = std::chrono::steady_clock::now();

  /// Throws InputError("<where>: haptic.<key>: ...") for options the receiver cannot run:
  /// numeric IPv4 addresses, stale_s and start_timeout_s finite and > 0. HapticUdpDevice's
  /// constructor calls it (its security rules — a key off loopback, no 0.0.0.0 sender filter
  /// — stay the device's own: DriverError).
  void validate(const std::string& where = "haptic options") const;
};

class HapticUdpDevice final : public HapticDevice {
 public:
  /// Binds and starts the receiver. Throws DriverError (also for no key on a
  /// non-loopback bind, or a 0.0.0.0 sender filter).
  explicit HapticUdpDevice(HapticUdpOptions options);
  ~HapticUdpDevice() override;
  HapticUdpDevice(const HapticUdpDevice&) = delete;
  HapticUdpDevice& operator=(const HapticUdpDevice&) = delete;

  /// Blocks until the first packet arrives; throws DriverError after start_timeout_s.
  void wait_for_first();
  std::uint16_t port() const { return port_; }

  bool read(HapticReading& reading) override;
  const std::string& last_error() const override { return error_; }
  /// The counters and the last reasons (the texts are made here, allocating: not for the
  /// control thread). Lock-free like counts().
  HapticUdpStats stats() const;
  /// The counters as of the last datagram. Lock-free (a seqlock copy the receiver
  /// publishes after each datagram): the live view calls it every frame.
  HapticUdpCounts counts() const { return published_.load(); }

 private:
  /// The newest accepted sample, as plain words for the seqlock.
  struct Latest {
    double p_TB[3] = {0, 0, 0};
    double q_TB_TT[4] = {1, 0, 0, 0};  ///< w, x, y, z
    bool button = false;
    double rx_s = -1.0;        ///< when it arrived (s since options_.epoch); < 0: none yet
    std::uint64_t stream = 0;  ///< +1 for each session (v2) or restart (v1) adopted
  };
  /// A dropped datagram, kept so that stats() can say why (the decoder is pure: the same
  /// bytes, state and clock give the same verdict and text).
  struct Dropped {
    static constexpr std::size_t kKeptBytes = 256;  ///< the decoder reads no byte past 128
    std::uint8_t bytes[kKeptBytes] = {};
    std::size_t size = 0;       ///< the datagram's size (0: none dropped yet)
    HapticReceiverState state;  ///< the receiver's state before it
    double now_unix_s = 0.0;
  };
  void run();
  bool fail(const std::string& why);
  std::string reason(const Dropped& dropped) const;
  double now_s() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - options_.epoch).count();
  }

  HapticUdpOptions options_;
  HapticMacKey mac_key_;  ///< keyed once from options_.key (unkeyed without one)
  Socket socket_;
  std::uint16_t port_ = 0;
  std::uint32_t sender_filter_ = 0;  ///< network order; 0 = any
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> session_locked_{false};  ///< set by the first read()

  // Published by the receiver thread (its own state stays in run()).
  SeqlockValue<Latest> latest_;
  SeqlockValue<HapticUdpCounts> published_;
  SeqlockValue<Dropped> last_rejected_;
  SeqlockValue<Dropped> last_malformed_;

  // The control thread's (read()).
  bool read_once_ = false;
  std::uint64_t stream_ = 0;  ///< the stream the first read() saw
  bool failed_ = false;
  std::string error_;
};

/// Sends haptic packets to one destination, numbering them: version 2, signed,
/// under a random session id when given a key; version 1 without one.
class HapticUdpSender {
 public:
  /// Connects a UDP socket to address:port. Throws DriverError (std::runtime_error
  /// if the random source fails).
  HapticUdpSender(const std::string& address, std::uint16_t port, std::optional<HapticKey> key = std::nullopt);
  /// Sends one packet with the next sequence number. Returns false with `error`.
  /// `time_s` is version 1's (informational); a version 2 packet carries this machine's
  /// wall clock at send instead (haptic_unix_time_s(): a receiver adopts a new session
  /// only near its own clock).
  bool send(const HapticSample& sample, double time_s, std::uint32_t buttons, std::string& error);
  std::uint64_t next_sequence() const { return sequence_; }
  void set_next_sequence(std::uint64_t sequence) { sequence_ = sequence; }
  std::uint64_t session_id() const { return session_id_; }
  /// A new session (what a restarted sender does); the sequence goes on unless set.
  void set_session_id(std::uint64_t session_id) { session_id_ = session_id; }
  bool authenticated() const { return key_.has_value(); }

 private:
  Socket socket_;
  std::optional<HapticMacKey> key_;
  std::uint64_t session_id_ = 0;
  std::uint64_t sequence_ = 0;
};

}  // namespace hrcscan::drivers
