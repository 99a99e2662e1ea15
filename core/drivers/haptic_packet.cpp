#include "core/drivers/haptic_packet.hpp"

#include <time.h>

#include <cmath>
#include <cstdio>
#include <cstring>

#include "core/drivers/byte_order.hpp"
#include "core/drivers/haptic_mac.hpp"

namespace hrcscan::drivers {

namespace {

using namespace haptic_packet;

/// Sets *error to the text `why()` makes, only if there is an error to set: without one,
/// a rejected datagram costs no allocation.
template <class Why>
void set_error(std::string* error, Why&& why) {
  if (error != nullptr) *error = why();
}

/// The pose and buttons at `at` (v1: 24, v2: 32); false for a non-finite value or a non-unit quaternion.
bool decode_body(const std::uint8_t* at, HapticPacket& packet, std::string* error) {
  packet.time_s = load_le_f64(at);
  Vec3 p;
  for (int i = 0; i < 3; ++i) p[i] = load_le_f64(at + 8 + 8 * i);
  Quat q(load_le_f64(at + 32), load_le_f64(at + 40), load_le_f64(at + 48), load_le_f64(at + 56));
  if (!p.allFinite() || !q.coeffs().allFinite() || !std::isfinite(packet.time_s)) {
    set_error(error, [&] { return std::string("haptic packet: non-finite value"); });
    return false;
  }
  if (std::fabs(q.norm() - 1.0) > kQuaternionTolerance) {
    set_error(error,
              [&] { return std::string("haptic packet: quaternion norm " + std::to_string(q.norm()) + " is not 1"); });
    return false;
  }
  packet.sample.p_TB = p;
  packet.sample.q_TB_TT = q.normalized();
  packet.buttons = load_le<std::uint32_t>(at + 64);
  packet.sample.button = (packet.buttons & kClutchBit) != 0;
  return true;
}

void encode_body(const HapticPacket& packet, std::uint8_t* at) {
  store_le_f64(at, packet.time_s);
  for (int i = 0; i < 3; ++i) store_le_f64(at + 8 + 8 * i, packet.sample.p_TB[i]);
  const Quat& q = packet.sample.q_TB_TT;
  store_le_f64(at + 32, q.w());
  store_le_f64(at + 40, q.x());
  store_le_f64(at + 48, q.y());
  store_le_f64(at + 56, q.z());
  std::uint32_t buttons = packet.buttons & ~kClutchBit;
  if (packet.sample.button) buttons |= kClutchBit;
  store_le<std::uint32_t>(at + 64, buttons);
}

bool retired(const HapticReceiverState& state, std::uint64_t session) {
  const std::size_t n = state.retired_count < kRetiredSessions ? state.retired_count : kRetiredSessions;
  for (std::size_t i = 0; i < n; ++i) {
    if (state.retired[i] == session) return true;
  }
  return false;
}

HapticVerdict decode_v1(const std::uint8_t* data, std::size_t size, HapticReceiverState& state, HapticPacket& packet,
                        std::uint64_t& lost, std::string* error) {
  if (size < kBytes) {
    set_error(error, [&] {
      return std::string("haptic packet of " + std::to_string(size) + " bytes, expected " + std::to_string(kBytes));
    });
    return HapticVerdict::kMalformed;
  }
  HapticPacket p;
  p.version = kVersion;
  p.sequence = load_le<std::uint64_t>(data + 8);
  if (!decode_body(data + 16, p, error)) return HapticVerdict::kMalformed;
  HapticVerdict verdict = HapticVerdict::kAccepted;
  if (state.have_packet && state.version == kVersion) {
    if (p.sequence <= state.sequence) {
      if (state.sequence - p.sequence <= kV1RestartJump) {
        set_error(error, [&] {
          return std::string("haptic packet: sequence " + std::to_string(p.sequence) + " does not advance past " +
                             std::to_string(state.sequence));
        });
        return HapticVerdict::kOutOfOrder;
      }
      if (state.session_locked) {
        set_error(error, [&] {
          return std::string("haptic packet: sequence " + std::to_string(p.sequence) + " jumps back from " +
                             std::to_string(state.sequence) + ": a restart refused once the run has started");
        });
        return HapticVerdict::kSessionRefused;
      }
      verdict = HapticVerdict::kRestart;
    } else {
      lost = p.sequence - state.sequence - 1;
    }
  }
  packet = p;
  state.have_packet = true;
  state.version = kVersion;
  state.sequence = p.sequence;
  state.clutch = p.sample.button;
  return verdict;
}

/// Why a v2 session with time `t` cannot be adopted now ("" if it can).
const char* session_refusal(const HapticReceiverState& state, const HapticPacket& p, double now_unix_s) {
  if (state.session_locked) return "refused: no new session once the run has started";
  if (retired(state, p.session_id)) return "was already replaced";
  if (p.sample.button || (state.have_packet && state.clutch)) return "refused: a new session needs the clutch released";
  // Written so that a NaN clock (or time) refuses too.
  static_assert(kSessionClockTolerance_s == 5.0, "the text below says 5 s");
  if (!(std::fabs(p.time_s - now_unix_s) <= kSessionClockTolerance_s)) {
    return "refused: its time_s is not within 5 s of this receiver's clock (an old recording, or the clocks "
           "of sender and receiver differ: synchronise them, e.g. NTP)";
  }
  return "";
}

HapticVerdict decode_v2(const std::uint8_t* data, std::size_t size, const HapticMacKey& key, HapticReceiverState& state,
                        double now_unix_s, HapticPacket& packet, std::uint64_t& lost, std::string* error) {
  if (size < kV2Bytes) {
    set_error(error, [&] {
      return std::string("haptic packet v2 of " + std::to_string(size) + " bytes, expected " +
                         std::to_string(kV2Bytes) + " (MAC cut short)");
    });
    return HapticVerdict::kTruncated;
  }
  if (size > kV2Bytes) {
    set_error(error, [&] {
      return std::string("haptic packet v2 of " + std::to_string(size) + " bytes, expected exactly " +
                         std::to_string(kV2Bytes));
    });
    return HapticVerdict::kMalformed;
  }
  if (!key.verify(data, kV2MacOffset, data + kV2MacOffset)) {  // fails closed: a MAC that cannot be computed
    set_error(error, [&] {
      return std::string("haptic packet v2: the MAC does not verify (forged, altered, or another key)");
    });
    return HapticVerdict::kBadMac;
  }
  HapticPacket p;
  p.version = kVersion2;
  p.session_id = load_le<std::uint64_t>(data + 8);
  p.sequence = load_le<std::uint64_t>(data + 16);
  if (!decode_body(data + 24, p, error)) return HapticVerdict::kMalformed;
  const bool same_session = state.have_packet && state.version == kVersion2 && state.session_id == p.session_id;
  HapticVerdict verdict = HapticVerdict::kAccepted;
  if (same_session) {
    if (p.sequence == state.sequence) {
      set_error(error, [&] {
        return std::string("haptic packet v2: sequence " + std::to_string(p.sequence) + " again (replayed)");
      });
      return HapticVerdict::kReplayed;
    }
    if (p.sequence < state.sequence) {
      set_error(error, [&] {
        return std::string("haptic packet v2: sequence " + std::to_string(p.sequence) + " is below " +
                           std::to_string(state.sequence) + " (reordered or replayed)");
      });
      return HapticVerdict::kOutOfOrder;
    }
    lost = p.sequence - state.sequence - 1;
  } else {
    // A session is adopted only before the run starts, while the clutch is released in the
    // new packet and in the stream it replaces, never one that was already replaced, and only
    // with a time_s near the receiver's clock (not an old recording).
    const char* refusal = session_refusal(state, p, now_unix_s);
    if (*refusal != '\0') {
      if (error != nullptr) {
        char delta[64];
        std::snprintf(delta, sizeof delta, " (time_s %.3f s, receiver %.3f s)", p.time_s, now_unix_s);
        *error = "haptic packet v2: session " + std::to_string(p.session_id) + " " + refusal + delta;
      }
      return HapticVerdict::kSessionRefused;
    }
    if (state.have_packet && state.version == kVersion2) {
      state.retired[state.retired_count % kRetiredSessions] = state.session_id;
      ++state.retired_count;
      verdict = HapticVerdict::kNewSession;
    }
  }
  packet = p;
  state.have_packet = true;
  state.version = kVersion2;
  state.session_id = p.session_id;
  state.sequence = p.sequence;
  state.clutch = p.sample.button;
  return verdict;
}

}  // namespace

bool haptic_mac(const HapticKey& key, const std::uint8_t* data, std::size_t size, std::uint8_t mac[kMacBytes]) {
  return HapticMacKey(key).compute(data, size, mac);
}

double haptic_unix_time_s() noexcept {
  timespec ts{};
  if (::clock_gettime(CLOCK_REALTIME, &ts) != 0) return std::nan("");  // refuses every new session
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

void encode_haptic_packet(const HapticPacket& packet, std::uint8_t out[kBytes]) {
  std::memset(out, 0, kBytes);
  std::memcpy(out, kMagic, 4);
  store_le<std::uint16_t>(out + 4, kVersion);
  store_le<std::uint64_t>(out + 8, packet.sequence);
  encode_body(packet, out + 16);
}

void encode_haptic_packet_v2(const HapticPacket& packet, const HapticMacKey& key, std::uint8_t out[kV2Bytes]) {
  std::memset(out, 0, kV2Bytes);
  std::memcpy(out, kMagic, 4);
  store_le<std::uint16_t>(out + 4, kVersion2);
  store_le<std::uint64_t>(out + 8, packet.session_id);
  store_le<std::uint64_t>(out + 16, packet.sequence);
  encode_body(packet, out + 24);
  // A MAC that cannot be computed stays zero: the receiver drops the packet (kBadMac).
  (void)key.compute(out, kV2MacOffset, out + kV2MacOffset);
}

void encode_haptic_packet_v2(const HapticPacket& packet, const HapticKey& key, std::uint8_t out[kV2Bytes]) {
  encode_haptic_packet_v2(packet, HapticMacKey(key), out);
}

bool decode_haptic_packet(const std::uint8_t* data, std::size_t size, HapticPacket& packet, std::string& error) {
  if (size < kBytes) {
    error = "haptic packet of " + std::to_string(size) + " bytes, expected " + std::to_string(kBytes);
    return false;
  }
  if (std::memcmp(data, kMagic, 4) != 0) {
    error = "haptic packet: wrong magic (expected \"HRCH\")";
    return false;
  }
  const std::uint16_t version = load_le<std::uint16_t>(data + 4);
  if (version != kVersion) {
    error = "haptic packet: version " + std::to_string(version) + ", expected " + std::to_string(kVersion);
    return false;
  }
  HapticPacket p;
  p.version = kVersion;
  p.sequence = load_le<std::uint64_t>(data + 8);
  if (!decode_body(data + 16, p, &error)) return false;
  packet = p;
  return true;
}

const char* haptic_verdict_name(HapticVerdict verdict) noexcept {
  switch (verdict) {
    case HapticVerdict::kAccepted:
      return "accepted";
    case HapticVerdict::kNewSession:
      return "new_session";
    case HapticVerdict::kRestart:
      return "restart";
    case HapticVerdict::kMalformed:
      return "malformed";
    case HapticVerdict::kUnauthenticated:
      return "unauthenticated";
    case HapticVerdict::kNoKey:
      return "no_key";
    case HapticVerdict::kTruncated:
      return "truncated";
    case HapticVerdict::kBadMac:
      return "bad_mac";
    case HapticVerdict::kReplayed:
      return "replayed";
    case HapticVerdict::kOutOfOrder:
      return "out_of_order";
    case HapticVerdict::kSessionRefused:
      return "session_refused";
  }
  return "unknown";
}

HapticVerdict decode_haptic_datagram(const std::uint8_t* data, std::size_t size, const HapticKey* key,
                                     HapticReceiverState& state, double now_unix_s, HapticPacket& packet,
                                     std::uint64_t& lost, std::string* error) {
  if (key == nullptr)
    return decode_haptic_datagram(data, size, static_cast<const HapticMacKey*>(nullptr), state, now_unix_s, packet,
                                  lost, error);
  const HapticMacKey keyed(*key);
  return decode_haptic_datagram(data, size, &keyed, state, now_unix_s, packet, lost, error);
}

HapticVerdict decode_haptic_datagram(const std::uint8_t* data, std::size_t size, const HapticMacKey* key,
                                     HapticReceiverState& state, double now_unix_s, HapticPacket& packet,
                                     std::uint64_t& lost, std::string* error) {
  lost = 0;
  if (data == nullptr || size < 6 || std::memcmp(data, kMagic, 4) != 0) {
    set_error(error,
              [&] { return std::string("haptic packet: wrong magic (expected \"HRCH\") or shorter than 6 bytes"); });
    return HapticVerdict::kMalformed;
  }
  const std::uint16_t version = load_le<std::uint16_t>(data + 4);
  if (version == kVersion) {
    if (key != nullptr) {
      set_error(error, [&] {
        return std::string("haptic packet: version 1 (unauthenticated) refused: this receiver has a key");
      });
      return HapticVerdict::kUnauthenticated;
    }
    return decode_v1(data, size, state, packet, lost, error);
  }
  if (version == kVersion2) {
    if (key == nullptr) {
      set_error(error, [&] { return std::string("haptic packet: version 2 but no haptic.key_file configured"); });
      return HapticVerdict::kNoKey;
    }
    return decode_v2(data, size, *key, state, now_unix_s, packet, lost, error);
  }
  set_error(error,
            [&] { return std::string("haptic packet: version " + std::to_string(version) + ", expected 1 or 2"); });
  return HapticVerdict::kMalformed;
}

}  // namespace hrcscan::drivers
