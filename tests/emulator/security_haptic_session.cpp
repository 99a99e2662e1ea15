// Issue 23, items 1 and 3 (and 7's saturated lost count), labels `emulator` and
// `security`: one haptic session per run, and a fresh one.
// - the decoder: once the session is locked (the control loop has read the device) no
//   new session or v1 restart is adopted, whatever the clutch; a new session's time_s
//   must be within 5 s of the receiver's clock (an old recording cannot start one);
// - the UDP receiver: a second signed session after the first read() is refused and the
//   reading stays with the first; before it, a sender restart is still adopted; a
//   receiver that only hears an old recording never starts; a keyless flood leaves
//   read() with the operator's sample, and the reasons are still told (stats()).

#include <gtest/gtest.h>

#include <atomic>
#include <climits>
#include <cmath>
#include <thread>

#include "core/drivers/haptic_mac.hpp"
#include "core/drivers/haptic_udp.hpp"
#include "tests/emulator/emulator_test_support.hpp"
#include "tests/emulator/haptic_auth_support.hpp"

namespace hrcscan::emulator {
namespace {

using namespace testing;
using drivers::HapticKey;
using drivers::HapticReceiverState;
using drivers::HapticVerdict;
using Datagram = std::array<std::uint8_t, drivers::haptic_packet::kV2Bytes>;

constexpr double kNow = 1.8e9;  // the receiver's clock in the decoder tests (Unix time, s)

HapticSample at(double x, bool clutch) {
  HapticSample s;
  s.p_TB = Vec3(x, 0.02, 0.0);
  s.button = clutch;
  return s;
}

HapticVerdict feed(const Datagram& d, const HapticKey& key, HapticReceiverState& state, double now = kNow,
                   std::string* why = nullptr) {
  drivers::HapticPacket p;
  std::uint64_t lost = 0;
  return drivers::decode_haptic_datagram(d.data(), d.size(), &key, state, now, p, lost, why);
}

TEST(HapticSessionLock, NoNewSessionOnceTheRunHasStartedWhateverTheClutch) {
  const HapticKey key = vector_key();
  HapticReceiverState s;
  ASSERT_EQ(feed(signed_packet(key, 7, 1, at(0, false), kNow), key, s), HapticVerdict::kAccepted);
  // Unlocked, both released, fresh: a restart is adopted (the positive control).
  HapticReceiverState unlocked = s;
  EXPECT_EQ(feed(signed_packet(key, 8, 0, at(0.3, false), kNow), key, unlocked), HapticVerdict::kNewSession);
  // Locked: the same packet is refused and changes nothing.
  s.session_locked = true;
  const HapticReceiverState before = s;
  std::string why;
  EXPECT_EQ(feed(signed_packet(key, 8, 0, at(0.3, false), kNow), key, s, kNow, &why), HapticVerdict::kSessionRefused);
  EXPECT_EQ(s, before);
  EXPECT_NE(why.find("once the run has started"), std::string::npos) << why;
  // The locked session itself goes on.
  EXPECT_EQ(feed(signed_packet(key, 7, 2, at(0.1, true), kNow), key, s), HapticVerdict::kAccepted);
  EXPECT_EQ(feed(signed_packet(key, 7, 3, at(0.1, false), kNow), key, s), HapticVerdict::kAccepted);
  EXPECT_EQ(feed(signed_packet(key, 9, 0, at(0.3, false), kNow), key, s), HapticVerdict::kSessionRefused);
  EXPECT_EQ(s.session_id, 7u);
}

TEST(HapticSessionLock, VersionOneRestartIsRefusedOnceLocked) {
  HapticReceiverState s;
  const auto v1 = [&](std::uint64_t sequence) {
    drivers::HapticPacket p;
    p.sequence = sequence;
    std::uint8_t b[drivers::haptic_packet::kBytes];
    drivers::encode_haptic_packet(p, b);
    drivers::HapticPacket out;
    std::uint64_t lost = 0;
    return drivers::decode_haptic_datagram(b, sizeof b, static_cast<const HapticKey*>(nullptr), s, 0.0, out, lost);
  };
  ASSERT_EQ(v1(5000), HapticVerdict::kAccepted);
  EXPECT_EQ(v1(10), HapticVerdict::kRestart);  // unlocked: a restart (back by more than 1000)
  ASSERT_EQ(v1(5000), HapticVerdict::kAccepted);
  s.session_locked = true;
  EXPECT_EQ(v1(10), HapticVerdict::kSessionRefused);
  EXPECT_EQ(s.sequence, 5000u);
  EXPECT_EQ(v1(5001), HapticVerdict::kAccepted);
}

TEST(HapticSessionFreshness, ANewSessionNeedsATimeNearTheReceiversClock) {
  const HapticKey key = vector_key();
  struct Case {
    double offset_s;
    bool adopted;
  };
  for (const Case c : {Case{0.0, true}, Case{-4.9, true}, Case{4.9, true}, Case{-5.1, false}, Case{5.1, false},
                       Case{-3600.0, false}, Case{-kNow, false}}) {
    SCOPED_TRACE(c.offset_s);
    HapticReceiverState s;
    std::string why;
    const HapticVerdict v = feed(signed_packet(key, 7, 1, at(0, false), kNow + c.offset_s), key, s, kNow, &why);
    EXPECT_EQ(v, c.adopted ? HapticVerdict::kAccepted : HapticVerdict::kSessionRefused) << why;
    EXPECT_EQ(s.have_packet, c.adopted);
    if (!c.adopted) {
      EXPECT_NE(why.find("within 5 s of this receiver's clock"), std::string::npos) << why;
    }
  }
  // A receiver without a clock (NaN) adopts nothing; a NaN time_s is malformed.
  HapticReceiverState s;
  EXPECT_EQ(feed(signed_packet(key, 7, 1, at(0, false), kNow), key, s, std::nan("")), HapticVerdict::kSessionRefused);
  EXPECT_EQ(feed(signed_packet(key, 7, 1, at(0, false), std::nan("")), key, s), HapticVerdict::kMalformed);
  // Within a session the time is not checked: the sequence orders it.
  ASSERT_EQ(feed(signed_packet(key, 7, 1, at(0, false), kNow), key, s), HapticVerdict::kAccepted);
  EXPECT_EQ(feed(signed_packet(key, 7, 2, at(0, false), kNow - 600), key, s), HapticVerdict::kAccepted);
}

// --- the UDP receiver ---

drivers::HapticUdpOptions keyed(const HapticKey& key) {
  drivers::HapticUdpOptions o;
  o.port = 0;
  o.stale_s = 10.0;
  o.start_timeout_s = 0.5;
  o.key = key;
  return o;
}

/// A keyed receiver that has taken the operator's first packet (at x = 0, clutch released).
struct OperatorLink {
  explicit OperatorLink(const HapticKey& key) : rx(keyed(key)), tx("127.0.0.1", rx.port(), key) {
    std::string error;
    EXPECT_TRUE(tx.send(at(0.0, false), 0.0, 0, error)) << error;
    rx.wait_for_first();
  }
  drivers::HapticUdpDevice rx;
  drivers::HapticUdpSender tx;
};

TEST(HapticSessionLock, TheReceiverFollowsOneSessionFromItsFirstRead) {
  const HapticKey key = drivers::random_haptic_key();
  OperatorLink link(key);
  drivers::HapticUdpDevice& rx = link.rx;
  std::string error;
  HapticReading r;
  ASSERT_TRUE(rx.read(r)) << rx.last_error();  // the run starts: the session is locked
  EXPECT_EQ(r.sample.p_TB.x(), 0.0);
  // A second sender with the key (a recording re-signed, a second bridge): released first,
  // fresh, as a restart would be — then held and far away.
  drivers::HapticUdpSender other("127.0.0.1", rx.port(), key);
  for (int k = 0; k < 20; ++k) ASSERT_TRUE(other.send(at(0.0, false), 0.0, 0, error));
  for (int k = 0; k < 20; ++k) ASSERT_TRUE(other.send(at(0.2, true), 0.0, 0, error));
  ASSERT_TRUE(wait_until([&] { return rx.counts().session_refused >= 40; })) << rx.stats().last_rejected;
  ASSERT_TRUE(rx.read(r)) << rx.last_error();
  EXPECT_EQ(r.sample.p_TB.x(), 0.0);
  EXPECT_FALSE(r.sample.button);
  const drivers::HapticUdpStats s = rx.stats();
  EXPECT_EQ(s.restarts, 0);
  EXPECT_EQ(s.packets, 1);
  EXPECT_NE(s.last_rejected.find("once the run has started"), std::string::npos) << s.last_rejected;
  // The operator's own stream goes on.
  ASSERT_TRUE(link.tx.send(at(0.01, true), 0.001, 0, error));
  ASSERT_TRUE(wait_until([&] { return rx.counts().packets >= 2; }));
  ASSERT_TRUE(rx.read(r)) << rx.last_error();
  EXPECT_EQ(r.sample.p_TB.x(), 0.01);
  EXPECT_TRUE(r.sample.button);
}

TEST(HapticSessionLock, BeforeTheFirstReadASenderRestartIsStillAdopted) {
  const HapticKey key = drivers::random_haptic_key();
  drivers::HapticUdpDevice rx(keyed(key));
  std::string error;
  {
    drivers::HapticUdpSender first("127.0.0.1", rx.port(), key);
    ASSERT_TRUE(first.send(at(0.0, false), 0.0, 0, error));
    rx.wait_for_first();
  }
  drivers::HapticUdpSender restarted("127.0.0.1", rx.port(), key);  // a new random session id
  ASSERT_TRUE(restarted.send(at(0.05, false), 0.0, 0, error));
  ASSERT_TRUE(wait_until([&] { return rx.counts().restarts == 1; })) << rx.stats().last_rejected;
  HapticReading r;
  ASSERT_TRUE(rx.read(r)) << rx.last_error();
  EXPECT_EQ(r.sample.p_TB.x(), 0.05);
}

TEST(HapticSessionFreshness, AnOldRecordingCannotStartARun) {
  const HapticKey key = drivers::random_haptic_key();
  drivers::HapticUdpDevice rx(keyed(key));
  const double recorded = drivers::haptic_unix_time_s() - 3600.0;  // an hour ago
  for (std::uint64_t k = 0; k < 20; ++k) {
    const Datagram d = signed_packet(key, 77, k, at(0.0, false), recorded + 0.001 * static_cast<double>(k));
    send_raw(rx.port(), d.data(), d.size());
  }
  try {
    rx.wait_for_first();
    FAIL() << "a recording an hour old started the receiver";
  } catch (const drivers::DriverError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("rejected"), std::string::npos) << what;
    EXPECT_NE(what.find("within 5 s of this receiver's clock"), std::string::npos) << what;
  }
  EXPECT_EQ(rx.counts().packets, 0);
  EXPECT_GE(rx.counts().session_refused, 1);
}

TEST(HapticFlood, AKeylessFloodLeavesReadWithTheOperatorsSampleAndIsCounted) {
  OperatorLink link(drivers::random_haptic_key());
  drivers::HapticUdpDevice& rx = link.rx;
  std::atomic<bool> stop{false};
  std::atomic<long> sent{0};
  std::thread flood([&] {
    drivers::Socket s(::socket(AF_INET, SOCK_DGRAM, 0));
    const sockaddr_in to = drivers::ipv4_endpoint("127.0.0.1", rx.port());
    Datagram d = signed_packet(drivers::random_haptic_key(), 1, 0, at(0.3, true));  // v2-shaped, not our key
    for (std::uint64_t k = 0; !stop.load(); ++k) {
      std::memcpy(d.data() + 16, &k, sizeof k);
      if (::sendto(s.fd(), d.data(), d.size(), 0, reinterpret_cast<const sockaddr*>(&to), sizeof to) > 0) ++sent;
    }
  });
  long reads = 0, wrong = 0;
  const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(500);
  while (std::chrono::steady_clock::now() < end) {
    HapticReading r;
    if (!rx.read(r) || r.sample.p_TB.x() != 0.0 || r.sample.button) ++wrong;
    ++reads;
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  stop = true;
  flood.join();
  ASSERT_TRUE(wait_until([&] { return rx.counts().bad_mac > 0; }));
  const drivers::HapticUdpStats s = rx.stats();
  std::printf("keyless flood: %ld datagrams sent in 0.5 s, %ld bad MAC counted, %ld reads\n", sent.load(), s.bad_mac,
              reads);
  EXPECT_EQ(wrong, 0) << rx.last_error();
  EXPECT_GT(s.bad_mac, 100);
  EXPECT_LE(s.bad_mac, sent.load());
  EXPECT_EQ(s.packets, 1);
  EXPECT_NE(s.last_rejected.find("MAC does not verify"), std::string::npos) << s.last_rejected;
}

TEST(HapticLostCount, SaturatesInsteadOfOverflowing) {
  OperatorLink link(drivers::random_haptic_key());
  drivers::HapticUdpDevice& rx = link.rx;
  drivers::HapticUdpSender& tx = link.tx;
  std::string error;
  tx.set_next_sequence(std::uint64_t{1} << 63);  // 2^63 − 1 skipped: LONG_MAX
  ASSERT_TRUE(tx.send(at(0.0, false), 0.0, 0, error));
  tx.set_next_sequence(~std::uint64_t{0} - 1);  // another 2^63 − 2: would overflow
  ASSERT_TRUE(tx.send(at(0.0, false), 0.0, 0, error));
  ASSERT_TRUE(wait_until([&] { return rx.counts().packets == 3; }));
  EXPECT_EQ(rx.counts().lost, LONG_MAX);
  EXPECT_EQ(rx.stats().lost, LONG_MAX);
}

}  // namespace
}  // namespace hrcscan::emulator
