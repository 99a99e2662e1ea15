#pragma once
// Write-then-rename: output appears whole or not at all.

#include <filesystem>
#include <fstream>
#include <string>

namespace hrcscan {

/// Opens `<path>.tmp.<host>.<pid>.<random>` for writing (unique across the nodes of a
/// cluster writing into one shared folder); `commit()` flushes, closes and fsyncs it,
/// each checked, and renames it onto `path`. If the object is destroyed without commit
/// (an error, an exception), the temporary file is removed and `path` is left untouched.
class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ofstream& stream() { return out_; }
  /// Flushes, closes, fsyncs and renames, then fsyncs the folder. Throws
  /// std::runtime_error naming the file on any failure (a full disk, a quota, NFS).
  void commit();

 private:
  std::filesystem::path path_;
  std::filesystem::path tmp_;  ///< see temporary_name()
  std::ofstream out_;
  bool committed_ = false;
};

/// `<path>.tmp.<host>.<pid>.<8 random hex digits>`.
std::filesystem::path temporary_name(const std::filesystem::path& path);

/// Writes `text` to `path` atomically.
void write_file_atomically(const std::filesystem::path& path, const std::string& text);

}  // namespace hrcscan
