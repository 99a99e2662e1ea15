// The authenticated haptic datagram (v2, core/drivers/HAPTIC_PACKET.md) through the
// receiver's whole policy, decode_haptic_datagram(). Random bytes almost never pass
// the MAC, so the first input byte chooses: bit 0 re-signs the packet under the
// harness's key (the fuzzer then reaches the session and sequence rules), bit 1 keeps
// the receiver state from the previous input (a stream), bits 2-3 cut or pad the
// datagram around 128 bytes. Invariants: a rejected datagram leaves the state as it
// was; an accepted one holds finite values, a unit quaternion, and a sequence above
// the last accepted one of its session.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "core/drivers/haptic_packet.hpp"

namespace {

bool same(const hrcscan::drivers::HapticReceiverState& a, const hrcscan::drivers::HapticReceiverState& b) {
  return a.have_packet == b.have_packet && a.version == b.version && a.session_id == b.session_id &&
         a.sequence == b.sequence && a.clutch == b.clutch && a.retired == b.retired &&
         a.retired_count == b.retired_count;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hrcscan::drivers;
  static HapticReceiverState stream;
  static const HapticKey key = [] {
    HapticKey k{};
    for (std::size_t i = 0; i < k.size(); ++i) k[i] = static_cast<std::uint8_t>(0x5a ^ i);
    return k;
  }();
  if (size == 0) return 0;
  const std::uint8_t mode = data[0];
  std::vector<std::uint8_t> bytes(data + 1, data + size);
  if (mode & 1u) {
    if (bytes.size() < haptic_packet::kV2Bytes) bytes.resize(haptic_packet::kV2Bytes, 0);
    haptic_mac(key, bytes.data(), haptic_packet::kV2MacOffset, bytes.data() + haptic_packet::kV2MacOffset);
  }
  switch ((mode >> 2) & 3u) {
    case 1: bytes.resize(haptic_packet::kV2Bytes - 1 - mode % 32); break;  // a cut MAC
    case 2: bytes.resize(haptic_packet::kV2Bytes + 1, 0); break;          // one byte too many
    default: break;
  }
  HapticReceiverState fresh;
  HapticReceiverState& state = (mode & 2u) ? stream : fresh;
  const HapticReceiverState before = state;
  HapticPacket packet;
  std::uint64_t lost = 0;
  const HapticVerdict v = decode_haptic_datagram(bytes.data(), bytes.size(), &key, state, packet, lost, nullptr);
  const bool taken = v == HapticVerdict::kAccepted || v == HapticVerdict::kNewSession;
  if (v == HapticVerdict::kRestart) std::abort();  // a v1 rule, never with a key
  if (!taken) {
    if (!same(before, state)) std::abort();
    return 0;
  }
  if (!packet.sample.p_TB.allFinite() || !std::isfinite(packet.time_s) ||
      std::fabs(packet.sample.q_TB_TT.norm() - 1.0) > 1e-9 || packet.version != haptic_packet::kVersion2)
    std::abort();
  if (v == HapticVerdict::kAccepted && before.have_packet &&
      (packet.session_id != before.session_id || packet.sequence <= before.sequence))
    std::abort();
  if (v == HapticVerdict::kNewSession && before.have_packet && (before.clutch || packet.sample.button)) std::abort();
  if (state.sequence != packet.sequence || state.session_id != packet.session_id) std::abort();
  return 0;
}
