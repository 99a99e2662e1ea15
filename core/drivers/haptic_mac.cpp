#include "core/drivers/haptic_mac.hpp"

// OpenSSL 3 marks the SHA256_* functions deprecated in favour of EVP, whose contexts
// are allocated and whose copies (what a keyed HMAC re-used per message needs) allocate
// again on every call. The SHA256_CTX here is a plain struct: copied, never allocated.
#define OPENSSL_SUPPRESS_DEPRECATED
#include <openssl/crypto.h>
#include <openssl/sha.h>

#include <cstring>
#include <stdexcept>

namespace hrcscan::drivers {

namespace {
constexpr std::size_t kBlock = 64;  // SHA-256's block size
static_assert(SHA256_DIGEST_LENGTH == haptic_packet::kMacBytes, "HMAC-SHA256 gives 32 bytes");
static_assert(haptic_packet::kKeyBytes <= kBlock, "the key fits one block: used as is, zero-padded");
}  // namespace

struct HapticMacKey::State {
  SHA256_CTX inner;  ///< after (key ^ ipad)
  SHA256_CTX outer;  ///< after (key ^ opad)
};

HapticMacKey::HapticMacKey() noexcept = default;
HapticMacKey::~HapticMacKey() {
  if (state_) OPENSSL_cleanse(state_.get(), sizeof(State));
}

HapticMacKey::HapticMacKey(const HapticKey& key) : state_(std::make_unique<State>()) {
  std::uint8_t ipad[kBlock], opad[kBlock];
  for (std::size_t i = 0; i < kBlock; ++i) {
    const std::uint8_t k = i < key.size() ? key[i] : 0;
    ipad[i] = static_cast<std::uint8_t>(k ^ 0x36);
    opad[i] = static_cast<std::uint8_t>(k ^ 0x5c);
  }
  const bool ok = SHA256_Init(&state_->inner) == 1 && SHA256_Update(&state_->inner, ipad, kBlock) == 1 &&
                  SHA256_Init(&state_->outer) == 1 && SHA256_Update(&state_->outer, opad, kBlock) == 1;
  OPENSSL_cleanse(ipad, sizeof ipad);
  OPENSSL_cleanse(opad, sizeof opad);
  if (!ok) {
    state_.reset();
    throw std::runtime_error("HMAC-SHA256: SHA-256 failed to initialise");
  }
}

HapticMacKey::HapticMacKey(const HapticMacKey& other)
    : state_(other.state_ ? std::make_unique<State>(*other.state_) : nullptr) {}

HapticMacKey& HapticMacKey::operator=(const HapticMacKey& other) {
  if (this != &other) state_ = other.state_ ? std::make_unique<State>(*other.state_) : nullptr;
  return *this;
}

bool HapticMacKey::compute(const std::uint8_t* data, std::size_t size,
                           std::uint8_t mac[haptic_packet::kMacBytes]) const noexcept {
  std::memset(mac, 0, haptic_packet::kMacBytes);
  if (!state_ || (data == nullptr && size > 0)) return false;
  SHA256_CTX ctx = state_->inner;
  std::uint8_t inner[SHA256_DIGEST_LENGTH];
  bool ok = SHA256_Update(&ctx, data, size) == 1 && SHA256_Final(inner, &ctx) == 1;
  ctx = state_->outer;
  ok = ok && SHA256_Update(&ctx, inner, sizeof inner) == 1 && SHA256_Final(mac, &ctx) == 1;
  OPENSSL_cleanse(&ctx, sizeof ctx);
  OPENSSL_cleanse(inner, sizeof inner);
  if (!ok) std::memset(mac, 0, haptic_packet::kMacBytes);
  return ok;
}

bool HapticMacKey::verify(const std::uint8_t* data, std::size_t size,
                          const std::uint8_t mac[haptic_packet::kMacBytes]) const noexcept {
  std::uint8_t expected[haptic_packet::kMacBytes];
  if (!compute(data, size, expected)) return false;  // fail closed: no MAC, no packet
  return CRYPTO_memcmp(expected, mac, haptic_packet::kMacBytes) == 0;
}

}  // namespace hrcscan::drivers
