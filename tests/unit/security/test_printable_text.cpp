// Issue 23, item 7, labels `unit` and `security`: text from a network peer reaches an error
// message with its control characters escaped — one line, no terminal escape sequence.

#include <gtest/gtest.h>

#include "core/drivers/netft_config_page.hpp"
#include "core/io/printable_text.hpp"

namespace hrcscan {
namespace {

bool printable_line(const std::string& s) {
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (c < 0x20 || c >= 0x7f) return false;
  }
  return true;
}

TEST(PrintableExcerpt, EscapesControlsAndNonAsciiAndCuts) {
  EXPECT_EQ(printable_excerpt("plain text", 40), "plain text");
  EXPECT_EQ(printable_excerpt("a\nb\r\tc\\", 40), "a\\nb\\r\\tc\\\\");
  EXPECT_EQ(printable_excerpt("\x1b[2J\x07", 40), "\\x1b[2J\\x07");
  EXPECT_EQ(printable_excerpt(std::string("\x9b"
                                          "31m\x7f",
                                          5),
                              40),
            "\\x9b31m\\x7f");  // C1 CSI, DEL
  EXPECT_EQ(printable_excerpt(std::string("a\0b", 3), 40), "a\\x00b");
  EXPECT_EQ(printable_excerpt("0123456789", 4), "0123...");
  EXPECT_EQ(printable_excerpt("", 4), "");
  // The bound is on the output: escapes count at their printed size.
  EXPECT_EQ(printable_excerpt("\x1f\x1f\x1f", 9), "\\x1f\\x1f...");
  EXPECT_EQ(printable_excerpt(std::string(300, '\x1f'), 200).size(), 200u + 3u);
}

// scripts/fuzz (netft_config_page) found it: an 80-byte status line of control characters
// escaped to 320 bytes made a 332-byte error line (corpus regress-escaped-status-line).
TEST(PrintableExcerpt, AStatusLineOfControlCharactersStaysAShortLine) {
  drivers::NetFtConfiguration c;
  std::string error;
  const std::string reply = "HTTP/1.0 404" + std::string(120, '\x1f') + "Not Found\r\n\r\n";
  EXPECT_EQ(drivers::parse_netft_config_reply(reply, c, error), drivers::ConfigPageResult::kMalformed);
  EXPECT_LE(error.size(), 200u) << error;
  EXPECT_TRUE(printable_line(error)) << error;
}

TEST(PrintableExcerpt, TheNetFtConfigPageErrorsCarryNoControlCharacter) {
  drivers::NetFtConfiguration c;
  std::string error;
  // A reply that is not HTTP, with a terminal escape and a line break in its first bytes.
  EXPECT_EQ(drivers::parse_netft_config_reply("\x1b]0;owned\x07\nHTTP/1.1 200 OK\r\n\r\n", c, error),
            drivers::ConfigPageResult::kMalformed);
  EXPECT_TRUE(printable_line(error)) << error;
  EXPECT_NE(error.find("\\x1b]0;owned\\x07\\n"), std::string::npos) << error;
  // A status line with an escape in its reason.
  error.clear();
  EXPECT_EQ(drivers::parse_netft_config_reply("HTTP/1.1 403 \x1b[31mno\x1b[0m\r\n\r\n", c, error),
            drivers::ConfigPageResult::kMalformed);
  EXPECT_TRUE(printable_line(error)) << error;
  EXPECT_NE(error.find("403 \\x1b[31mno"), std::string::npos) << error;
  // A number element holding an escape.
  error.clear();
  EXPECT_FALSE(drivers::parse_netft_configuration("<cfgcpf>1\x1b[8m</cfgcpf><cfgcpt>1</cfgcpt>", c, error));
  EXPECT_TRUE(printable_line(error)) << error;
  EXPECT_NE(error.find("\\x1b[8m"), std::string::npos) << error;
}

}  // namespace
}  // namespace hrcscan
