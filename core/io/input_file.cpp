#include "core/io/input_file.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <system_error>

#include "core/io/input_error.hpp"

namespace hrcscan {

std::string read_input_file(const std::filesystem::path& path, const char* what) {
  std::error_code ec;
  const std::filesystem::file_status st = std::filesystem::status(path, ec);
  const std::string where = path.string();
  if (ec || !std::filesystem::exists(st)) throw InputError(where, std::string("cannot open ") + what);
  if (std::filesystem::is_directory(st)) throw InputError(where, std::string("is a directory, expected a ") + what);
  if (!std::filesystem::is_regular_file(st))
    throw InputError(where, std::string("not a regular file, expected a ") + what);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(where, std::string("cannot open ") + what + ": " + std::strerror(errno));
  // Bounded: /proc/kcore is a "regular file" of 128 TiB.
  constexpr std::size_t kMaxBytes = std::size_t{1} << 30;
  std::string text;
  char chunk[65536];
  while (in.read(chunk, sizeof(chunk)) || in.gcount() > 0) {
    text.append(chunk, static_cast<std::size_t>(in.gcount()));
    if (text.size() > kMaxBytes) throw InputError(where, std::string(what) + " larger than 1 GiB");
  }
  if (in.bad()) throw InputError(where, std::string("cannot read ") + what);
  return text;
}

}  // namespace hrcscan
