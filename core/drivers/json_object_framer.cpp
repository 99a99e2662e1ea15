#include "core/drivers/json_object_framer.hpp"

namespace hrcscan::drivers {

namespace {
bool is_space(char c) { return c == ' ' || c == '\n' || c == '\r' || c == '\t'; }
}  // namespace

void JsonObjectFramer::append(const char* data, std::size_t size) {
  // Drop the consumed prefix once it is at least as long as the live bytes: each
  // live byte is then moved at most once per doubling, amortised O(1) per byte.
  if (head_ > 0 && head_ >= buffer_.size() - head_) {
    buffer_.erase(0, head_);
    scan_ -= head_;
    head_ = 0;
  }
  buffer_.append(data, size);
}

void JsonObjectFramer::clear() {
  buffer_.clear();
  head_ = scan_ = 0;
  in_object_ = in_string_ = escape_ = false;
  depth_ = 0;
  malformed_ = false;
  why_.clear();
}

JsonObjectFramer::Result JsonObjectFramer::next(std::string& object, std::string& why) {
  if (malformed_) {
    why = why_;
    return Result::kMalformed;
  }
  const std::size_t end = buffer_.size();
  if (!in_object_) {
    while (scan_ < end && is_space(buffer_[scan_])) {
      ++scan_;
      ++scanned_total_;
    }
    head_ = scan_;
    if (scan_ == end) {
      buffer_.clear();
      head_ = scan_ = 0;
      return Result::kIncomplete;
    }
    ++scanned_total_;
    if (buffer_[scan_] != '{') {
      malformed_ = true;
      why_ = "malformed JSON: expected '{', got '" + std::string(1, buffer_[scan_]) + "'";
      why = why_;
      return Result::kMalformed;
    }
    in_object_ = true;
    depth_ = 1;
    ++scan_;
  }
  // Scan at most up to the byte that would make the object longer than the limit.
  const std::size_t limit = head_ + max_ < end ? head_ + max_ : end;
  for (; scan_ < limit; ++scan_) {
    ++scanned_total_;
    const char c = buffer_[scan_];
    if (in_string_) {
      if (escape_) {
        escape_ = false;
      } else if (c == '\\') {
        escape_ = true;
      } else if (c == '"') {
        in_string_ = false;
      }
      continue;
    }
    if (c == '"') {
      in_string_ = true;
    } else if (c == '{' || c == '[') {
      ++depth_;
    } else if (c == '}' || c == ']') {
      if (--depth_ == 0) {
        ++scan_;
        object.assign(buffer_, head_, scan_ - head_);
        head_ = scan_;
        in_object_ = false;
        return Result::kObject;
      }
    }
  }
  if (scan_ - head_ >= max_ && scan_ < end) {
    malformed_ = true;
    why_ = "malformed JSON: object longer than " + std::to_string(max_) + " bytes";
    why = why_;
    return Result::kMalformed;
  }
  return Result::kIncomplete;
}

}  // namespace hrcscan::drivers
