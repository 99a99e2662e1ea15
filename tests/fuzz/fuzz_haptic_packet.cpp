// The haptic UDP datagram (v1, core/drivers/HAPTIC_PACKET.md): anyone on the network can
// send one. A decoded packet must hold finite values and a unit quaternion.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "core/drivers/haptic_packet.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hrcscan::drivers;
  HapticPacket packet;
  std::string error;
  if (decode_haptic_packet(data, size, packet, error)) {
    if (!packet.sample.p_TB.allFinite() || !std::isfinite(packet.time_s) ||
        std::fabs(packet.sample.q_TB_TT.norm() - 1.0) > 1e-9 ||
        packet.sample.button != ((packet.buttons & haptic_packet::kClutchBit) != 0)) {
      std::abort();
    }
    // Round trip: what was decoded encodes to a packet that decodes to the same sample.
    std::uint8_t out[haptic_packet::kBytes];
    encode_haptic_packet(packet, out);
    HapticPacket again;
    if (!decode_haptic_packet(out, sizeof(out), again, error) || again.sequence != packet.sequence ||
        again.buttons != packet.buttons || !(again.sample.p_TB == packet.sample.p_TB)) {
      std::abort();
    }
  } else if (error.empty()) {
    std::abort();
  }
  return 0;
}
