// Attacks on the haptic master link (issue 12, item 1), labels `emulator` and
// `faults`. Each attack must not move the arm:
// - the decoder (pure): the verdict names the attack and the receiver state is
//   untouched;
// - the UDP receiver: after a legitimate stream (clutch released at P0), each
//   attack datagram (clutch held, elsewhere) leaves the reading at P0 and
//   increments its own counter;
// - end to end: `hrcscan deploy` (teleoperation mode, emulated arm) under an
//   attacker's stream interleaved with the real one, every packet with the
//   clutch bit set, commands the same pose throughout — and then, as the
//   positive control, the real operator's clutch does move it.

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstring>
#include <thread>

#include "core/drivers/byte_order.hpp"
#include "core/drivers/haptic_udp.hpp"
#include "tests/emulator/deploy_rig.hpp"
#include "tests/emulator/haptic_auth_support.hpp"

namespace hrcscan::emulator {
namespace {

using namespace testing;
namespace fs = std::filesystem;
using drivers::HapticKey;
using drivers::HapticReceiverState;
using drivers::HapticVerdict;
using Datagram = std::array<std::uint8_t, drivers::haptic_packet::kV2Bytes>;

HapticSample at(double x, bool clutch) {
  HapticSample s;
  s.p_TB = Vec3(x, 0.01, -0.02);
  s.button = clutch;
  return s;
}

HapticKey other_key() {
  HapticKey k = vector_key();
  k[0] ^= 0x80;  // one bit off
  return k;
}

bool same_state(const HapticReceiverState& a, const HapticReceiverState& b) { return a == b; }

/// Feeds one datagram; expects `verdict` and, unless accepted, an untouched state.
void expect_verdict(const std::uint8_t* data, std::size_t size, const HapticKey* key, HapticReceiverState& state,
                    HapticVerdict verdict) {
  const HapticReceiverState before = state;
  drivers::HapticPacket p;
  std::uint64_t lost = 0;
  std::string why;
  const HapticVerdict got =
      drivers::decode_haptic_datagram(data, size, key, state, drivers::haptic_unix_time_s(), p, lost, &why);
  EXPECT_EQ(drivers::haptic_verdict_name(got), std::string(drivers::haptic_verdict_name(verdict))) << why;
  if (verdict != HapticVerdict::kAccepted && verdict != HapticVerdict::kNewSession) {
    EXPECT_TRUE(same_state(before, state)) << "a dropped datagram changed the receiver state";
    EXPECT_FALSE(why.empty());
  }
}

/// A receiver state with session 7 running, last sequence 100, clutch as given.
HapticReceiverState running(const HapticKey& key, bool clutch) {
  HapticReceiverState s;
  const Datagram d = signed_packet(key, 7, 100, at(0.0, false));
  drivers::HapticPacket p;
  std::uint64_t lost = 0;
  const double now = drivers::haptic_unix_time_s();
  EXPECT_EQ(drivers::decode_haptic_datagram(d.data(), d.size(), &key, s, now, p, lost), HapticVerdict::kAccepted);
  if (clutch) {
    const Datagram h = signed_packet(key, 7, 101, at(0.0, true));
    EXPECT_EQ(drivers::decode_haptic_datagram(h.data(), h.size(), &key, s, now, p, lost), HapticVerdict::kAccepted);
  }
  return s;
}

TEST(HapticAttacksDecoder, ForgedAlteredAndWrongKeyPacketsFailTheMac) {
  const HapticKey key = vector_key();
  HapticReceiverState s = running(key, false);
  Datagram d = signed_packet(key, 7, 101, at(0.3, true));
  Datagram altered = d;
  drivers::store_le_f64(altered.data() + 32, 0.9);  // x moved after signing
  expect_verdict(altered.data(), altered.size(), &key, s, HapticVerdict::kBadMac);
  altered = d;
  altered[88] ^= 1;  // the clutch bit flipped
  expect_verdict(altered.data(), altered.size(), &key, s, HapticVerdict::kBadMac);
  altered = d;
  altered[127] ^= 0x01;  // the MAC's last bit
  expect_verdict(altered.data(), altered.size(), &key, s, HapticVerdict::kBadMac);
  Datagram forged = d;
  std::memset(forged.data() + 96, 0, 32);  // no key: a guessed MAC
  expect_verdict(forged.data(), forged.size(), &key, s, HapticVerdict::kBadMac);
  const Datagram wrong = signed_packet(other_key(), 7, 101, at(0.3, true));
  expect_verdict(wrong.data(), wrong.size(), &key, s, HapticVerdict::kBadMac);
  const Datagram wrong_new = signed_packet(other_key(), 99, 0, at(0.3, false));  // even released
  expect_verdict(wrong_new.data(), wrong_new.size(), &key, s, HapticVerdict::kBadMac);
  // The genuine packet still goes through afterwards.
  expect_verdict(d.data(), d.size(), &key, s, HapticVerdict::kAccepted);
}

TEST(HapticAttacksDecoder, TruncatedMacsAreDroppedAndLongerDatagramsAreMalformed) {
  const HapticKey key = vector_key();
  HapticReceiverState s = running(key, false);
  const Datagram d = signed_packet(key, 7, 101, at(0.3, false));
  for (const std::size_t size : {127u, 112u, 97u, 96u, 88u, 40u, 8u}) {
    SCOPED_TRACE(size);
    expect_verdict(d.data(), size, &key, s, HapticVerdict::kTruncated);
  }
  std::uint8_t longer[160] = {};
  std::memcpy(longer, d.data(), d.size());
  expect_verdict(longer, sizeof(longer), &key, s, HapticVerdict::kMalformed);
  expect_verdict(d.data(), 5, &key, s, HapticVerdict::kMalformed);
  expect_verdict(nullptr, 0, &key, s, HapticVerdict::kMalformed);
}

TEST(HapticAttacksDecoder, ReplayedAndReorderedPacketsAreDropped) {
  const HapticKey key = vector_key();
  HapticReceiverState s = running(key, false);
  const Datagram p101 = signed_packet(key, 7, 101, at(0.1, true));
  const Datagram p102 = signed_packet(key, 7, 102, at(0.2, true));
  const Datagram p105 = signed_packet(key, 7, 105, at(0.5, true));
  expect_verdict(p101.data(), p101.size(), &key, s, HapticVerdict::kAccepted);
  expect_verdict(p101.data(), p101.size(), &key, s, HapticVerdict::kReplayed);
  expect_verdict(p105.data(), p105.size(), &key, s, HapticVerdict::kAccepted);
  expect_verdict(p102.data(), p102.size(), &key, s, HapticVerdict::kOutOfOrder);  // reordered
  expect_verdict(p101.data(), p101.size(), &key, s, HapticVerdict::kOutOfOrder);  // an old one replayed
  expect_verdict(p105.data(), p105.size(), &key, s, HapticVerdict::kReplayed);
  // No "far behind = restart" in version 2: sequence 0 of the same session is just old.
  const Datagram p0 = signed_packet(key, 7, 0, at(0.0, false));
  expect_verdict(p0.data(), p0.size(), &key, s, HapticVerdict::kOutOfOrder);
  EXPECT_EQ(s.sequence, 105u);
}

TEST(HapticAttacksDecoder, ANewSessionIsAdoptedOnlyWithTheClutchReleased) {
  const HapticKey key = vector_key();
  {  // A second stream with the clutch held: refused whatever the current clutch.
    HapticReceiverState s = running(key, false);
    const Datagram d = signed_packet(key, 8, 0, at(0.4, true));
    expect_verdict(d.data(), d.size(), &key, s, HapticVerdict::kSessionRefused);
  }
  {  // The operator holds the clutch: even a released new session is refused.
    HapticReceiverState s = running(key, true);
    const Datagram d = signed_packet(key, 8, 0, at(0.4, false));
    expect_verdict(d.data(), d.size(), &key, s, HapticVerdict::kSessionRefused);
  }
  {  // The very first packet also needs the clutch released.
    HapticReceiverState s;
    const Datagram d = signed_packet(key, 8, 0, at(0.4, true));
    expect_verdict(d.data(), d.size(), &key, s, HapticVerdict::kSessionRefused);
    EXPECT_FALSE(s.have_packet);
  }
  {  // A restart with both released is adopted; the old session can never come back.
    HapticReceiverState s = running(key, false);
    const Datagram d = signed_packet(key, 8, 0, at(0.4, false));
    expect_verdict(d.data(), d.size(), &key, s, HapticVerdict::kNewSession);
    EXPECT_EQ(s.session_id, 8u);
    const Datagram old = signed_packet(key, 7, 500, at(0.0, false));
    expect_verdict(old.data(), old.size(), &key, s, HapticVerdict::kSessionRefused);
    const Datagram next = signed_packet(key, 8, 1, at(0.4, true));
    expect_verdict(next.data(), next.size(), &key, s, HapticVerdict::kAccepted);
  }
}

TEST(HapticAttacksDecoder, VersionOneIsRefusedWithAKeyAndVersionTwoWithout) {
  const HapticKey key = vector_key();
  HapticReceiverState s = running(key, false);
  drivers::HapticPacket p;
  p.sequence = 1000;
  p.sample = at(0.5, true);
  std::uint8_t v1[drivers::haptic_packet::kBytes];
  drivers::encode_haptic_packet(p, v1);
  expect_verdict(v1, sizeof(v1), &key, s, HapticVerdict::kUnauthenticated);
  HapticReceiverState keyless;
  const Datagram d = signed_packet(key, 7, 1, at(0.5, false));
  expect_verdict(d.data(), d.size(), nullptr, keyless, HapticVerdict::kNoKey);
}

// --- the UDP receiver: the reading stays at the legitimate P0, each counter counts ---

TEST(HapticAttacksReceiver, NoAttackMovesTheReadingAndEachIsCounted) {
  const HapticKey key = drivers::random_haptic_key();
  drivers::HapticUdpOptions o;
  o.port = 0;
  o.stale_s = 10.0;
  o.key = key;
  drivers::HapticUdpDevice rx(o);
  drivers::HapticUdpSender legit("127.0.0.1", rx.port(), key);
  std::string error;
  const HapticSample p0 = at(0.0, false);
  ASSERT_TRUE(legit.send(p0, 0.0, 0, error));
  ASSERT_TRUE(legit.send(p0, 0.001, 0, error));
  rx.wait_for_first();
  // Both legitimate packets counted before the first attack's "before" (the first only
  // wakes wait_for_first: the second may still be in flight, and would be counted as the attack).
  wait_until([&] { return rx.stats().packets >= 2; });
  ASSERT_EQ(rx.stats().packets, 2);
  const std::uint64_t session = legit.session_id();
  const std::uint64_t next = legit.next_sequence();
  const HapticSample evil = at(0.25, true);

  struct Attack {
    std::string name;
    std::function<void()> send;
    std::function<long(const drivers::HapticUdpStats&)> counter;
  };
  // A captured genuine packet (what the attacker could have sniffed): sequence 1, released.
  const Datagram captured = signed_packet(key, session, 1, p0);
  const std::vector<Attack> attacks = {
      {"unsigned version 1",
       [&] {
         drivers::HapticPacket p;
         p.sequence = 1u << 20;
         p.sample = evil;
         std::uint8_t b[drivers::haptic_packet::kBytes];
         drivers::encode_haptic_packet(p, b);
         send_raw(rx.port(), b, sizeof(b));
       },
       [](const auto& s) { return s.unauthenticated; }},
      {"forged MAC",
       [&] {
         Datagram d = signed_packet(key, session, next + 10, evil);
         d[100] ^= 0x5a;
         send_raw(rx.port(), d.data(), d.size());
       },
       [](const auto& s) { return s.bad_mac; }},
      {"altered after signing",
       [&] {
         Datagram d = signed_packet(key, session, next + 11, p0);
         d[88] |= 1;  // set the clutch bit
         send_raw(rx.port(), d.data(), d.size());
       },
       [](const auto& s) { return s.bad_mac; }},
      {"wrong key",
       [&] {
         const Datagram d = signed_packet(other_key(), session, next + 12, evil);
         send_raw(rx.port(), d.data(), d.size());
       },
       [](const auto& s) { return s.bad_mac; }},
      {"truncated MAC",
       [&] {
         const Datagram d = signed_packet(key, session, next + 13, evil);
         send_raw(rx.port(), d.data(), 112);
       },
       [](const auto& s) { return s.truncated; }},
      {"replayed", [&] { send_raw(rx.port(), captured.data(), captured.size()); },
       [](const auto& s) { return s.replayed; }},
      {"reordered / old",
       [&] {
         const Datagram d = signed_packet(key, session, 0, evil);
         send_raw(rx.port(), d.data(), d.size());
       },
       [](const auto& s) { return s.out_of_order; }},
      {"second session, clutch held",
       [&] {
         const Datagram d = signed_packet(key, session ^ 1, 0, evil);
         send_raw(rx.port(), d.data(), d.size());
       },
       [](const auto& s) { return s.session_refused; }},
  };
  for (const auto& a : attacks) {
    SCOPED_TRACE(a.name);
    const drivers::HapticUdpStats before = rx.stats();
    a.send();
    wait_until([&] { return a.counter(rx.stats()) != a.counter(before); });
    const drivers::HapticUdpStats after = rx.stats();
    EXPECT_EQ(a.counter(after), a.counter(before) + 1) << after.last_rejected;
    EXPECT_EQ(after.packets, before.packets) << "the attack was accepted";
    HapticReading r;
    ASSERT_TRUE(rx.read(r)) << rx.last_error();
    EXPECT_EQ(r.sample.p_TB, p0.p_TB);
    EXPECT_FALSE(r.sample.button);
    std::printf("| %-28s | dropped: %s\n", a.name.c_str(), after.last_rejected.c_str());
  }
  // The real stream continues.
  HapticSample moved = at(0.01, true);
  ASSERT_TRUE(legit.send(moved, 0.002, 0, error));
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  HapticReading r;
  while (std::chrono::steady_clock::now() < deadline) {
    ASSERT_TRUE(rx.read(r));
    if (r.sample.button) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  EXPECT_EQ(r.sample.p_TB, moved.p_TB);
  EXPECT_EQ(rx.stats().restarts, 0);
}

// --- end to end: hrcscan deploy with a signed master and an attacker on the same port ---

TEST(HapticAttacksDeploy, InterleavedAttackerWithTheClutchSetLeavesTheCommandedPoseUnchanged) {
  DeployRig rig("haptic_attack");
  write_key(rig.dir() / "haptic.key", drivers::random_haptic_key());
  rig.haptic_key_file = rig.dir() / "haptic.key";
  rig.controller_line =
      std::string("controller:\n  file: ") + HRCSCAN_DATA_DIR + "/config/controller.yaml\n  mode: teleoperation\n";
  // The real operator: at rest with the clutch released until `operate`, then a 2 cm/s stroke in x, clutch held.
  using Clock = std::chrono::steady_clock;
  auto operate = std::make_shared<std::atomic<long long>>(-1);  // steady_clock ns; -1: not yet
  rig.haptic_sample = [operate](double) {
    const long long t0 = operate->load();
    HapticSample s;
    const long long now = std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch()).count();
    if (t0 >= 0 && now > t0) {
      s.button = true;
      s.p_TB = Vec3(0.02 * 1e-9 * static_cast<double>(now - t0), 0, 0);
    }
    return s;
  };
  const fs::path config = rig.write_config(0.05);
  DeployProcess deploy({"--config", config.string(), kUnvalidated, "--duration", "4"}, rig.dir());
  ASSERT_TRUE(deploy.started());
  ASSERT_TRUE(rig.wait_streaming(deploy, 10)) << deploy.stderr_text();

  // The attacker: every packet has the clutch set and a stylus far away, interleaved with the real stream.
  const HapticKey stolen_guess = drivers::random_haptic_key();  // not the key
  const HapticKey real_key = drivers::load_haptic_key_file(rig.haptic_key_file);
  const std::uint16_t port = rig.haptic_port();
  long attack_packets = 0;
  const auto attack_end = std::chrono::steady_clock::now() + std::chrono::milliseconds(1500);
  for (std::uint64_t k = 0; std::chrono::steady_clock::now() < attack_end; ++k) {
    const HapticSample evil = at(0.05 * static_cast<double>(k % 7), true);
    drivers::HapticPacket v1;
    v1.sequence = 1000000 + k;
    v1.sample = evil;
    std::uint8_t b1[drivers::haptic_packet::kBytes];
    drivers::encode_haptic_packet(v1, b1);
    send_raw(port, b1, sizeof(b1));  // unsigned
    Datagram forged = signed_packet(real_key, k, 1000000 + k, evil);
    forged[96] ^= 0xff;
    send_raw(port, forged.data(), forged.size());  // forged
    const Datagram wrong = signed_packet(stolen_guess, 42, 1000000 + k, evil);
    send_raw(port, wrong.data(), wrong.size());                        // wrong key
    send_raw(port, signed_packet(real_key, 42, k, evil).data(), 100);  // truncated MAC
    const Datagram second = signed_packet(real_key, 4242, k, evil);    // a second keyed sender, clutch held
    send_raw(port, second.data(), second.size());
    attack_packets += 5;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  const auto targets_during = rig.ec().tt_targets_deg();
  // Positive control: the real operator engages the clutch and strokes; the arm must follow.
  operate->store(std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch()).count());
  const int code = deploy.wait(20.0);
  const std::string err = deploy.stderr_text();
  ASSERT_EQ(code, 0) << err;

  ASSERT_GE(targets_during.size(), 50u) << err;
  double max_dev_deg = 0.0;
  for (const auto& q : targets_during) {
    for (std::size_t j = 0; j < q.size(); ++j)
      max_dev_deg = std::max(max_dev_deg, std::fabs(q[j] - targets_during[0][j]));
  }
  const auto all = rig.ec().tt_targets_deg();
  double control_dev_deg = 0.0;
  for (std::size_t j = 0; j < all.back().size(); ++j) {
    control_dev_deg = std::max(control_dev_deg, std::fabs(all.back()[j] - targets_during[0][j]));
  }
  const std::size_t summary = err.find(" ticks (");
  std::printf(
      "haptic attack: %ld attacker datagrams over %zu targets, max joint change %.3g deg; after the "
      "operator's stroke %.3g deg\n%s\n",
      attack_packets, targets_during.size(), max_dev_deg, control_dev_deg,
      summary == std::string::npos ? "" : err.substr(summary, err.find('\n', summary) - summary).c_str());
  EXPECT_LT(max_dev_deg, 1e-9) << "the attacker moved the arm\n" << err;
  EXPECT_GT(control_dev_deg, 0.1) << "the operator's own stroke did not move the arm: the check above proves nothing\n"
                                  << err;
  EXPECT_NE(err.find(" rejected ("), std::string::npos) << err;
  EXPECT_EQ(err.find(" 0 rejected"), std::string::npos) << err;
}

}  // namespace
}  // namespace hrcscan::emulator
