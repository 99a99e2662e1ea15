#include "core/drivers/elite_monitor_reassembler.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>

#include "core/drivers/byte_order.hpp"

namespace hrcscan::drivers {

EliteMonitorReassembler::EliteMonitorReassembler(std::size_t min_frame, std::size_t max_frame) : min_frame_(min_frame) {
  if (min_frame < kHeaderBytes || max_frame < min_frame)
    throw std::invalid_argument("EliteMonitorReassembler: expected 4 <= min_frame <= max_frame, got " +
                                std::to_string(min_frame) + " and " + std::to_string(max_frame));
  buffer_.assign(max_frame, 0);
}

void EliteMonitorReassembler::reset() noexcept {
  have_ = 0;
  need_ = kHeaderBytes;
  expected_ = 0;
  complete_ = false;
  error_ = Error::kNone;
  bad_size_ = 0;
}

std::span<std::uint8_t> EliteMonitorReassembler::space() noexcept {
  if (error_ != Error::kNone) return {};
  if (complete_) {  // the next frame starts
    complete_ = false;
    have_ = 0;
    need_ = kHeaderBytes;
  }
  return {buffer_.data() + have_, need_ - have_};
}

EliteMonitorReassembler::Status EliteMonitorReassembler::take_header() noexcept {
  const std::uint32_t size = load_be<std::uint32_t>(buffer_.data());
  // As the stream reader has always checked: a change first (it names the desynchronisation),
  // then the range.
  if (expected_ != 0 && size != expected_) {
    error_ = Error::kSizeChanged;
  } else if (size < min_frame_ || size > buffer_.size()) {
    error_ = Error::kSizeOutOfRange;
  } else {
    need_ = size;
    return Status::kNeedMore;
  }
  bad_size_ = size;
  return Status::kFailed;
}

EliteMonitorReassembler::Status EliteMonitorReassembler::commit(std::size_t n) noexcept {
  if (error_ != Error::kNone) return Status::kFailed;
  if (complete_) return Status::kFrame;  // nothing was asked for since the frame (space() not called)
  have_ += std::min(n, need_ - have_);
  if (have_ == kHeaderBytes && need_ == kHeaderBytes && take_header() == Status::kFailed) return Status::kFailed;
  if (have_ < need_) return Status::kNeedMore;
  if (expected_ == 0) expected_ = need_;
  complete_ = true;
  return Status::kFrame;
}

EliteMonitorReassembler::Status EliteMonitorReassembler::feed(const std::uint8_t* data, std::size_t size,
                                                              std::size_t& used) noexcept {
  used = 0;
  for (;;) {
    const std::span<std::uint8_t> room = space();
    if (room.empty()) return Status::kFailed;
    const std::size_t n = std::min(room.size(), size - used);
    if (n > 0) std::memcpy(room.data(), data + used, n);
    used += n;
    const Status s = commit(n);
    // Stop at a frame, a failure, or when the input is spent; a completed header goes on.
    if (s != Status::kNeedMore || used == size) return s;
  }
}

std::string EliteMonitorReassembler::error_message() const {
  switch (error_) {
    case Error::kNone:
      return "";
    case Error::kSizeChanged:
      return "truncated monitor frame: stream desynchronised (frame size field " + std::to_string(bad_size_) +
             ", the connection's frames are " + std::to_string(expected_) + " bytes)";
    case Error::kSizeOutOfRange:
      return "monitor frame size " + std::to_string(bad_size_) + " outside [" + std::to_string(min_frame_) + ", " +
             std::to_string(buffer_.size()) + "]";
  }
  return "";
}

const char* monitor_reassembly_error_name(EliteMonitorReassembler::Error error) {
  switch (error) {
    case EliteMonitorReassembler::Error::kNone:
      return "none";
    case EliteMonitorReassembler::Error::kSizeOutOfRange:
      return "size out of range";
    case EliteMonitorReassembler::Error::kSizeChanged:
      return "size changed";
  }
  return "unknown";
}

}  // namespace hrcscan::drivers
