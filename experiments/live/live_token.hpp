#pragma once
// The token a non-loopback live view requires (`--live-token FILE`): read from a
// file, compared in constant time, taken from `?token=` or `Authorization: Bearer`.

#include <filesystem>
#include <string>
#include <string_view>

namespace hrcscan::live {

/// The file's first line without surrounding white space. Throws InputError naming
/// the file if it cannot be read, is empty, shorter than 16 characters or holds a
/// character outside [A-Za-z0-9._~-] (the token travels in a URL unescaped).
std::string read_token_file(const std::filesystem::path& path);

/// Equal, in time that depends only on the lengths (not on where they differ).
bool token_equal(std::string_view expected, std::string_view given);

/// The token of an `Authorization: Bearer TOKEN` header value ("" if not a bearer header).
std::string_view bearer_token(std::string_view authorization);

}  // namespace hrcscan::live
