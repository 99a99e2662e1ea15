#include "experiments/live/live_token.hpp"

#include <fstream>

#include "core/io/input_error.hpp"

namespace hrcscan::live {
namespace {

bool url_safe(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '.' || c == '_' ||
         c == '~' || c == '-';
}

std::string_view trim(std::string_view s) {
  const auto ws = " \t\r\n";
  const auto b = s.find_first_not_of(ws);
  if (b == std::string_view::npos) return {};
  return s.substr(b, s.find_last_not_of(ws) - b + 1);
}

}  // namespace

std::string read_token_file(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path.string(), "--live-token: no such token file");
  std::ifstream in(path);
  if (!in.is_open()) throw InputError(path.string(), "--live-token: cannot read the token file");
  std::string line;
  std::getline(in, line);
  const std::string_view token = trim(line);
  if (token.empty()) throw InputError(path.string(), "--live-token: the token file is empty");
  if (token.size() < 16) throw InputError(path.string(), "--live-token: the token is shorter than 16 characters");
  for (char c : token)
    if (!url_safe(c)) throw InputError(path.string(), "--live-token: the token may hold only A-Z a-z 0-9 . _ ~ -");
  return std::string(token);
}

bool token_equal(std::string_view expected, std::string_view given) {
  // Every byte of the longer string is visited whatever the contents; a length
  // difference fails without an early exit.
  const std::size_t n = expected.size() > given.size() ? expected.size() : given.size();
  unsigned diff = static_cast<unsigned>(expected.size() ^ given.size());
  for (std::size_t i = 0; i < n; ++i) {
    const unsigned char a = i < expected.size() ? static_cast<unsigned char>(expected[i]) : 0;
    const unsigned char b = i < given.size() ? static_cast<unsigned char>(given[i]) : 0;
    diff |= static_cast<unsigned>(a ^ b);
  }
  return diff == 0 && !expected.empty();
}

std::string_view bearer_token(std::string_view authorization) {
  constexpr std::string_view kScheme = "Bearer ";
  if (authorization.size() <= kScheme.size()) return {};
  for (std::size_t i = 0; i < kScheme.size(); ++i) {
    char c = authorization[i];
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
    char k = kScheme[i];
    if (k >= 'A' && k <= 'Z') k = static_cast<char>(k - 'A' + 'a');
    if (c != k) return {};
  }
  return trim(authorization.substr(kScheme.size()));
}

}  // namespace hrcscan::live
