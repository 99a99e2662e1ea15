// Issue 23, items 2 and 3, labels `emulator` and `security`: verifying a haptic datagram
// allocates nothing — neither through operator new nor inside OpenSSL (its allocator is
// replaced by a counting one before its first allocation) — whatever the datagram, and the
// UDP receiver's thread allocates nothing per datagram under a flood (the reasons' texts are
// made only when stats() asks); and reassembling monitor frames (item 7) allocates nothing
// per frame. Its own binary: it replaces the global operator new.

#include <gtest/gtest.h>
#include <openssl/crypto.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <thread>
#include <vector>

#include "core/drivers/elite_monitor_reassembler.hpp"
#include "core/drivers/haptic_mac.hpp"
#include "core/drivers/haptic_udp.hpp"
#include "tests/emulator/haptic_auth_support.hpp"
#include "tests/lib/counting_operator_new.hpp"

namespace {
std::atomic<long> g_openssl{0};

void* counting_malloc(std::size_t n, const char*, int) {
  g_openssl.fetch_add(1, std::memory_order_relaxed);
  return std::malloc(n);
}
void* counting_realloc(void* p, std::size_t n, const char*, int) {
  g_openssl.fetch_add(1, std::memory_order_relaxed);
  return std::realloc(p, n);
}
void plain_free(void* p, const char*, int) { std::free(p); }
// Before anything in OpenSSL allocates (it refuses the swap afterwards).
const bool g_openssl_counted = CRYPTO_set_mem_functions(counting_malloc, counting_realloc, plain_free) == 1;
}  // namespace

