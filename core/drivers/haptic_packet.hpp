#pragma once
// The haptic UDP packet: how any master device (a Touch / Touch X through
// touch_bridge, a SpaceMouse, a VR controller) feeds hrcscan. Layout, byte
// order, the MAC and test vectors: core/drivers/HAPTIC_PACKET.md. Little-endian.
//
// Version 1 (88 bytes, unauthenticated: accepted only on a loopback bind):
//   0  char[4]    magic "HRCH"
//   4  uint16     version (1)
//   6  uint16     reserved (0)
//   8  uint64     sequence: +1 per packet
//   16 float64    time_s: the sender's monotonic clock (s)
//   24 float64[3] tip position p_TB (m)
//   48 float64[4] tip orientation R_TB_TT as qw, qx, qy, qz (unit norm)
//   80 uint32     buttons: bit 0 = clutch (1 while held); bits 1–31 free
//   84 uint32     reserved (0)
//
// Version 2 (128 bytes exactly, authenticated):
//   0  char[4]    magic "HRCH"
//   4  uint16     version (2)
//   6  uint16     reserved (0)
//   8  uint64     session id: drawn at random when the sender starts
//   16 uint64     sequence: strictly increasing within the session
//   24 float64    time_s: the sender's wall clock at send (Unix time, s)
//   32 float64[3] p_TB (m)
//   56 float64[4] qw, qx, qy, qz
//   88 uint32     buttons
//   92 uint32     reserved (0)
//   96 byte[32]   HMAC-SHA256(key, bytes 0..95)
//
// decode_haptic_datagram() is the whole receiver policy as a pure function of
// (bytes, key, receiver state, the receiver's wall-clock time): no I/O, no clock
// of its own, no allocation (unless an error text is asked for), so a fuzz
// harness can call it directly.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "core/control/types.hpp"

namespace hrcscan::drivers {

class HapticMacKey;  // haptic_mac.hpp

namespace haptic_packet {
inline constexpr char kMagic[4] = {'H', 'R', 'C', 'H'};
inline constexpr std::uint16_t kVersion = 1;
inline constexpr std::size_t kBytes = 88;
inline constexpr std::uint16_t kVersion2 = 2;
inline constexpr std::size_t kV2Bytes = 128;
inline constexpr std::size_t kV2MacOffset = 96;  ///< the MAC covers bytes [0, 96)
inline constexpr std::size_t kMacBytes = 32;
inline constexpr std::size_t kKeyBytes = 32;
inline constexpr std::uint32_t kClutchBit = 1u;
/// |‖q‖ − 1| above this is rejected; below, q is normalised.
inline constexpr double kQuaternionTolerance = 1e-3;
/// Session ids the receiver remembers as replaced (never accepted again).
inline constexpr std::size_t kRetiredSessions = 16;
/// A new v2 session is adopted only if its packet's time_s (the sender's Unix time) is
/// within this of the receiver's clock: an old recording cannot start a session.
inline constexpr double kSessionClockTolerance_s = 5.0;
}  // namespace haptic_packet

/// The shared HMAC-SHA256 key (32 bytes; file format in HAPTIC_PACKET.md).
using HapticKey = std::array<std::uint8_t, haptic_packet::kKeyBytes>;

struct HapticPacket {
  std::uint16_t version = 1;
  std::uint64_t session_id = 0;  ///< version 2 only
  std::uint64_t sequence = 0;
  double time_s = 0.0;
  HapticSample sample;        ///< p_TB, q_TB_TT, button (= clutch bit)
  std::uint32_t buttons = 0;  ///< all button bits
};

/// Writes the 88 bytes of version 1. `packet.buttons` bit 0 is forced to `packet.sample.button`.
void encode_haptic_packet(const HapticPacket& packet, std::uint8_t out[haptic_packet::kBytes]);
/// Writes the 128 bytes of version 2 (session id, sequence, MAC under `key`).
void encode_haptic_packet_v2(const HapticPacket& packet, const HapticKey& key,
                             std::uint8_t out[haptic_packet::kV2Bytes]);
/// The same under a key keyed once (no allocation per packet).
void encode_haptic_packet_v2(const HapticPacket& packet, const HapticMacKey& key,
                             std::uint8_t out[haptic_packet::kV2Bytes]);
/// HMAC-SHA256 of `size` bytes under `key` (HapticMacKey, keyed for this call). False
/// (and `mac` zeroed) if it could not be computed.
[[nodiscard]] bool haptic_mac(const HapticKey& key, const std::uint8_t* data, std::size_t size,
                              std::uint8_t mac[haptic_packet::kMacBytes]);

/// Reads a version 1 datagram (>= 88 bytes; trailing bytes are ignored). Returns false
/// with `error` for a wrong magic or version, a short datagram, a non-finite
/// value or a quaternion that is not unit norm.
bool decode_haptic_packet(const std::uint8_t* data, std::size_t size, HapticPacket& packet, std::string& error);

/// What the receiver remembers between datagrams (all of it: the decoder is pure).
struct HapticReceiverState {
  bool have_packet = false;                                              ///< a packet has been accepted
  std::uint16_t version = 0;                                             ///< of the accepted stream
  std::uint64_t session_id = 0;                                          ///< v2: the current session
  std::uint64_t sequence = 0;                                            ///< the last accepted sequence
  bool clutch = false;                                                   ///< the last accepted packet's clutch bit
  std::array<std::uint64_t, haptic_packet::kRetiredSessions> retired{};  ///< replaced session ids (a ring)
  std::size_t retired_count = 0;  ///< how many were ever retired (the ring holds the newest)
  /// Set once the control loop has read the device: from then on no new session (v2) or
  /// restart (v1) is adopted, whatever the clutch (kSessionRefused).
  bool session_locked = false;

