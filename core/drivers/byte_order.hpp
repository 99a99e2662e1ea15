#pragma once
// Fixed-width integers and IEEE-754 doubles to and from byte buffers in a
// stated byte order. The Elite monitor and ATI RDT are big-endian (network
// order); the haptic packet is little-endian. No alignment is assumed.

#include <bit>
#include <cstdint>
#include <cstring>
#include <type_traits>

namespace hrcscan::drivers {

/// Reads an unsigned integer of N bytes, most significant byte first.
template <typename T>
T load_be(const std::uint8_t* p) noexcept {
  static_assert(std::is_unsigned_v<T>);
  T v = 0;
  for (std::size_t i = 0; i < sizeof(T); ++i) v = static_cast<T>((v << 8) | p[i]);
  return v;
}

/// Reads an unsigned integer of N bytes, least significant byte first.
template <typename T>
T load_le(const std::uint8_t* p) noexcept {
  static_assert(std::is_unsigned_v<T>);
  T v = 0;
  for (std::size_t i = sizeof(T); i-- > 0;) v = static_cast<T>((v << 8) | p[i]);
  return v;
}

template <typename T>
void store_be(std::uint8_t* p, T v) noexcept {
  static_assert(std::is_unsigned_v<T>);
  for (std::size_t i = sizeof(T); i-- > 0;) {
    p[i] = static_cast<std::uint8_t>(v & 0xFF);
    v = static_cast<T>(v >> 8);
  }
}

template <typename T>
void store_le(std::uint8_t* p, T v) noexcept {
  static_assert(std::is_unsigned_v<T>);
  for (std::size_t i = 0; i < sizeof(T); ++i) {
    p[i] = static_cast<std::uint8_t>(v & 0xFF);
    v = static_cast<T>(v >> 8);
  }
}

inline std::int32_t load_be_i32(const std::uint8_t* p) noexcept {
  return std::bit_cast<std::int32_t>(load_be<std::uint32_t>(p));
}
inline double load_be_f64(const std::uint8_t* p) noexcept { return std::bit_cast<double>(load_be<std::uint64_t>(p)); }
inline double load_le_f64(const std::uint8_t* p) noexcept { return std::bit_cast<double>(load_le<std::uint64_t>(p)); }
inline void store_be_i32(std::uint8_t* p, std::int32_t v) noexcept {
  store_be<std::uint32_t>(p, std::bit_cast<std::uint32_t>(v));
}
inline void store_be_f64(std::uint8_t* p, double v) noexcept {
  store_be<std::uint64_t>(p, std::bit_cast<std::uint64_t>(v));
}
inline void store_le_f64(std::uint8_t* p, double v) noexcept {
  store_le<std::uint64_t>(p, std::bit_cast<std::uint64_t>(v));
}

}  // namespace hrcscan::drivers
