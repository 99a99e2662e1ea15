#pragma once
// Reassembles the size-prefixed frames of the Elite monitor port (8056) from a TCP byte
// stream (elite_monitor_frame.hpp: the first field, a big-endian uint32, is the frame's
// total size). Bytes go in as the network delivers them — any split, several frames at
// once — and whole frames come out, one at a time. A size field outside
// [min_frame, max_frame], or one that differs from the connection's first frame (a
// truncated frame desynchronises the stream: what follows reads as a size), is an error
// named by Error and latched until reset().
//
// Bounded: the one buffer (max_frame bytes) is allocated in the constructor; feeding,
// committing and taking frames allocate nothing (error_message() does, on the failure path).
// Not thread-safe: one reader.

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/drivers/elite_monitor_frame.hpp"

namespace hrcscan::drivers {

class EliteMonitorReassembler {
 public:
  enum class Status {
    kNeedMore,  ///< every byte given was taken; the frame is not complete yet
    kFrame,     ///< a whole frame is ready: frame(), frame_size()
    kFailed,    ///< a bad size field (error()); nothing more is taken until reset()
  };
  enum class Error {
    kNone,
    kSizeOutOfRange,  ///< the size field is outside [min_frame, max_frame]
    kSizeChanged,     ///< the size field differs from the connection's first frame's
  };
  /// The size field's own bytes: the smallest min_frame.
  static constexpr std::size_t kHeaderBytes = 4;

  /// \param[in] min_frame, max_frame  accepted frame sizes (bytes, the size field included;
  ///            kHeaderBytes <= min_frame <= max_frame). Throws std::invalid_argument otherwise.
  explicit EliteMonitorReassembler(std::size_t min_frame = elite_monitor::kMinimumFrameSize,
                                   std::size_t max_frame = elite_monitor::kMaximumFrameSize);

  /// Where the next bytes of the stream go: exactly the bytes the current size field or
  /// frame still lacks, so a read into it never takes a byte of the next frame (empty once
  /// failed). Starts the next frame after kFrame (the frame taken is then gone).
  std::span<std::uint8_t> space() noexcept;
  /// `n` bytes (n <= space().size()) were written at space().data().
  Status commit(std::size_t n) noexcept;
  /// Copies from `data` up to the end of the current frame; `used` tells how many of the
  /// `size` bytes were taken (on kFrame the rest belongs to the next frames: feed it again).
  Status feed(const std::uint8_t* data, std::size_t size, std::size_t& used) noexcept;

  /// The last complete frame (after kFrame, until the next space() or feed()).
  const std::uint8_t* frame() const noexcept { return buffer_.data(); }
  std::size_t frame_size() const noexcept { return complete_ ? need_ : 0; }

  /// Bytes of the current frame received, its size field included (0 between frames).
  std::size_t received() const noexcept { return complete_ ? 0 : have_; }
  /// The current frame's size once its size field is in, else kHeaderBytes.
  std::size_t needed() const noexcept { return complete_ ? kHeaderBytes : need_; }
  /// The size of every frame of this connection: the first frame's (0 before it completed).
  std::size_t connection_frame_size() const noexcept { return expected_; }
  std::size_t max_frame() const noexcept { return buffer_.size(); }

  Error error() const noexcept { return error_; }
  /// The size field that failed (bytes; 0 without an error).
  std::uint32_t bad_size() const noexcept { return bad_size_; }
  /// One line naming the error and its figures ("" without an error).
  std::string error_message() const;

  /// A new connection: no frame size yet, nothing buffered, no error.
  void reset() noexcept;

 private:
  Status take_header() noexcept;

  std::vector<std::uint8_t> buffer_;  ///< max_frame bytes, allocated once
  std::size_t min_frame_;
  std::size_t have_ = 0;             ///< bytes of the current frame received
  std::size_t need_ = kHeaderBytes;  ///< bytes of the current frame expected
  std::size_t expected_ = 0;         ///< the connection's frame size (0: none yet)
  bool complete_ = false;            ///< buffer_ holds a whole frame not yet replaced
  Error error_ = Error::kNone;
  std::uint32_t bad_size_ = 0;
};

/// The name of an error ("none", "size out of range", "size changed").
const char* monitor_reassembly_error_name(EliteMonitorReassembler::Error error);

}  // namespace hrcscan::drivers
