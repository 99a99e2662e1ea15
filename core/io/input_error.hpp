#pragma once
// The one exception type of every parser and loader: it names the file, the
// line or key, and what was expected. The CLI prints what() as one line on
// stderr and exits with code 2 — so control characters of a quoted value (a
// newline in a CSV cell, an escape sequence in a network message) are escaped
// here, never printed raw.

#include <cstdio>
#include <stdexcept>
#include <string>

namespace hrcscan {

/// `text` with every control character (< 0x20, 0x7f) written as \n, \r, \t or \xHH.
inline std::string escape_control_characters(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (u >= 0x20 && u != 0x7f) {
      out += c;
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\t') {
      out += "\\t";
    } else {
      char hex[5];
      std::snprintf(hex, sizeof hex, "\\x%02x", u);
      out += hex;
    }
  }
  return out;
}

class InputError : public std::runtime_error {
 public:
  /// \param[in] where  "file", "file:line" or "file: key a.b.c"
  /// \param[in] what   what was wrong and what was expected
  InputError(const std::string& where, const std::string& what)
      : std::runtime_error(escape_control_characters(where.empty() ? what : where + ": " + what)) {}
};

}  // namespace hrcscan