  bool operator==(const HapticReceiverState&) const = default;
};

enum class HapticVerdict {
  kAccepted,         ///< take `packet`; `lost` sequence numbers were skipped
  kNewSession,       ///< v2: a new session id (sender restart) adopted; take `packet`
  kRestart,          ///< v1 only: the sequence jumped back by > kV1RestartJump; take `packet`
  kMalformed,        ///< not a haptic packet, bad version, bad value
  kUnauthenticated,  ///< version 1 while a key is configured
  kNoKey,            ///< version 2 but the receiver has no key
  kTruncated,        ///< version 2 header but not exactly 128 bytes (a cut MAC)
  kBadMac,           ///< the MAC does not verify: forged, altered, or another key
  kReplayed,         ///< v2: the sequence equals the last accepted (the same packet again)
  kOutOfOrder,       ///< the sequence is below the last accepted (reordered, or an old packet replayed)
  kSessionRefused,   ///< v2: a new session while the clutch is held, a replaced session id, or a
                     ///< session whose time_s is not within kSessionClockTolerance_s of the receiver's
                     ///< clock; v1 or v2: a new session or restart once `session_locked`
};

const char* haptic_verdict_name(HapticVerdict verdict) noexcept;

/// v1 only: a sequence more than this far behind is a sender restart.
inline constexpr std::uint64_t kV1RestartJump = 1000;

/// The receiver's rules, for one datagram. With `key` set only version 2 is accepted;
/// without it only version 1 (the caller allows that on a loopback bind only).
/// `now_unix_s` is the receiver's wall clock (CLOCK_REALTIME, s): a new v2 session's
/// time_s must be within kSessionClockTolerance_s of it.
/// On kAccepted / kNewSession / kRestart `packet` is filled and `state` advanced;
/// otherwise `state` is unchanged and `error` (if not null) says why (may allocate).
/// `lost` is the count of skipped sequence numbers (0 unless kAccepted).
/// Without `error` nothing is allocated, whatever the datagram.
HapticVerdict decode_haptic_datagram(const std::uint8_t* data, std::size_t size, const HapticMacKey* key,
                                     HapticReceiverState& state, double now_unix_s, HapticPacket& packet,
                                     std::uint64_t& lost, std::string* error = nullptr);
/// The same with a raw key (keyed for this call: allocates; for tests and tools).
HapticVerdict decode_haptic_datagram(const std::uint8_t* data, std::size_t size, const HapticKey* key,
                                     HapticReceiverState& state, double now_unix_s, HapticPacket& packet,
                                     std::uint64_t& lost, std::string* error = nullptr);

/// The wall clock the receiver compares a new session's time_s with (CLOCK_REALTIME, s).
double haptic_unix_time_s() noexcept;

}  // namespace hrcscan::drivers
