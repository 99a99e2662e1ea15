// The monitor port's frame reassembly (EliteMonitorReassembler) against a plain reference:
// the stream (input bytes 2..) fed in reads whose sizes come from input byte 0 — through
// feed() or through space()/commit() as the stream reader's recv() does, chosen per read —
// must give exactly the frames, the error and the unfinished frame of the whole stream cut
// at once, never offer room past the current frame, and never hold more than max_frame.
// Input byte 1 picks the limits: the monitor's own (366..65536), or small ones (4..72
// bytes) so that short inputs carry many frames. Each input starts from a new reassembler.
#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "core/drivers/byte_order.hpp"
#include "core/drivers/elite_monitor_frame.hpp"
#include "core/drivers/elite_monitor_reassembler.hpp"

namespace {

using hrcscan::drivers::EliteMonitorReassembler;
using Bytes = std::vector<std::uint8_t>;

struct Reassembly {
  std::vector<Bytes> frames;
  EliteMonitorReassembler::Error error = EliteMonitorReassembler::Error::kNone;
  std::size_t partial = 0;  ///< bytes of the unfinished frame at the end
};

// The reference: the whole stream at once, frame after frame by its size field.
Reassembly reference(const std::uint8_t* s, std::size_t n, std::size_t min_frame, std::size_t max_frame) {
  Reassembly r;
  std::size_t at = 0, expected = 0;
  while (at < n) {
    if (n - at < 4) {
      r.partial = n - at;
      return r;
    }
    const std::size_t size = hrcscan::drivers::load_be<std::uint32_t>(s + at);
    if (expected != 0 && size != expected) {
      r.error = EliteMonitorReassembler::Error::kSizeChanged;
      return r;
    }
    if (size < min_frame || size > max_frame) {
      r.error = EliteMonitorReassembler::Error::kSizeOutOfRange;
      return r;
    }
    if (n - at < size) {
      r.partial = n - at;
      return r;
    }
    r.frames.emplace_back(s + at, s + at + size);
    expected = size;
    at += size;
  }
  return r;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace m = hrcscan::drivers::elite_monitor;
  if (size < 2) return 0;
  const unsigned pattern = data[0];
  const bool real_limits = (data[1] & 0x80) != 0;
  const std::size_t min_frame = real_limits ? m::kMinimumFrameSize : 4 + (data[1] & 0x07);
  const std::size_t max_frame = real_limits ? m::kMaximumFrameSize : min_frame + 4 * ((data[1] >> 3) & 0x0f);
  const std::uint8_t* stream = data + 2;
  const std::size_t n = size - 2;
  const Reassembly expected = reference(stream, n, min_frame, max_frame);

  EliteMonitorReassembler r(min_frame, max_frame);
  Reassembly got;
  std::size_t at = 0;
  bool failed = false;
  for (unsigned k = 0; at < n && !failed; ++k) {
    // Read sizes 1..(real limits: up to 1 500 bytes, a TCP segment; small: up to 13).
    const unsigned shape = ((pattern >> (k % 8)) * 7 + k) % 13;
    const std::size_t chunk = real_limits ? 1 + shape * 113 : 1 + shape;
    const std::size_t end = at + std::min(chunk, n - at);
    const bool by_commit = ((pattern >> ((k + 3) % 8)) & 1) != 0;
    while (at < end && !failed) {
      EliteMonitorReassembler::Status s;
      if (by_commit) {
        const std::span<std::uint8_t> room = r.space();
        if (room.empty() || room.size() > r.max_frame()) std::abort();
        // The room is exactly what the current frame lacks.
        if (r.received() + room.size() != r.needed()) std::abort();
        const std::size_t take = std::min(room.size(), end - at);
        std::memcpy(room.data(), stream + at, take);
        at += take;
        s = r.commit(take);
      } else {
        std::size_t used = 0;
        s = r.feed(stream + at, end - at, used);
        if (used > end - at) std::abort();
        at += used;
      }
      if (s == EliteMonitorReassembler::Status::kFrame) {
        if (r.frame_size() < min_frame || r.frame_size() > max_frame) std::abort();
        got.frames.emplace_back(r.frame(), r.frame() + r.frame_size());
      } else if (s == EliteMonitorReassembler::Status::kFailed) {
        failed = true;
      }
      if (r.received() > r.max_frame()) std::abort();
    }
  }
  got.error = r.error();
  got.partial = failed ? 0 : r.received();
  if (failed != (got.error != EliteMonitorReassembler::Error::kNone)) std::abort();
  if (failed && (r.error_message().empty() || !r.space().empty())) std::abort();
  if (got.frames != expected.frames || got.error != expected.error) std::abort();
  if (!failed && got.partial != expected.partial) std::abort();
  // Whole frames parse or are refused with a reason, never crash.
  if (real_limits) {
    hrcscan::drivers::EliteMonitorFrame frame;
    std::string why;
    for (const Bytes& f : got.frames)
      if (!hrcscan::drivers::parse_elite_monitor_frame(f.data(), f.size(), frame, why) && why.empty()) std::abort();
  }
  return 0;
}
