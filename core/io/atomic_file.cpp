#include "core/io/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <random>
#include <stdexcept>

namespace hrcscan {
namespace {

std::runtime_error io_error(const std::filesystem::path& p, const char* what, int err) {
  return std::runtime_error(p.string() + ": " + what + " failed (" + std::strerror(err) + ")");
}

/// fsync of `path` opened read-only (a file or a folder); the error number, 0 if it worked.
int fsync_path(const std::filesystem::path& path, int flags) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | flags);
  if (fd < 0) return errno;
  int err = ::fsync(fd) == 0 ? 0 : errno;
  if (::close(fd) != 0 && err == 0) err = errno;
  return err;
}

}  // namespace

std::filesystem::path temporary_name(const std::filesystem::path& path) {
  char host[256] = "host";
  if (::gethostname(host, sizeof host - 1) != 0) std::snprintf(host, sizeof host, "host");
  host[sizeof host - 1] = '\0';
  for (char* c = host; *c != '\0'; ++c)
    if (*c == '/') *c = '_';
  static thread_local std::mt19937_64 random{std::random_device{}()};
  char tail[64];
  std::snprintf(tail, sizeof tail, ".%ld.%08llx", static_cast<long>(::getpid()),
                static_cast<unsigned long long>(random() & 0xffffffffull));
  std::filesystem::path tmp = path;
  tmp += std::string(".tmp.") + host + tail;
  return tmp;
}

AtomicFile::AtomicFile(std::filesystem::path path) : path_(std::move(path)) {
  tmp_ = temporary_name(path_);
  if (path_.has_parent_path()) std::filesystem::create_directories(path_.parent_path());
  out_.open(tmp_, std::ios::out | std::ios::trunc | std::ios::binary);
  if (!out_) throw std::runtime_error(tmp_.string() + ": cannot open for writing");
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    out_.close();
    std::error_code ec;
    std::filesystem::remove(tmp_, ec);
  }
}

void AtomicFile::commit() {
  out_.flush();
  if (!out_) throw std::runtime_error(tmp_.string() + ": write failed");
  out_.close();  // the last buffered bytes go out here: a full disk shows now
  if (out_.fail()) throw std::runtime_error(tmp_.string() + ": close failed");
  if (const int err = fsync_path(tmp_, 0); err != 0) throw io_error(tmp_, "fsync", err);
  std::filesystem::rename(tmp_, path_);
  committed_ = true;
  // The rename itself survives a crash once the folder is synced (EINVAL: a file system
  // that cannot sync a folder, nothing to do).
  const std::filesystem::path dir = path_.has_parent_path() ? path_.parent_path() : std::filesystem::path(".");
  if (const int err = fsync_path(dir, O_DIRECTORY); err != 0 && err != EINVAL) throw io_error(dir, "fsync", err);
}

void write_file_atomically(const std::filesystem::path& path, const std::string& text) {
  AtomicFile file(path);
  file.stream() << text;
  file.commit();
}

}  // namespace hrcscan
