#include "core/drivers/haptic_packet.hpp"

#include <openssl/crypto.h>
#include <openssl/evp.h>
#include <openssl/hmac.h>

#include <cmath>
#include <cstring>

#include "core/drivers/byte_order.hpp"

namespace hrcscan::drivers {

namespace {

using namespace haptic_packet;

void set_error(std::string* error, const std::string& why) {
  if (error != nullptr) *error = why;
}

/// The pose and buttons at `at` (v1: 24, v2: 32); false for a non-finite value or a non-unit quaternion.
bool decode_body(const std::uint8_t* at, HapticPacket& packet, std::string* error) {
  packet.time_s = load_le_f64(at);
  Vec3 p;
  for (int i = 0; i < 3; ++i) p[i] = load_le_f64(at + 8 + 8 * i);
  Quat q(load_le_f64(at + 32), load_le_f64(at + 40), load_le_f64(at + 48), load_le_f64(at + 56));
  if (!p.allFinite() || !q.coeffs().allFinite() || !std::isfinite(packet.time_s)) {
    set_error(error, "haptic packet: non-finite value");
    return false;
  }
  if (std::fabs(q.norm() - 1.0) > kQuaternionTolerance) {
    set_error(error, "haptic packet: quaternion norm " + std::to_string(q.norm()) + " is not 1");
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
    set_error(error, "haptic packet of " + std::to_string(size) + " bytes, expected " + std::to_string(kBytes));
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
        set_error(error, "haptic packet: sequence " + std::to_string(p.sequence) + " does not advance past " +
                             std::to_string(state.sequence));
        return HapticVerdict::kOutOfOrder;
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

HapticVerdict decode_v2(const std::uint8_t* data, std::size_t size, const HapticKey& key, HapticReceiverState& state,
                        HapticPacket& packet, std::uint64_t& lost, std::string* error) {
  if (size < kV2Bytes) {
    set_error(error, "haptic packet v2 of " + std::to_string(size) + " bytes, expected " + std::to_string(kV2Bytes) +
                         " (MAC cut short)");
    return HapticVerdict::kTruncated;
  }
  if (size > kV2Bytes) {
    set_error(error, "haptic packet v2 of " + std::to_string(size) + " bytes, expected exactly " +
                         std::to_string(kV2Bytes));
    return HapticVerdict::kMalformed;
  }
  std::uint8_t mac[kMacBytes];
  haptic_mac(key, data, kV2MacOffset, mac);
  if (CRYPTO_memcmp(mac, data + kV2MacOffset, kMacBytes) != 0) {
    set_error(error, "haptic packet v2: the MAC does not verify (forged, altered, or another key)");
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
      set_error(error, "haptic packet v2: sequence " + std::to_string(p.sequence) + " again (replayed)");
      return HapticVerdict::kReplayed;
    }
    if (p.sequence < state.sequence) {
      set_error(error, "haptic packet v2: sequence " + std::to_string(p.sequence) + " is below " +
                           std::to_string(state.sequence) + " (reordered or replayed)");
      return HapticVerdict::kOutOfOrder;
    }
    lost = p.sequence - state.sequence - 1;
  } else {
    // A session is adopted only while the clutch is released, in the new packet and in the
    // stream it replaces, and never one that was already replaced.
    if (p.sample.button || (state.have_packet && state.clutch) || retired(state, p.session_id)) {
      set_error(error, "haptic packet v2: session " + std::to_string(p.session_id) +
                           (retired(state, p.session_id) ? " was already replaced"
                                                         : " refused: a new session needs the clutch released"));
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

void haptic_mac(const HapticKey& key, const std::uint8_t* data, std::size_t size, std::uint8_t mac[kMacBytes]) {
  unsigned int length = 0;
  if (HMAC(EVP_sha256(), key.data(), static_cast<int>(key.size()), data, size, mac, &length) == nullptr ||
      length != kMacBytes) {
    std::memset(mac, 0, kMacBytes);  // never verifies against a real MAC by chance: 2^-256
  }
}

void encode_haptic_packet(const HapticPacket& packet, std::uint8_t out[kBytes]) {
  std::memset(out, 0, kBytes);
  std::memcpy(out, kMagic, 4);
  store_le<std::uint16_t>(out + 4, kVersion);
  store_le<std::uint64_t>(out + 8, packet.sequence);
  encode_body(packet, out + 16);
}

void encode_haptic_packet_v2(const HapticPacket& packet, const HapticKey& key, std::uint8_t out[kV2Bytes]) {
  std::memset(out, 0, kV2Bytes);
  std::memcpy(out, kMagic, 4);
  store_le<std::uint16_t>(out + 4, kVersion2);
  store_le<std::uint64_t>(out + 8, packet.session_id);
  store_le<std::uint64_t>(out + 16, packet.sequence);
  encode_body(packet, out + 24);
  haptic_mac(key, out, kV2MacOffset, out + kV2MacOffset);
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
    case HapticVerdict::kAccepted: return "accepted";
    case HapticVerdict::kNewSession: return "new_session";
    case HapticVerdict::kRestart: return "restart";
    case HapticVerdict::kMalformed: return "malformed";
    case HapticVerdict::kUnauthenticated: return "unauthenticated";
    case HapticVerdict::kNoKey: return "no_key";
    case HapticVerdict::kTruncated: return "truncated";
    case HapticVerdict::kBadMac: return "bad_mac";
    case HapticVerdict::kReplayed: return "replayed";
    case HapticVerdict::kOutOfOrder: return "out_of_order";
    case HapticVerdict::kSessionRefused: return "session_refused";
  }
  return "unknown";
}

HapticVerdict decode_haptic_datagram(const std::uint8_t* data, std::size_t size, const HapticKey* key,
                                     HapticReceiverState& state, HapticPacket& packet, std::uint64_t& lost,
                                     std::string* error) {
  lost = 0;
  if (data == nullptr || size < 6 || std::memcmp(data, kMagic, 4) != 0) {
    set_error(error, "haptic packet: wrong magic (expected \"HRCH\") or shorter than 6 bytes");
    return HapticVerdict::kMalformed;
  }
  const std::uint16_t version = load_le<std::uint16_t>(data + 4);
  if (version == kVersion) {
    if (key != nullptr) {
      set_error(error, "haptic packet: version 1 (unauthenticated) refused: this receiver has a key");
      return HapticVerdict::kUnauthenticated;
    }
    return decode_v1(data, size, state, packet, lost, error);
  }
  if (version == kVersion2) {
    if (key == nullptr) {
      set_error(error, "haptic packet: version 2 but no haptic.key_file configured");
      return HapticVerdict::kNoKey;
    }
    return decode_v2(data, size, *key, state, packet, lost, error);
  }
  set_error(error, "haptic packet: version " + std::to_string(version) + ", expected 1 or 2");
  return HapticVerdict::kMalformed;
}

}  // namespace hrcscan::drivers
