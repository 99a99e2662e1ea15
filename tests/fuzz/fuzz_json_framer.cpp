// The JSON framer of the Elite command port, against a plain reference: the
// stream (input bytes 2..) fed in chunks whose sizes come from input byte 0, with
// the object limit from byte 1, must give exactly the objects and the verdict of
// the whole stream scanned at once, examine each byte at most once, and hold no
// more than the limit plus one chunk.
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "core/drivers/json_object_framer.hpp"

namespace {

using hrcscan::drivers::JsonObjectFramer;

struct Framing {
  std::vector<std::string> objects;
  bool malformed = false;
};

// The reference: the whole text at once, every object rescanned from its start.
Framing reference(const std::string& text, std::size_t max) {
  Framing f;
  std::size_t i = 0;
  for (;;) {
    while (i < text.size() && (text[i] == ' ' || text[i] == '\n' || text[i] == '\r' || text[i] == '\t')) ++i;
    if (i == text.size()) return f;
    if (text[i] != '{') {
      f.malformed = true;
      return f;
    }
    std::size_t depth = 0, j = i;
    bool in_string = false, escape = false, closed = false;
    for (; j < text.size(); ++j) {
      const char c = text[j];
      if (in_string) {
        if (escape)
          escape = false;
        else if (c == '\\')
          escape = true;
        else if (c == '"')
          in_string = false;
        continue;
      }
      if (c == '"')
        in_string = true;
      else if (c == '{' || c == '[')
        ++depth;
      else if ((c == '}' || c == ']') && --depth == 0) {
        closed = true;
        break;
      }
    }
    const std::size_t length = closed ? j + 1 - i : text.size() - i;
    if (length > max) {
      f.malformed = true;
      return f;
    }
    if (!closed) return f;
    f.objects.push_back(text.substr(i, length));
    i = j + 1;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 2) return 0;
  const unsigned pattern = data[0];
  const std::size_t max = 1 + data[1] % 64 + (data[1] >= 192 ? 4096 : 0);
  const std::string text(reinterpret_cast<const char*>(data + 2), size - 2);
  const Framing expected = reference(text, max);

  JsonObjectFramer framer(max);
  Framing got;
  std::string object, why;
  std::size_t at = 0, appended = 0, largest_chunk = 1;
  for (unsigned k = 0; at < text.size() && !got.malformed; ++k) {
    const std::size_t chunk = 1 + ((pattern >> (k % 8)) * 7 + k) % 13;
    const std::size_t n = chunk < text.size() - at ? chunk : text.size() - at;
    largest_chunk = n > largest_chunk ? n : largest_chunk;
    framer.append(text.data() + at, n);
    at += n;
    appended += n;
    for (;;) {
      const JsonObjectFramer::Result r = framer.next(object, why);
      if (r == JsonObjectFramer::Result::kObject) {
        if (object.size() > max || object.front() != '{') std::abort();
        got.objects.push_back(object);
        continue;
      }
      if (r == JsonObjectFramer::Result::kMalformed) {
        if (why.empty()) std::abort();
        got.malformed = true;
      }
      break;
    }
    if (framer.bytes_scanned() > appended) std::abort();
    if (!got.malformed && framer.buffered() > max + largest_chunk) std::abort();
  }
  if (got.objects != expected.objects || got.malformed != expected.malformed) std::abort();
  return 0;
}