namespace hrcscan::emulator {
namespace {

using namespace testing;
using Datagram = std::array<std::uint8_t, drivers::haptic_packet::kV2Bytes>;

long allocations() { return testing_support::g_operator_new_calls.load() + g_openssl.load(); }

HapticSample at(double x, bool clutch) {
  HapticSample s;
  s.p_TB = Vec3(x, 0, 0);
  s.button = clutch;
  return s;
}

TEST(HapticNoAlloc, DecodingAnyDatagramAllocatesNothing) {
  ASSERT_TRUE(g_openssl_counted) << "OpenSSL allocated before the counting allocator was installed";
  const drivers::HapticKey key = drivers::random_haptic_key();
  const drivers::HapticMacKey keyed(key);  // allocates once, here
  const double now = drivers::haptic_unix_time_s();
  std::vector<Datagram> stream;
  for (std::uint64_t k = 0; k < 1000; ++k) stream.push_back(signed_packet(key, 5, k, at(0.001 * k, k > 10), now));
  Datagram forged = stream[500];
  forged[100] ^= 1;
  const Datagram other_session = signed_packet(key, 6, 0, at(0, false), now);
  const Datagram stale = signed_packet(key, 7, 0, at(0, false), now - 3600);
  std::uint8_t v1[drivers::haptic_packet::kBytes];
  drivers::encode_haptic_packet(drivers::HapticPacket{}, v1);
  drivers::HapticReceiverState state;
  drivers::HapticPacket packet;
  std::uint64_t lost = 0;
  long taken = 0, dropped = 0;
  // The session starts, then the run: locked, as the receiver is after its first read().
  taken += drivers::decode_haptic_datagram(stream[0].data(), stream[0].size(), &keyed, state, now, packet, lost) ==
           drivers::HapticVerdict::kAccepted;
  state.session_locked = true;
  const long before = allocations();
  for (std::size_t k = 1; k < stream.size(); ++k) {
    const auto v =
        drivers::decode_haptic_datagram(stream[k].data(), stream[k].size(), &keyed, state, now, packet, lost);
    taken += v == drivers::HapticVerdict::kAccepted;
    // Every kind of drop, interleaved: bad MAC, replay, truncated, malformed, unsigned, refused sessions.
    for (const auto& [data, size] : std::initializer_list<std::pair<const std::uint8_t*, std::size_t>>{
             {forged.data(), forged.size()},
             {stream[k].data(), stream[k].size()},
             {stream[k].data(), 100},
             {stream[k].data(), 3},
             {v1, sizeof v1},
             {other_session.data(), other_session.size()},
             {stale.data(), stale.size()}}) {
      dropped += drivers::decode_haptic_datagram(data, size, &keyed, state, now, packet, lost) !=
                 drivers::HapticVerdict::kAccepted;
    }
  }
  const long during = allocations() - before;
  EXPECT_EQ(taken, 1000);
  EXPECT_EQ(dropped, 7 * 999);
  EXPECT_EQ(during, 0) << "allocations while verifying " << taken + dropped << " datagrams";
}

TEST(HapticNoAlloc, TheReceiverThreadAllocatesNothingPerDatagram) {
  const drivers::HapticKey key = drivers::random_haptic_key();
  drivers::HapticUdpOptions o;
  o.port = 0;
  o.stale_s = 10.0;
  o.key = key;
  drivers::HapticUdpDevice rx(o);
  const double now = drivers::haptic_unix_time_s();
  std::vector<Datagram> good, bad;
  for (std::uint64_t k = 0; k < 200; ++k) {
    good.push_back(signed_packet(key, 9, k, at(0.0, false), now));
    bad.push_back(signed_packet(drivers::random_haptic_key(), 9, k, at(0.3, true), now));
  }
  const Datagram last = signed_packet(key, 9, 200, at(0.01, false), now);  // marks the end
  drivers::Socket s(::socket(AF_INET, SOCK_DGRAM, 0));
  const sockaddr_in to = drivers::ipv4_endpoint("127.0.0.1", rx.port());
  const auto send = [&](const Datagram& d) {
    ::sendto(s.fd(), d.data(), d.size(), 0, reinterpret_cast<const sockaddr*>(&to), sizeof to);
  };
  send(good[0]);
  rx.wait_for_first();
  HapticReading r;
  ASSERT_TRUE(rx.read(r));
  const long before = allocations();
  for (std::size_t k = 1; k < good.size(); ++k) {
    send(bad[k]);
    send(good[k]);
    if (k % 20 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));  // not the socket buffer's limit
    (void)rx.read(r);
  }
  // The end marker, sent until it is taken (a datagram the socket dropped under load counts as
  // lost once a later one arrives; repeats of the marker count as replayed).
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (std::chrono::steady_clock::now() < deadline) {
    send(last);
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    if (rx.read(r) && r.sample.p_TB.x() == 0.01) break;
  }
  const long during = allocations() - before;
  const drivers::HapticUdpCounts c = rx.counts();
  EXPECT_EQ(r.sample.p_TB.x(), 0.01) << "the end marker never arrived";
  EXPECT_EQ(c.packets + c.lost, 201);
  EXPECT_GT(c.bad_mac, 0);
  EXPECT_EQ(during, 0) << "allocations while receiving " << c.packets + c.bad_mac << " datagrams";
  // The reason's text is made here, from the kept bytes (the last drop: a bad MAC or a repeat of the marker).
  const std::string why = rx.stats().last_rejected;
  EXPECT_TRUE(why.find("MAC does not verify") != std::string::npos || why.find("(replayed)") != std::string::npos)
      << why;
}

TEST(MonitorReassemblyNoAlloc, FramesInAnySplitAllocateNothing) {
  std::vector<std::uint8_t> stream;
  for (std::uint32_t k = 0; k < 200; ++k) {
    std::vector<std::uint8_t> f(drivers::elite_monitor::kKnownFrameSize, static_cast<std::uint8_t>(k));
    for (int i = 0; i < 4; ++i) f[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(f.size() >> (24 - 8 * i));
    stream.insert(stream.end(), f.begin(), f.end());
  }
  drivers::EliteMonitorReassembler r;  // its buffer, allocated here
  const long before = allocations();
  long frames = 0;
  std::size_t at = 0;
  for (std::size_t k = 0; at < stream.size(); ++k) {
    const std::size_t end = std::min(stream.size(), at + 1 + (k * 97) % 1400);
    while (at < end) {
      std::size_t used = 0;
      frames += r.feed(stream.data() + at, end - at, used) == drivers::EliteMonitorReassembler::Status::kFrame;
      at += used;
    }
  }
  const long during = allocations() - before;
  EXPECT_EQ(frames, 200);
  EXPECT_EQ(during, 0) << "allocations while reassembling " << frames << " frames";
}

}  // namespace
}  // namespace hrcscan::emulator
