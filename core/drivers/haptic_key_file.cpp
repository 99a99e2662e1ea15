#include "core/drivers/haptic_key_file.hpp"

#include <fcntl.h>
#include <openssl/rand.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "core/io/input_error.hpp"

namespace hrcscan::drivers {

namespace {

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

std::string octal_mode(mode_t mode) {
  char text[8];
  std::snprintf(text, sizeof(text), "%04o", static_cast<unsigned>(mode & 07777));
  return text;
}

}  // namespace

HapticKey parse_haptic_key(const std::string& text, const std::string& name) {
  std::string line = text;
  if (!line.empty() && line.back() == '\n') line.pop_back();
  if (!line.empty() && line.back() == '\r') line.pop_back();
  constexpr std::size_t kDigits = 2 * haptic_packet::kKeyBytes;
  for (std::size_t i = 0; i < line.size(); ++i) {
    if (hex_value(line[i]) < 0) {
      throw InputError(name, "malformed key: character " + std::to_string(i + 1) +
                                 " is not a hexadecimal digit (expected " + std::to_string(kDigits) +
                                 " hex digits on one line, as `hrcscan keygen` writes)");
    }
  }
  if (line.size() != kDigits) {
    throw InputError(name, "malformed key: " + std::to_string(line.size()) + " hex digits, expected " +
                               std::to_string(kDigits) + " (32 bytes) on one line, as `hrcscan keygen` writes");
  }
  HapticKey key{};
  for (std::size_t i = 0; i < key.size(); ++i) {
    key[i] = static_cast<std::uint8_t>(hex_value(line[2 * i]) * 16 + hex_value(line[2 * i + 1]));
  }
  return key;
}

std::string check_haptic_key_file_stat(const struct stat& st, uid_t euid, const std::string& name) {
  if (!S_ISREG(st.st_mode)) return "the haptic key file is not a regular file";
  if ((st.st_mode & (S_IRWXG | S_IRWXO)) != 0) {
    return "the haptic key file has mode " + octal_mode(st.st_mode) +
           ": group or others may access it; run `chmod 600 " + name + "`";
  }
  if (st.st_uid != euid) {
    return "the haptic key file is owned by uid " + std::to_string(st.st_uid) + ", not by uid " + std::to_string(euid) +
           " who runs hrcscan: another user could replace the key; use a key file of your own";
  }
  return "";
}

HapticKey load_haptic_key_file(const std::filesystem::path& path) {
  const std::string name = path.string();
  // O_NOFOLLOW: the file itself, not where a link points; O_NONBLOCK: a FIFO does not hang
  // the open (fstat then refuses it); every check is on the descriptor that is read.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NOFOLLOW | O_CLOEXEC | O_NONBLOCK | O_NOCTTY);
  if (fd < 0) {
    const int e = errno;
    if (e == ELOOP) {
      throw InputError(name, "the haptic key file is a symbolic link: refused (name the key file itself)");
    }
    throw InputError(name, std::string("cannot read the haptic key file: ") + std::strerror(e) +
                               " (create one with `hrcscan keygen --out " + name + "`)");
  }
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    throw InputError(name, std::string("cannot stat the haptic key file: ") + std::strerror(errno));
  }
  const std::string problem = check_haptic_key_file_stat(st, ::geteuid(), name);
  if (!problem.empty()) throw InputError(name, problem);
  std::string text;
  char buffer[256];
  for (;;) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw InputError(name, std::string("cannot read the haptic key file: ") + std::strerror(errno));
    if (n == 0) break;
    text.append(buffer, static_cast<std::size_t>(n));
    if (text.size() > 1024) throw InputError(name, "malformed key: the file is longer than one 64-digit line");
  }
  return parse_haptic_key(text, name);
}

std::string haptic_key_hex(const HapticKey& key) {
  static const char* const kDigits = "0123456789abcdef";
  std::string hex;
  hex.reserve(2 * key.size());
  for (const std::uint8_t b : key) {
    hex.push_back(kDigits[b >> 4]);
    hex.push_back(kDigits[b & 0xF]);
  }
  return hex;
}

HapticKey random_haptic_key() {
  HapticKey key{};
  if (RAND_bytes(key.data(), static_cast<int>(key.size())) != 1) {
    throw std::runtime_error("the OS random source failed (RAND_bytes)");
  }
  return key;
}

std::uint64_t random_haptic_session_id() {
  for (;;) {
    std::uint8_t b[8];
    if (RAND_bytes(b, sizeof(b)) != 1) throw std::runtime_error("the OS random source failed (RAND_bytes)");
    std::uint64_t id = 0;
    for (int i = 7; i >= 0; --i) id = (id << 8) | b[i];
    if (id != 0) return id;
  }
}

void write_haptic_key_file(const std::filesystem::path& path, const HapticKey& key, bool overwrite) {
  const std::string name = path.string();
  std::error_code ec;
  if (!overwrite && std::filesystem::symlink_status(path, ec).type() != std::filesystem::file_type::not_found) {
    throw InputError(name, "exists; refusing to overwrite a key (pass --force to replace it)");
  }
  const std::filesystem::path tmp = path.string() + ".tmp." + std::to_string(::getpid());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd < 0) throw std::runtime_error("cannot create " + tmp.string() + ": " + std::strerror(errno));
  const std::string text = haptic_key_hex(key) + "\n";
  bool ok = ::fchmod(fd, 0600) == 0;  // whatever the umask
  std::size_t done = 0;
  while (ok && done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    ok = n > 0;
    if (ok) done += static_cast<std::size_t>(n);
  }
  ok = ok && ::fsync(fd) == 0;
  const int saved = errno;
  ok = (::close(fd) == 0) && ok;
  if (!ok) {
    ::unlink(tmp.c_str());
    throw std::runtime_error("cannot write " + tmp.string() + ": " + std::strerror(saved));
  }
  if (overwrite) {
    if (::rename(tmp.c_str(), path.c_str()) != 0) {
      const int e = errno;
      ::unlink(tmp.c_str());
      throw std::runtime_error("cannot rename " + tmp.string() + " to " + name + ": " + std::strerror(e));
    }
  } else {
    // link(2) fails if `path` appeared meanwhile: never replaces a key without --force.
    const int linked = ::link(tmp.c_str(), path.c_str());
    const int e = errno;
    ::unlink(tmp.c_str());
    if (linked != 0) {
      if (e == EEXIST) throw InputError(name, "exists; refusing to overwrite a key (pass --force to replace it)");
      throw std::runtime_error("cannot create " + name + ": " + std::strerror(e));
    }
  }
  // The directory entry itself: fsync the directory.
  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

}  // namespace hrcscan::drivers
