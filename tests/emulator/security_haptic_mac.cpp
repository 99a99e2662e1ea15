// Issue 23, item 2, labels `emulator` and `security`: the haptic MAC fails closed and is
// the HMAC-SHA256 of RFC 2104 (OpenSSL's one-shot HMAC() as the reference).
// (That it allocates nothing per datagram: security_no_alloc_test.cpp, its own binary.)

#include <gtest/gtest.h>
#include <openssl/evp.h>
#include <openssl/hmac.h>

#include <random>

#include "core/drivers/haptic_mac.hpp"
#include "tests/emulator/haptic_auth_support.hpp"

namespace hrcscan::emulator {
namespace {

using namespace testing;
using drivers::HapticMacKey;
using drivers::HapticVerdict;

TEST(HapticMac, EqualsOpenSslHmacOnRandomKeysAndMessages) {
  std::mt19937_64 rng(23);
  for (int trial = 0; trial < 200; ++trial) {
    drivers::HapticKey key{};
    for (auto& b : key) b = static_cast<std::uint8_t>(rng());
    std::vector<std::uint8_t> message(static_cast<std::size_t>(rng() % 300));
    for (auto& b : message) b = static_cast<std::uint8_t>(rng());
    std::uint8_t expected[32], got[32];
    unsigned int n = 0;
    ASSERT_NE(HMAC(EVP_sha256(), key.data(), 32, message.data(), message.size(), expected, &n), nullptr);
    const HapticMacKey keyed(key);
    ASSERT_TRUE(keyed.compute(message.data(), message.size(), got));
    EXPECT_EQ(to_hex(got, 32), to_hex(expected, 32)) << "trial " << trial << ", " << message.size() << " bytes";
    EXPECT_TRUE(keyed.verify(message.data(), message.size(), expected));
    expected[trial % 32] ^= 1;
    EXPECT_FALSE(keyed.verify(message.data(), message.size(), expected));
  }
  // The documented vector, through a copy of a keyed context (contexts are values).
  const HapticMacKey original(vector_key());
  const HapticMacKey copy = original;
  std::uint8_t packet[128];
  drivers::encode_haptic_packet_v2(vector_packet(), copy, packet);
  EXPECT_EQ(to_hex(packet + 96, 32), "5ccdd130ac94eeceb41fcfe06d14c503d8fd113949b056d2087c62d9623d4389");
}

TEST(HapticMac, AMacThatCannotBeComputedFailsClosed) {
  const HapticMacKey unkeyed;  // what a failed keying leaves: nothing verifies
  EXPECT_FALSE(unkeyed.keyed());
  std::uint8_t packet[128];
  drivers::encode_haptic_packet_v2(vector_packet(), vector_key(), packet);
  std::uint8_t mac[32];
  EXPECT_FALSE(unkeyed.compute(packet, 96, mac));
  EXPECT_EQ(to_hex(mac, 32), std::string(64, '0'));
  EXPECT_FALSE(unkeyed.verify(packet, 96, packet + 96));  // not even the genuine MAC
  const std::uint8_t zeros[32] = {};
  EXPECT_FALSE(unkeyed.verify(packet, 96, zeros));  // the old fail-open: a zero MAC passed
  // Through the receiver's rules: a zero-MAC packet is a bad MAC, for a working and a failed key.
  std::memset(packet + 96, 0, 32);
  const HapticMacKey keyed(vector_key());
  for (const HapticMacKey* key : {&unkeyed, &keyed}) {
    drivers::HapticReceiverState s;
    drivers::HapticPacket p;
    std::uint64_t lost = 0;
    EXPECT_EQ(drivers::decode_haptic_datagram(packet, 128, key, s, 1.5, p, lost), HapticVerdict::kBadMac);
    EXPECT_FALSE(s.have_packet);
  }
  // And nullptr data with a size is refused, not read.
  EXPECT_FALSE(keyed.compute(nullptr, 96, mac));
}

}  // namespace
}  // namespace hrcscan::emulator
