// The authenticated haptic datagram (v2, core/drivers/HAPTIC_PACKET.md) through the
// receiver's whole policy, decode_haptic_datagram(), as a stream: one input is a
// sequence of datagrams, each [mode][length][length bytes] (the last may be short),
// decoded in order from a fresh receiver state — nothing is carried from one input to
// the next, so every crash reproduces from its input alone.
// Random bytes almost never pass the MAC, so `mode` steers: bit 0 re-signs the datagram
// under the harness's key (the fuzzer reaches the session and sequence rules), bit 1
// stamps time_s at the receiver's clock + ((mode >> 4) − 8) s (inside and outside the
// 5 s window), bits 2-3: 1 cuts the MAC, 2 adds a byte, 3 locks the session first (the
// control loop has read the device).
// Invariants: a rejected datagram leaves the state as it was, and asking for the reason
// changes no verdict (the receiver makes its texts later from the same bytes); an
// accepted one holds finite values, a unit quaternion, a sequence above the last one of
// its session; a session is adopted only unlocked, clutch released, time_s in the window.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "core/drivers/byte_order.hpp"
#include "core/drivers/haptic_mac.hpp"
#include "core/drivers/haptic_packet.hpp"
#include "tests/fuzz/fuzz_support.hpp"

namespace {

using namespace hrcscan::drivers;

constexpr double kNow = 1.7e9;  // the receiver's clock (Unix time, s)

const HapticMacKey& harness_key() {
  static const HapticMacKey key = [] {  // const: no state across inputs
    HapticKey k{};
    for (std::size_t i = 0; i < k.size(); ++i) k[i] = static_cast<std::uint8_t>(0x5a ^ i);
    return HapticMacKey(k);
  }();
  return key;
}

void one(std::vector<std::uint8_t>& bytes, std::uint8_t mode, HapticReceiverState& state) {
  const HapticMacKey& key = harness_key();
  if (mode & 2u) {
    if (bytes.size() < 32) bytes.resize(32, 0);
    store_le_f64(bytes.data() + 24, kNow + static_cast<double>(static_cast<int>(mode >> 4) - 8));
  }
  if (mode & 1u) {
    if (bytes.size() < haptic_packet::kV2Bytes) bytes.resize(haptic_packet::kV2Bytes, 0);
    if (!key.compute(bytes.data(), haptic_packet::kV2MacOffset, bytes.data() + haptic_packet::kV2MacOffset))
      std::abort();
  }
  switch ((mode >> 2) & 3u) {
    case 1:
      bytes.resize(haptic_packet::kV2Bytes - 1 - mode % 32);
      break;  // a cut MAC
    case 2:
      bytes.resize(haptic_packet::kV2Bytes + 1, 0);
      break;  // one byte too many
    case 3:
      state.session_locked = true;
      break;
    default:
      break;
  }
  const HapticReceiverState before = state;
  HapticPacket packet;
  std::uint64_t lost = 0;
  const HapticVerdict v = decode_haptic_datagram(bytes.data(), bytes.size(), &key, state, kNow, packet, lost);
  {  // The same datagram with its reason asked for: the same verdict (and a reason when dropped).
    HapticReceiverState again = before;
    HapticPacket p2;
    std::uint64_t lost2 = 0;
    std::string why;
    const HapticVerdict v2 = decode_haptic_datagram(bytes.data(), bytes.size(), &key, again, kNow, p2, lost2, &why);
    if (v2 != v || !(again == state) || lost2 != lost) std::abort();
  }
  const bool taken = v == HapticVerdict::kAccepted || v == HapticVerdict::kNewSession;
  if (v == HapticVerdict::kRestart) std::abort();  // a v1 rule, never with a key
  if (!taken) {
    if (!(before == state)) std::abort();
    return;
  }
  if (!packet.sample.p_TB.allFinite() || !std::isfinite(packet.time_s) ||
      std::fabs(packet.sample.q_TB_TT.norm() - 1.0) > 1e-9 || packet.version != haptic_packet::kVersion2)
    std::abort();
  const bool adopted = !before.have_packet || before.session_id != packet.session_id;
  if (adopted && (before.session_locked || packet.sample.button || (before.have_packet && before.clutch) ||
                  !(std::fabs(packet.time_s - kNow) <= haptic_packet::kSessionClockTolerance_s)))
    std::abort();
  if (!adopted && (packet.sequence <= before.sequence || lost != packet.sequence - before.sequence - 1)) std::abort();
  if (v == HapticVerdict::kNewSession && !before.have_packet) std::abort();
  if (state.sequence != packet.sequence || state.session_id != packet.session_id) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  HapticReceiverState state;  // fresh for every input
  hrcscan::fuzz::for_each_datagram(
      data, size, [&](std::uint8_t mode, std::vector<std::uint8_t>& bytes) { one(bytes, mode, state); });
  return 0;
}
