#pragma once
// Shared pieces of the haptic authentication tests: the documented test-vector
// key and packet (HAPTIC_PACKET.md), key files in a test directory, raw datagrams.

#include <sys/socket.h>
#include <sys/stat.h>

#include <filesystem>
#include <string>

#include "core/drivers/haptic_key_file.hpp"
#include "core/drivers/haptic_packet.hpp"
#include "core/drivers/posix_socket.hpp"
#include "core/io/input_error.hpp"

namespace hrcscan::emulator::testing {

/// HAPTIC_PACKET.md's test-vector key: the bytes 0, 1, ..., 31.
inline drivers::HapticKey vector_key() {
  drivers::HapticKey k{};
  for (std::size_t i = 0; i < k.size(); ++i) k[i] = static_cast<std::uint8_t>(i);
  return k;
}

/// HAPTIC_PACKET.md's test-vector packet.
inline drivers::HapticPacket vector_packet() {
  drivers::HapticPacket p;
  p.version = 2;
  p.session_id = 0x0123456789abcdefull;
  p.sequence = 42;
  p.time_s = 1.5;
  p.sample.p_TB = Vec3(0.125, -0.25, 0.5);
  p.sample.q_TB_TT = Quat(0.5, 0.5, 0.5, 0.5);
  p.sample.button = true;
  p.buttons = 1;
  return p;
}

inline std::string to_hex(const std::uint8_t* data, std::size_t size) {
  static const char* const kDigits = "0123456789abcdef";
  std::string s;
  for (std::size_t i = 0; i < size; ++i) {
    s.push_back(kDigits[data[i] >> 4]);
    s.push_back(kDigits[data[i] & 0xF]);
  }
  return s;
}

/// Writes `key` as a key file (mode 0600) at `path`.
inline void write_key(const std::filesystem::path& path, const drivers::HapticKey& key) {
  drivers::write_haptic_key_file(path, key, true);
}

/// What load_haptic_key_file says about `path` ("" if it loads).
inline std::string key_file_error(const std::filesystem::path& path) {
  try {
    drivers::load_haptic_key_file(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

/// Sends raw bytes to 127.0.0.1:port from a fresh socket.
inline void send_raw(std::uint16_t port, const std::uint8_t* data, std::size_t size) {
  drivers::Socket s(::socket(AF_INET, SOCK_DGRAM, 0));
  const sockaddr_in to = drivers::ipv4_endpoint("127.0.0.1", port);
  ::sendto(s.fd(), data, size, 0, reinterpret_cast<const sockaddr*>(&to), sizeof(to));
}

/// A v2 datagram of `sample` (clutch from sample.button) under `key`, stamped `time_s`
/// (the sender's Unix time; by default this machine's clock now, as HapticUdpSender does).
inline std::array<std::uint8_t, drivers::haptic_packet::kV2Bytes> signed_packet(
    const drivers::HapticKey& key, std::uint64_t session, std::uint64_t sequence, const HapticSample& sample,
    double time_s = drivers::haptic_unix_time_s()) {
  drivers::HapticPacket p;
  p.version = 2;
  p.session_id = session;
  p.sequence = sequence;
  p.time_s = time_s;
  p.sample = sample;
  std::array<std::uint8_t, drivers::haptic_packet::kV2Bytes> b{};
  drivers::encode_haptic_packet_v2(p, key, b.data());
  return b;
}

}  // namespace hrcscan::emulator::testing
