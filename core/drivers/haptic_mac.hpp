#pragma once
// HMAC-SHA256 (RFC 2104) under the haptic key, keyed once: the receiver verifies
// every datagram with it, so it must not allocate, lock or fail open. The key's
// inner and outer pad blocks are absorbed into two SHA-256 states at construction;
// a MAC then copies those states (plain structs) and hashes the message: no
// allocation, no lock, nothing shared between calls. Any failure of the hash
// reports false, and the receiver drops the datagram (kBadMac): a failed MAC never
// compares equal to anything.

#include <cstddef>
#include <cstdint>
#include <memory>

#include "core/drivers/haptic_packet.hpp"

namespace hrcscan::drivers {

class HapticMacKey {
 public:
  /// Unkeyed: compute() and verify() fail (report false) until a key is given.
  HapticMacKey() noexcept;
  /// Keys it (the 32 key bytes are the HMAC key). Allocates once, here.
  explicit HapticMacKey(const HapticKey& key);
  ~HapticMacKey();
  HapticMacKey(const HapticMacKey& other);
  HapticMacKey& operator=(const HapticMacKey& other);

  bool keyed() const noexcept { return state_ != nullptr; }

  /// The MAC of `size` bytes into `mac`. False (and `mac` zeroed) if unkeyed or the hash
  /// failed. No allocation, no lock; may run on any number of threads at once.
  [[nodiscard]] bool compute(const std::uint8_t* data, std::size_t size,
                             std::uint8_t mac[haptic_packet::kMacBytes]) const noexcept;
  /// True only when the MAC of `size` bytes could be computed and equals `mac`
  /// (compared in constant time).
  [[nodiscard]] bool verify(const std::uint8_t* data, std::size_t size,
                            const std::uint8_t mac[haptic_packet::kMacBytes]) const noexcept;

 private:
  struct State;  ///< the two SHA-256 states after the pad blocks
  std::unique_ptr<State> state_;
};

}  // namespace hrcscan::drivers
