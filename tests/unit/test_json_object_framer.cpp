// The JSON framer of the Elite command port: linear (each byte scanned once however
// the stream is chunked), bounded (an object over the limit is malformed as soon as
// the limit is passed, finished or not), and the same objects whatever the chunking.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/drivers/json_object_framer.hpp"

namespace hrcscan {
namespace {

using drivers::JsonObjectFramer;
using Result = JsonObjectFramer::Result;

// One object of about `bytes` bytes with strings, escapes and nesting.
std::string big_object(std::size_t bytes) {
  std::string s = "{\"a\":[";
  while (s.size() + 40 < bytes) s += "{\"k\":\"x\\\"}{]\",\"v\":[1,2,{\"w\":3}]},";
  s += "0]}";
  return s;
}

// Feeds `text` in chunks of `chunk` bytes, calling next() after every chunk like the RPC client.
std::vector<std::string> feed(JsonObjectFramer& framer, const std::string& text, std::size_t chunk) {
  std::vector<std::string> objects;
  std::string object, why;
  for (std::size_t at = 0; at < text.size(); at += chunk) {
    framer.append(text.data() + at, std::min(chunk, text.size() - at));
    Result r;
    while ((r = framer.next(object, why)) == Result::kObject) objects.push_back(object);
    EXPECT_EQ(r, Result::kIncomplete) << why;
  }
  return objects;
}

TEST(JsonObjectFramer, ScansEachByteOnceWhenABigObjectComesInSmallChunks) {
  // The framer that rescanned its buffer on every read examined ~n²/(2·chunk) bytes
  // here (~8e9 for 1 MiB in 64-byte chunks); a linear one examines n.
  const std::string text = big_object(1 << 20) + "\n";
  JsonObjectFramer framer(2 << 20);
  const std::vector<std::string> objects = feed(framer, text, 64);
  ASSERT_EQ(objects.size(), 1u);
  EXPECT_EQ(objects[0], text.substr(0, text.size() - 1));
  EXPECT_EQ(framer.bytes_scanned(), text.size());
  EXPECT_EQ(framer.buffered(), 0u);
}

TEST(JsonObjectFramer, ScansEachByteOnceForManySmallObjectsInOneChunk) {
  // Many objects arriving at once: consuming one must not move (or rescan) the rest.
  std::string text;
  for (int i = 0; i < 20000; ++i) text += "{\"id\":" + std::to_string(i) + ",\"result\":\"[1,2]\"}\n";
  JsonObjectFramer framer;
  const std::vector<std::string> objects = feed(framer, text, text.size());
  ASSERT_EQ(objects.size(), 20000u);
  EXPECT_EQ(objects[19999], "{\"id\":19999,\"result\":\"[1,2]\"}");
  EXPECT_EQ(framer.bytes_scanned(), text.size());
}

TEST(JsonObjectFramer, GivesTheSameObjectsWhateverTheChunking) {
  const std::string text =
      "  {\"a\":\"}{\\\"\\\\\"}\n{\"b\":[1,{\"c\":2}]}{\"d\":\"\\\\\"}\r\n\t{\"e\":{}}\n" + big_object(3000);
  JsonObjectFramer whole;
  const std::vector<std::string> expected = feed(whole, text, text.size());
  ASSERT_EQ(expected.size(), 5u);
  EXPECT_EQ(expected[0], "{\"a\":\"}{\\\"\\\\\"}");
  EXPECT_EQ(expected[2], "{\"d\":\"\\\\\"}");
  for (std::size_t chunk : {1u, 2u, 3u, 7u, 64u, 1000u}) {
    JsonObjectFramer framer;
    EXPECT_EQ(feed(framer, text, chunk), expected) << "chunk " << chunk;
    EXPECT_EQ(framer.bytes_scanned(), text.size()) << "chunk " << chunk;
  }
}

TEST(JsonObjectFramer, AcceptsAnObjectOfExactlyTheLimitAndRejectsOneByteMore) {
  const std::string at_limit = "{\"k\":\"" + std::string(100 - 8, 'x') + "\"}";
  ASSERT_EQ(at_limit.size(), 100u);
  std::string object, why;
  JsonObjectFramer ok(100);
  ok.append(at_limit.data(), at_limit.size());
  ASSERT_EQ(ok.next(object, why), Result::kObject);
  EXPECT_EQ(object, at_limit);

  const std::string over = "{\"k\":\"" + std::string(100 - 7, 'x') + "\"}";
  JsonObjectFramer framer(100);
  framer.append(over.data(), over.size());
  ASSERT_EQ(framer.next(object, why), Result::kMalformed);
  EXPECT_NE(why.find("longer than 100 bytes"), std::string::npos) << why;
}

TEST(JsonObjectFramer, RejectsAnUnfinishedObjectAsSoonAsItPassesTheLimit) {
  // A peer that never closes its brace: the buffer stops growing at the limit.
  JsonObjectFramer framer(1000);
  std::string object, why;
  framer.append("{\"k\":\"", 6);
  const std::string chunk(100, 'x');
  int appended = 0;
  Result r = Result::kIncomplete;
  while (r == Result::kIncomplete && appended < 100) {
    framer.append(chunk.data(), chunk.size());
    ++appended;
    r = framer.next(object, why);
  }
  ASSERT_EQ(r, Result::kMalformed);
  EXPECT_EQ(appended, 10);  // 6 + 10·100 bytes: the first read past 1000 bytes
  EXPECT_NE(why.find("longer than 1000 bytes"), std::string::npos) << why;
  EXPECT_LE(framer.bytes_scanned(), 1000u);
  // Malformed stays until clear(); after it the framer starts afresh.
  EXPECT_EQ(framer.next(object, why), Result::kMalformed);
  framer.clear();
  framer.append("{}", 2);
  ASSERT_EQ(framer.next(object, why), Result::kObject);
  EXPECT_EQ(object, "{}");
}

TEST(JsonObjectFramer, DropsLeadingWhitespaceAndRejectsAStrayCharacter) {
  JsonObjectFramer framer(16);
  std::string object, why;
  const std::string spaces(1000, ' ');  // whitespace between objects is not an object: no limit
  framer.append(spaces.data(), spaces.size());
  EXPECT_EQ(framer.next(object, why), Result::kIncomplete);
  EXPECT_EQ(framer.buffered(), 0u);
  framer.append("\n x{}", 5);
  ASSERT_EQ(framer.next(object, why), Result::kMalformed);
  EXPECT_NE(why.find("expected '{', got 'x'"), std::string::npos) << why;
}

}  // namespace
}  // namespace hrcscan
