#include "core/io/printable_text.hpp"

#include <algorithm>

namespace hrcscan {

std::string printable_excerpt(std::string_view text, std::size_t max_bytes) {
  static const char* const kHex = "0123456789abcdef";
  std::string out;
  out.reserve(std::min(text.size(), max_bytes) + 8);
  std::size_t used = 0;  // bytes of `text` taken
  for (; used < text.size(); ++used) {
    const auto c = static_cast<unsigned char>(text[used]);
    char piece[4];
    std::size_t n = 0;
    switch (c) {
      case '\n':
        piece[0] = '\\';
        piece[1] = 'n';
        n = 2;
        break;
      case '\r':
        piece[0] = '\\';
        piece[1] = 'r';
        n = 2;
        break;
      case '\t':
        piece[0] = '\\';
        piece[1] = 't';
        n = 2;
        break;
      case '\\':
        piece[0] = '\\';
        piece[1] = '\\';
        n = 2;
        break;
      default:
        if (c < 0x20 || c >= 0x7f) {
          piece[0] = '\\';
          piece[1] = 'x';
          piece[2] = kHex[c >> 4];
          piece[3] = kHex[c & 0xf];
          n = 4;
        } else {
          piece[0] = static_cast<char>(c);
          n = 1;
        }
    }
    // The bound is on what is printed: an escape takes up to four bytes of it.
    if (out.size() + n > max_bytes) break;
    out.append(piece, n);
  }
  if (used < text.size()) out += "...";
  return out;
}

}  // namespace hrcscan
