// The haptic UDP packet: byte layout, round trip, rejection of bad packets,
// sequence gaps, and a silent device reported within one control period.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include <sys/socket.h>

#include "core/drivers/byte_order.hpp"
#include "core/drivers/haptic_udp.hpp"
#include "tests/emulator/emulator_test_support.hpp"
#include "tests/emulator/haptic_emulator.hpp"

namespace hrcscan::emulator {
namespace {

using namespace testing;
using drivers::HapticPacket;

HapticPacket example_packet() {
  HapticPacket p;
  p.sequence = 0x0102030405060708ull;
  p.time_s = 12.5;
  p.sample.p_TB = Vec3(0.01, -0.02, 0.03);
  p.sample.q_TB_TT = Quat(Eigen::AngleAxisd(0.3, Vec3(1, 2, 3).normalized()));
  p.sample.button = true;
  p.buttons = 0x4;
  return p;
}

TEST(HapticPacket, LayoutIsLittleEndianAsDocumented) {
  std::uint8_t b[drivers::haptic_packet::kBytes];
  const HapticPacket p = example_packet();
  drivers::encode_haptic_packet(p, b);
  EXPECT_EQ(std::memcmp(b, "HRCH", 4), 0);
  EXPECT_EQ(b[4], 1);  // version, low byte first
  EXPECT_EQ(b[5], 0);
  EXPECT_EQ(b[8], 0x08);  // sequence, low byte first
  EXPECT_EQ(b[15], 0x01);
  EXPECT_DOUBLE_EQ(drivers::load_le_f64(b + 16), 12.5);
  EXPECT_DOUBLE_EQ(drivers::load_le_f64(b + 32), -0.02);
  EXPECT_DOUBLE_EQ(drivers::load_le_f64(b + 40), 0.03);
  EXPECT_DOUBLE_EQ(drivers::load_le_f64(b + 48), p.sample.q_TB_TT.w());
  EXPECT_DOUBLE_EQ(drivers::load_le_f64(b + 72), p.sample.q_TB_TT.z());
  EXPECT_EQ(drivers::load_le<std::uint32_t>(b + 80), 0x5u);  // clutch bit 0 + button bit 2
  EXPECT_EQ(drivers::load_le<std::uint32_t>(b + 84), 0u);
}

TEST(HapticPacket, RoundTripsAndRejectsBadPackets) {
  std::uint8_t b[drivers::haptic_packet::kBytes + 8] = {};
  const HapticPacket p = example_packet();
  drivers::encode_haptic_packet(p, b);
  HapticPacket q;
  std::string error;
  ASSERT_TRUE(drivers::decode_haptic_packet(b, sizeof(b), q, error)) << error;  // trailing bytes ignored
  EXPECT_EQ(q.sequence, p.sequence);
  EXPECT_EQ((q.sample.p_TB - p.sample.p_TB).norm(), 0.0);
  EXPECT_LT(q.sample.q_TB_TT.angularDistance(p.sample.q_TB_TT), 1e-15);
  EXPECT_TRUE(q.sample.button);
  EXPECT_FALSE(drivers::decode_haptic_packet(b, 87, q, error));
  std::uint8_t bad[drivers::haptic_packet::kBytes];
  std::memcpy(bad, b, sizeof(bad));
  bad[0] = 'X';
  EXPECT_FALSE(drivers::decode_haptic_packet(bad, sizeof(bad), q, error));
  std::memcpy(bad, b, sizeof(bad));
  bad[4] = 2;
  EXPECT_FALSE(drivers::decode_haptic_packet(bad, sizeof(bad), q, error));
  std::memcpy(bad, b, sizeof(bad));
  drivers::store_le_f64(bad + 48, 2.0);  // |q| != 1
  EXPECT_FALSE(drivers::decode_haptic_packet(bad, sizeof(bad), q, error));
  std::memcpy(bad, b, sizeof(bad));
  drivers::store_le_f64(bad + 24, std::nan(""));
  EXPECT_FALSE(drivers::decode_haptic_packet(bad, sizeof(bad), q, error));
}

TEST(HapticUdpDevice, ReceivesCountsGapsAndIgnoresJunk) {
  drivers::HapticUdpOptions o;
  o.bind_address = "127.0.0.1";
  o.port = 0;
  o.stale_s = 0.2;
  drivers::HapticUdpDevice device(o);
  drivers::HapticUdpSender sender("127.0.0.1", device.port());
  std::string error;
  HapticSample s;
  s.p_TB = Vec3(0.1, 0.2, 0.3);
  s.button = true;
  ASSERT_TRUE(sender.send(s, 0.0, 0, error));
  device.wait_for_first();
  sender.set_next_sequence(5);  // 1..4 lost
  s.p_TB.x() = 0.5;
  ASSERT_TRUE(sender.send(s, 0.001, 0, error));
  sender.set_next_sequence(3);  // goes backwards: out of order
  s.p_TB.x() = 9.0;
  ASSERT_TRUE(sender.send(s, 0.002, 0, error));
  // Junk from another program on the port.
  drivers::Socket junk(::socket(AF_INET, SOCK_DGRAM, 0));
  const sockaddr_in to = drivers::ipv4_endpoint("127.0.0.1", device.port());
  ::sendto(junk.fd(), "hello", 5, 0, reinterpret_cast<const sockaddr*>(&to), sizeof(to));
  wait_until([&] {  // the receiver thread has taken all four datagrams
    const drivers::HapticUdpStats seen = device.stats();
    return seen.packets + seen.out_of_order + seen.malformed >= 4;
  });
  HapticReading r;
  ASSERT_TRUE(device.read(r)) << device.last_error();
  EXPECT_DOUBLE_EQ(r.sample.p_TB.x(), 0.5);
  EXPECT_TRUE(r.sample.button);
  const drivers::HapticUdpStats stats = device.stats();
  EXPECT_EQ(stats.packets, 2);
  EXPECT_EQ(stats.lost, 4);
  EXPECT_EQ(stats.out_of_order, 1);
  EXPECT_EQ(stats.malformed, 1);
  // The lock-free copy the live view reads carries the same counters.
  const drivers::HapticUdpCounts counts = device.counts();
  EXPECT_EQ(counts.packets, stats.packets);
  EXPECT_EQ(counts.lost, stats.lost);
  EXPECT_EQ(counts.out_of_order, stats.out_of_order);
  EXPECT_EQ(counts.malformed, stats.malformed);
  EXPECT_EQ(counts.rejected(), stats.rejected());
}

TEST(HapticUdpDeviceFaults, SilentDevice) {
  drivers::HapticUdpOptions o;
  o.port = 0;
  o.stale_s = 0.02;
  drivers::HapticUdpDevice device(o);
  HapticEmulatorOptions eo;
  eo.port = device.port();
  eo.sample = [](double t) {
    HapticSample s;
    s.p_TB = Vec3(0.01 * std::sin(t), 0, 0);
    return s;
  };
  HapticEmulator emu(eo);
  device.wait_for_first();
  int ticks = 0;
  const auto failed_at = run_loop(
      50,
      [&](int k) {
        if (k == 5) emu.go_silent();
        HapticReading r;
        return device.read(r);
      },
      &ticks);
  ASSERT_GE(ticks, 5) << "failed before the fault: " << device.last_error();
  ASSERT_LT(ticks, 50);
  const double latency = seconds_between(*emu.silence_start(), failed_at);
  std::printf("haptic silent: reported %.1f ms after the last packet: %s\n", latency * 1e3,
              device.last_error().c_str());
  EXPECT_LE(latency, o.stale_s + kPeriod + kSlack);
  EXPECT_NE(device.last_error().find("silent: no packet for"), std::string::npos);
  EXPECT_EQ(device.stats().lost, 0);
}

}  // namespace
}  // namespace hrcscan::emulator
