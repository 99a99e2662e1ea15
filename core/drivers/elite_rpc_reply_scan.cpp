#include "core/drivers/elite_rpc_reply_scan.hpp"

#include <charconv>

namespace hrcscan::drivers {
namespace {

struct Cursor {
  std::string_view s;
  std::size_t i = 0;
  void ws() {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t' || s[i] == '\n' || s[i] == '\r')) ++i;
  }
  bool eat(char c) {
    ws();
    if (i < s.size() && s[i] == c) {
      ++i;
      return true;
    }
    return false;
  }
  /// A string without escapes or control characters; its content.
  bool string(std::string_view& out) {
    ws();
    if (i >= s.size() || s[i] != '"') return false;
    const std::size_t begin = ++i;
    while (i < s.size() && s[i] != '"') {
      if (s[i] == '\\' || static_cast<unsigned char>(s[i]) < 0x20) return false;
      ++i;
    }
    if (i >= s.size()) return false;
    out = s.substr(begin, i - begin);
    ++i;
    return true;
  }
};

bool is_digit(char c) { return c >= '0' && c <= '9'; }

/// The span of a JSON number at the start of `s` (0 if none), by JSON's grammar.
std::size_t number_span(std::string_view s) {
  std::size_t i = 0;
  if (i < s.size() && s[i] == '-') ++i;
  if (i >= s.size() || !is_digit(s[i])) return 0;
  if (s[i] == '0') {
    ++i;
  } else {
    while (i < s.size() && is_digit(s[i])) ++i;
  }
  if (i < s.size() && s[i] == '.') {
    ++i;
    if (i >= s.size() || !is_digit(s[i])) return 0;
    while (i < s.size() && is_digit(s[i])) ++i;
  }
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
    if (i >= s.size() || !is_digit(s[i])) return 0;
    while (i < s.size() && is_digit(s[i])) ++i;
  }
  return i;
}

/// `text` is exactly true, false or a JSON number: sets `result` (an integer as an integer).
bool scalar(std::string_view text, nlohmann::json& result) {
  if (text == "true" || text == "false") {
    result = text == "true";
    return true;
  }
  const std::size_t n = number_span(text);
  if (n == 0 || n != text.size()) return false;
  if (text.find_first_of(".eE") == std::string_view::npos) {
    long v = 0;
    const auto [p, ec] = std::from_chars(text.data(), text.data() + n, v);
    if (ec != std::errc() || p != text.data() + n) return false;  // out of range: the full parser
    result = v;
    return true;
  }
  double v = 0.0;
  const auto [p, ec] = std::from_chars(text.data(), text.data() + n, v);
  if (ec != std::errc() || p != text.data() + n) return false;
  result = v;
  return true;
}

}  // namespace

bool scan_simple_rpc_reply(std::string_view text, RpcReply& reply) noexcept {
  Cursor c{text};
  if (!c.eat('{')) return false;
  bool have_id = false, have_result = false, have_version = false;
  long id = -1;
  nlohmann::json result;  // a null json: no allocation
  for (;;) {
    std::string_view key;
    if (!c.string(key) || !c.eat(':')) return false;
    c.ws();
    if (key == "id") {
      if (have_id) return false;
      const std::string_view rest = text.substr(c.i);
      const std::size_t n = number_span(rest);
      if (n == 0 || rest.substr(0, n).find_first_of(".eE") != std::string_view::npos) return false;
      const auto [p, ec] = std::from_chars(rest.data(), rest.data() + n, id);
      if (ec != std::errc() || p != rest.data() + n) return false;
      c.i += n;
      have_id = true;
    } else if (key == "jsonrpc") {
      std::string_view v;
      if (have_version || !c.string(v)) return false;
      have_version = true;
    } else if (key == "result") {
      if (have_result) return false;
      std::string_view v;
      if (c.i < text.size() && text[c.i] == '"') {
        if (!c.string(v)) return false;  // a string result holds JSON text: only a scalar one here
      } else {
        const std::size_t begin = c.i;
        while (c.i < text.size() && text[c.i] != ',' && text[c.i] != '}' && text[c.i] != ' ' && text[c.i] != '\t' &&
               text[c.i] != '\n' && text[c.i] != '\r')
          ++c.i;
        v = text.substr(begin, c.i - begin);
      }
      if (!scalar(v, result)) return false;
      have_result = true;
    } else {
      return false;
    }
    if (c.eat(',')) continue;
    if (c.eat('}')) break;
    return false;
  }
  c.ws();
  if (c.i != text.size() || !have_id || !have_result) return false;
  reply.id = id;
  reply.ok = true;
  reply.result = std::move(result);
  reply.error.clear();
  return true;
}

}  // namespace hrcscan::drivers
