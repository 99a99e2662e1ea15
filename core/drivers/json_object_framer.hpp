#pragma once
// Cuts a TCP byte stream into JSON objects. The Elite controller sends one
// JSON object per reply, newline-terminated; this framer also accepts objects
// without the newline (brace matching outside strings), and says "malformed"
// as soon as the stream cannot be JSON objects (a stray character between
// objects, an object larger than the limit). Bracket kinds are not matched
// ('{' may close with ']'): the caller's JSON parser rejects that.
//
// Linear: the scanner's state (depth, inside a string, after a backslash)
// survives between calls, so every byte is examined once however the stream is
// chunked; consumed bytes are dropped only once they outnumber the live ones
// (amortised O(1) per byte). Bounded: an object, finished or not, longer than
// `max_object_bytes` is malformed as soon as that many bytes have been scanned,
// so the buffer never holds more than the limit plus what one append() brought.

#include <cstddef>
#include <string>

namespace hrcscan::drivers {

class JsonObjectFramer {
 public:
  enum class Result { kObject, kIncomplete, kMalformed };

  /// \param[in] max_object_bytes  an object (or unfinished object) longer than this (bytes, '{' to '}') is malformed
  explicit JsonObjectFramer(std::size_t max_object_bytes = 1 << 20) : max_(max_object_bytes) {}

  void append(const char* data, std::size_t size);
  /// Takes the next complete object's text into `object` (kObject); kIncomplete
  /// if more bytes are needed; kMalformed (with `why`) if the stream is broken.
  /// kMalformed stays until clear(). Only brace structure is checked here; the
  /// caller parses the text.
  Result next(std::string& object, std::string& why);
  /// Drops everything buffered and resets the scanner (after kMalformed, or a reconnect).
  void clear();
  /// Bytes received and not yet returned in an object (or skipped as whitespace).
  std::size_t buffered() const { return buffer_.size() - head_; }
  /// Bytes the scanner has examined since construction (a test hook: linear framing
  /// examines each byte once, so this never exceeds the bytes appended).
  std::size_t bytes_scanned() const { return scanned_total_; }

 private:
  std::string buffer_;
  std::size_t head_ = 0;  ///< first byte not yet consumed (the current object's '{' while inside one)
  std::size_t scan_ = 0;  ///< first byte not yet examined (>= head_)
  bool in_object_ = false;
  bool in_string_ = false;
  bool escape_ = false;
  std::size_t depth_ = 0;
  bool malformed_ = false;
  std::string why_;
  std::size_t max_;
  std::size_t scanned_total_ = 0;
};

}  // namespace hrcscan::drivers
