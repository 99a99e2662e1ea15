// The monitor port's frame reassembly (core/drivers/elite_monitor_reassembler.hpp, issue 23
// item 7): frames split at every byte boundary, several in one read, and each bad size field
// (zero, below the minimum, above the maximum, changed mid-stream) named and latched.

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "core/drivers/byte_order.hpp"
#include "core/drivers/elite_monitor_frame.hpp"
#include "core/drivers/elite_monitor_reassembler.hpp"

namespace hrcscan::drivers {
namespace {

using Status = EliteMonitorReassembler::Status;
using Error = EliteMonitorReassembler::Error;
using Bytes = std::vector<std::uint8_t>;

void put_be32(Bytes& b, std::size_t at, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) b[at + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(v >> (24 - 8 * i));
}

// A frame of `size` bytes whose size field says `size_field`; the timestamp and a byte
// pattern tell frames apart. Every double is then finite, so a whole frame parses.
Bytes frame_bytes(std::size_t size, std::uint64_t timestamp_ms, std::uint32_t size_field) {
  Bytes b(size, 0);
  if (size >= 4) put_be32(b, 0, size_field);
  for (int i = 0; i < 8 && 4 + i < static_cast<int>(size); ++i)
    b[4 + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(timestamp_ms >> (56 - 8 * i));
  if (size > 12) b[12] = static_cast<std::uint8_t>(timestamp_ms & 0xff);
  return b;
}
Bytes frame_bytes(std::size_t size, std::uint64_t timestamp_ms) {
  return frame_bytes(size, timestamp_ms, static_cast<std::uint32_t>(size));
}

Bytes concat(std::initializer_list<Bytes> parts) {
  Bytes all;
  for (const Bytes& p : parts) all.insert(all.end(), p.begin(), p.end());
  return all;
}

struct Outcome {
  std::vector<Bytes> frames;
  Status last = Status::kNeedMore;
};

// Feeds `stream` in the reads that `cuts` (ascending offsets) make, collecting each frame.
Outcome feed_in_reads(EliteMonitorReassembler& r, const Bytes& stream, const std::vector<std::size_t>& cuts) {
  Outcome out;
  std::size_t begin = 0;
  std::vector<std::size_t> ends = cuts;
  ends.push_back(stream.size());
  for (const std::size_t end : ends) {
    std::size_t at = begin;
    while (at < end) {
      std::size_t used = 0;
      out.last = r.feed(stream.data() + at, end - at, used);
      at += used;
      if (out.last == Status::kFrame) out.frames.emplace_back(r.frame(), r.frame() + r.frame_size());
      if (out.last == Status::kFailed) return out;
    }
    begin = end;
  }
  return out;
}

TEST(EliteMonitorReassembler, SplitsAtEveryByteBoundaryOfTwoFrames) {
  const Bytes a = frame_bytes(elite_monitor::kKnownFrameSize, 1000);
  const Bytes b = frame_bytes(elite_monitor::kKnownFrameSize, 1008);
  const Bytes stream = concat({a, b});
  for (std::size_t cut = 0; cut <= stream.size(); ++cut) {
    EliteMonitorReassembler r;
    const Outcome o = feed_in_reads(r, stream, {cut});
    ASSERT_EQ(o.frames.size(), 2u) << "cut at " << cut;
    EXPECT_EQ(o.frames[0], a) << "cut at " << cut;
    EXPECT_EQ(o.frames[1], b) << "cut at " << cut;
    EXPECT_EQ(r.received(), 0u);
    EXPECT_EQ(r.connection_frame_size(), elite_monitor::kKnownFrameSize);
  }
}

TEST(EliteMonitorReassembler, OneByteAtATimeThroughSpaceAndCommit) {
  const Bytes a = frame_bytes(elite_monitor::kMinimumFrameSize, 7);
  const Bytes b = frame_bytes(elite_monitor::kMinimumFrameSize, 8);
  const Bytes stream = concat({a, b});
  EliteMonitorReassembler r;
  std::vector<Bytes> frames;
  for (std::size_t i = 0; i < stream.size(); ++i) {
    const std::span<std::uint8_t> room = r.space();
    // Never more room than the current size field or frame lacks.
    const std::size_t frame_at = i % a.size();
    ASSERT_EQ(room.size(), frame_at < 4 ? 4 - frame_at : a.size() - frame_at) << "byte " << i;
    room[0] = stream[i];
    const Status s = r.commit(1);
    if (frame_at + 1 == a.size()) {
      ASSERT_EQ(s, Status::kFrame) << "byte " << i;
      frames.emplace_back(r.frame(), r.frame() + r.frame_size());
    } else {
      ASSERT_EQ(s, Status::kNeedMore) << "byte " << i;
      EXPECT_EQ(r.received(), frame_at + 1);
      EXPECT_EQ(r.needed(), frame_at + 1 < 4 ? 4u : a.size());
    }
  }
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[0], a);
  EXPECT_EQ(frames[1], b);
}

TEST(EliteMonitorReassembler, TwoFramesAndAPartOfAThirdInOneRead) {
  const Bytes a = frame_bytes(elite_monitor::kKnownFrameSize, 1);
  const Bytes b = frame_bytes(elite_monitor::kKnownFrameSize, 2);
  const Bytes c = frame_bytes(elite_monitor::kKnownFrameSize, 3);
  const Bytes stream = concat({a, b, Bytes(c.begin(), c.begin() + 100)});
  EliteMonitorReassembler r;
  std::size_t used = 0;
  ASSERT_EQ(r.feed(stream.data(), stream.size(), used), Status::kFrame);
  EXPECT_EQ(used, a.size());  // stops at the frame's end: the rest is the next frame's
  EXPECT_EQ(Bytes(r.frame(), r.frame() + r.frame_size()), a);
  std::size_t at = used;
  ASSERT_EQ(r.feed(stream.data() + at, stream.size() - at, used), Status::kFrame);
  EXPECT_EQ(Bytes(r.frame(), r.frame() + r.frame_size()), b);
  at += used;
  ASSERT_EQ(r.feed(stream.data() + at, stream.size() - at, used), Status::kNeedMore);
  EXPECT_EQ(used, 100u);
  EXPECT_EQ(r.received(), 100u);
  EXPECT_EQ(r.needed(), c.size());
  // The frames parse as the stream reader parses them.
  EliteMonitorFrame parsed;
  std::string error;
  ASSERT_TRUE(parse_elite_monitor_frame(b.data(), b.size(), parsed, error)) << error;
  EXPECT_EQ(parsed.timestamp_ms, 2u);
}

TEST(EliteMonitorReassembler, ZeroSizeFieldIsOutOfRange) {
  EliteMonitorReassembler r;
  const Bytes zero = {0, 0, 0, 0, 1, 2, 3};
  std::size_t used = 0;
  EXPECT_EQ(r.feed(zero.data(), zero.size(), used), Status::kFailed);
  EXPECT_EQ(used, 4u);  // only the size field was taken
  EXPECT_EQ(r.error(), Error::kSizeOutOfRange);
  EXPECT_EQ(r.bad_size(), 0u);
  EXPECT_EQ(r.error_message(), "monitor frame size 0 outside [366, 65536]");
  EXPECT_STREQ(monitor_reassembly_error_name(r.error()), "size out of range");
}

TEST(EliteMonitorReassembler, SizesJustOutsideTheRangeFailAndJustInsidePass) {
  struct Case {
    std::uint32_t size;
    bool ok;
  };
  for (const Case c :
       {Case{365, false}, Case{366, true}, Case{65536, true}, Case{65537, false}, Case{0xffffffffu, false}}) {
    EliteMonitorReassembler r;
    const std::size_t body = c.ok ? c.size : 16;
    const Bytes f = frame_bytes(body, 5, c.size);
    const Outcome o = feed_in_reads(r, f, {});
    if (c.ok) {
      ASSERT_EQ(o.frames.size(), 1u) << c.size;
      EXPECT_EQ(o.frames[0].size(), c.size);
    } else {
      EXPECT_EQ(o.last, Status::kFailed) << c.size;
      EXPECT_EQ(r.error(), Error::kSizeOutOfRange) << c.size;
      EXPECT_EQ(r.bad_size(), c.size);
      EXPECT_NE(r.error_message().find("monitor frame size " + std::to_string(c.size) + " outside"), std::string::npos)
          << r.error_message();
    }
  }
}

TEST(EliteMonitorReassembler, ASizeThatChangesMidStreamIsADesynchronisationAndLatches) {
  // A truncated first frame: its successor's bytes read as the rest of it, then garbage as a size.
  const Bytes a = frame_bytes(elite_monitor::kKnownFrameSize, 1);
  const Bytes longer = frame_bytes(700, 2);
  EliteMonitorReassembler r;
  const Outcome o = feed_in_reads(r, concat({a, longer, a}), {});
  ASSERT_EQ(o.frames.size(), 1u);
  EXPECT_EQ(o.last, Status::kFailed);
  EXPECT_EQ(r.error(), Error::kSizeChanged);
  EXPECT_EQ(r.bad_size(), 700u);
  EXPECT_EQ(r.error_message(),
            "truncated monitor frame: stream desynchronised (frame size field 700, the connection's frames are 607 "
            "bytes)");
  // Latched: nothing more is taken, not even a good frame.
  std::size_t used = 99;
  EXPECT_EQ(r.feed(a.data(), a.size(), used), Status::kFailed);
  EXPECT_EQ(used, 0u);
  EXPECT_TRUE(r.space().empty());
  EXPECT_EQ(r.commit(10), Status::kFailed);
  // A new connection may have another frame size.
  r.reset();
  EXPECT_EQ(r.error(), Error::kNone);
  const Outcome again = feed_in_reads(r, concat({longer, longer}), {300});
  EXPECT_EQ(again.frames.size(), 2u);
  EXPECT_EQ(r.connection_frame_size(), 700u);
}

TEST(EliteMonitorReassembler, SmallLimitsForShortFramesAndConstructorChecks) {
  EliteMonitorReassembler r(4, 8);
  const Bytes stream = {0, 0, 0, 6, 0xaa, 0xbb, 0, 0, 0, 6, 0xcc, 0xdd, 0, 0, 0, 6};
  const Outcome o = feed_in_reads(r, stream, {1, 5, 9});
  ASSERT_EQ(o.frames.size(), 2u);
  EXPECT_EQ(o.frames[1], (Bytes{0, 0, 0, 6, 0xcc, 0xdd}));
  EXPECT_EQ(r.received(), 4u);
  EXPECT_EQ(r.needed(), 6u);
  EXPECT_EQ(r.max_frame(), 8u);
  EXPECT_THROW(EliteMonitorReassembler(3, 8), std::invalid_argument);
  EXPECT_THROW(EliteMonitorReassembler(9, 8), std::invalid_argument);
}

}  // namespace
}  // namespace hrcscan::drivers
