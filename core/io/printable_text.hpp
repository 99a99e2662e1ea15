#pragma once
// Text that came from outside (a network peer's reply, a header) made safe for one line of
// an error message on a terminal: control characters (C0, DEL) and bytes >= 0x80 (C1
// controls such as CSI, and anything not ASCII) are escaped as \n, \r, \t, \\ or \xNN,
// so a peer cannot split the line, move the cursor, recolour or retitle the terminal.

#include <cstddef>
#include <string>
#include <string_view>

namespace hrcscan {

/// `text` escaped as above, at most `max_bytes` bytes of output (escapes count at their printed
/// size, so an error line stays short whatever the peer sent); "..." is appended when cut.
std::string printable_excerpt(std::string_view text, std::size_t max_bytes);

}  // namespace hrcscan
