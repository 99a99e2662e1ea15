#pragma once
// The haptic packet's shared key on disk (HAPTIC_PACKET.md, "The key file"):
// one line of 64 hexadecimal digits (32 bytes), an optional final newline,
// mode 0600 (no group or other access), owned by the user who runs hrcscan.
// Written by `hrcscan keygen`.

#include <sys/stat.h>
#include <sys/types.h>

#include <cstdint>
#include <filesystem>
#include <string>

#include "core/drivers/haptic_packet.hpp"

namespace hrcscan::drivers {

/// Reads and checks a key file. Throws InputError naming the file and the problem:
/// missing or unreadable, a symbolic link, not a regular file, readable or writable by
/// group or others, owned by another user than the effective one, not exactly 64 hex
/// digits on one line. The checks are made on the open descriptor (fstat) that is read:
/// no swap between check and read.
HapticKey load_haptic_key_file(const std::filesystem::path& path);

/// What load_haptic_key_file refuses in the file's status ("" if nothing): not a regular
/// file, group or other access, an owner other than `euid`. `name` is the file's, for the advice.
std::string check_haptic_key_file_stat(const struct stat& st, uid_t euid, const std::string& name);

/// Parses the file's text (what load_haptic_key_file checks after the mode). Throws InputError naming `name`.
HapticKey parse_haptic_key(const std::string& text, const std::string& name);

/// 64 lowercase hex digits.
std::string haptic_key_hex(const HapticKey& key);

/// 32 bytes from the OS's random source (OpenSSL RAND_bytes). Throws std::runtime_error if it fails.
HapticKey random_haptic_key();

/// A random, non-zero 64-bit session id (RAND_bytes). Throws std::runtime_error if it fails.
std::uint64_t random_haptic_session_id();

/// Writes `key` to `path` atomically with mode 0600: a temporary file in the same
/// directory, fsync, then a rename (`overwrite`) or a link that fails if `path`
/// exists. Throws InputError if `path` exists and !overwrite; std::runtime_error on I/O.
void write_haptic_key_file(const std::filesystem::path& path, const HapticKey& key, bool overwrite);

}  // namespace hrcscan::drivers
