// The unauthenticated haptic datagram (v1, loopback only) through the receiver's rules,
// decode_haptic_datagram() without a key, as a stream: one input is a sequence of
// datagrams, each [mode][length][length bytes], decoded in order from a fresh state.
// `mode` steers: bit 0 writes a valid v1 header, bit 1 sets the sequence to the last
// accepted one plus a step from bits 2-6 (−16..15; below −8 times 100: far enough back
// to be a restart), reaching "lost", "out of order" and "restart"; bit 7 locks the
// session first (the control loop has read the device).
// Invariants: a rejected datagram leaves the state as it was and the reason asked for
// changes no verdict; an accepted one is finite, unit, version 1, advances the sequence
// (counting the gap as lost) or is a restart (back by more than 1000, unlocked only);
// a v2 datagram is refused (no key).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "core/drivers/byte_order.hpp"
#include "core/drivers/haptic_packet.hpp"
#include "tests/fuzz/fuzz_support.hpp"

namespace {

using namespace hrcscan::drivers;

void one(std::vector<std::uint8_t>& bytes, std::uint8_t mode, HapticReceiverState& state) {
  if (mode & 1u) {
    if (bytes.size() < haptic_packet::kBytes) bytes.resize(haptic_packet::kBytes, 0);
    std::memcpy(bytes.data(), haptic_packet::kMagic, 4);
    store_le<std::uint16_t>(bytes.data() + 4, haptic_packet::kVersion);
    store_le_f64(bytes.data() + 48, 1.0);  // qw: a unit quaternion if the rest is zero
  }
  if ((mode & 2u) && bytes.size() >= 16) {
    const int step = static_cast<int>((mode >> 2) & 0x1f) - 16;  // -16 .. 15
    const std::int64_t delta = step < -8 ? 100 * step : step;    // far back (a restart) or near
    store_le<std::uint64_t>(bytes.data() + 8, state.sequence + static_cast<std::uint64_t>(delta));
  }
  if (mode & 0x80u) state.session_locked = true;
  const HapticReceiverState before = state;
  HapticPacket packet;
  std::uint64_t lost = 0;
  const HapticVerdict v = decode_haptic_datagram(bytes.data(), bytes.size(), static_cast<const HapticKey*>(nullptr),
                                                 state, 0.0, packet, lost);
  {
    HapticReceiverState again = before;
    HapticPacket p2;
    std::uint64_t lost2 = 0;
    std::string why;
    const HapticVerdict v2 = decode_haptic_datagram(bytes.data(), bytes.size(), static_cast<const HapticKey*>(nullptr),
                                                    again, 0.0, p2, lost2, &why);
    if (v2 != v || !(again == state) || lost2 != lost) std::abort();
    if (v2 != HapticVerdict::kAccepted && v2 != HapticVerdict::kRestart && why.empty()) std::abort();
  }
  const bool v2_shaped = bytes.size() >= 6 && std::memcmp(bytes.data(), haptic_packet::kMagic, 4) == 0 &&
                         load_le<std::uint16_t>(bytes.data() + 4) == haptic_packet::kVersion2;
  if (v2_shaped && v != HapticVerdict::kNoKey) std::abort();
  if (v == HapticVerdict::kNewSession || v == HapticVerdict::kUnauthenticated || v == HapticVerdict::kBadMac ||
      v == HapticVerdict::kReplayed || v == HapticVerdict::kTruncated)
    std::abort();  // v2 rules, never without a key
  if (v != HapticVerdict::kAccepted && v != HapticVerdict::kRestart) {
    if (!(before == state)) std::abort();
    return;
  }
  if (!packet.sample.p_TB.allFinite() || !std::isfinite(packet.time_s) ||
      std::fabs(packet.sample.q_TB_TT.norm() - 1.0) > 1e-9 || packet.version != haptic_packet::kVersion)
    std::abort();
  if (before.have_packet) {
    if (v == HapticVerdict::kAccepted &&
        (packet.sequence <= before.sequence || lost != packet.sequence - before.sequence - 1))
      std::abort();
    if (v == HapticVerdict::kRestart &&
        (before.session_locked || packet.sequence > before.sequence || before.sequence - packet.sequence <= 1000))
      std::abort();
  } else if (v != HapticVerdict::kAccepted) {
    std::abort();
  }
  if (state.sequence != packet.sequence || !state.have_packet) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  HapticReceiverState state;  // fresh for every input
  hrcscan::fuzz::for_each_datagram(
      data, size, [&](std::uint8_t mode, std::vector<std::uint8_t>& bytes) { one(bytes, mode, state); });
  return 0;
}
