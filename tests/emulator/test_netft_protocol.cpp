// The ATI Net F/T driver against the Net F/T emulator: counts to SI, the
// per-tick mean, the bias command, dropped and out-of-order records, and
// 50 ms of lost packets reported within one control period of going stale.

#include <gtest/gtest.h>

#include <cmath>

#include "core/drivers/byte_order.hpp"
#include "core/drivers/netft_sensor.hpp"
#include "tests/emulator/emulator_test_support.hpp"
#include "tests/emulator/netft_emulator.hpp"

namespace hrcscan::emulator {
namespace {

using namespace testing;
using drivers::NetFtOptions;
using drivers::NetFtSensor;

NetFtOptions sensor_options(const NetFtEmulator& emu, double cpf, double cpt) {
  NetFtOptions o;
  o.address = "127.0.0.1";
  o.port = emu.port();
  o.local_address = "127.0.0.1";
  o.counts_per_force = cpf;
  o.counts_per_torque = cpt;
  o.stale_s = 0.05;  // generous for the round trips; the fault test sets its own
  o.config_port = emu.config_port();
  return o;
}

TEST(NetFtRequest, IsEightBigEndianBytes) {
  std::uint8_t r[8];
  drivers::encode_rdt_request(0x0002, 0, r);
  const std::uint8_t expected[8] = {0x12, 0x34, 0x00, 0x02, 0, 0, 0, 0};
  EXPECT_TRUE(std::equal(r, r + 8, expected));
  drivers::encode_rdt_request(0x0042, 0x01020304u, r);
  EXPECT_EQ(r[3], 0x42);
  EXPECT_EQ(drivers::load_be<std::uint32_t>(r + 4), 0x01020304u);
}

TEST(NetFtSensor, ConvertsCountsWithTheConfiguredScales) {
  // The mini45's Net F/T default: 1,000,000 counts per N and per N·m; use unequal scales.
  const Wrench w{Vec3(1.25, -3.5, -5.125), Vec3(0.0625, -0.03125, 0.015625)};
  NetFtEmulatorOptions eo;
  eo.counts_per_force = 1e6;
  eo.counts_per_torque = 1e3;
  eo.wrench = [w](double) { return w; };
  NetFtEmulator emu(eo);
  NetFtSensor sensor(sensor_options(emu, 1e6, 1e3));
  ASSERT_NO_THROW(sensor.start());
  EXPECT_EQ(emu.start_requests(), 1);
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  FtSample s;
  ASSERT_TRUE(sensor.read(s)) << sensor.last_error();
  EXPECT_LT((s.wrench_SS.force - w.force).norm(), 0.5e-6 * std::sqrt(3.0));
  EXPECT_LT((s.wrench_SS.torque - w.torque).norm(), 0.5e-3 * std::sqrt(3.0));
  EXPECT_GT(sensor.last_read_count(), 0);
  sensor.stop();
  std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_EQ(emu.stop_requests(), 1);
}

TEST(NetFtSensor, ReadReturnsTheMeanOfTheTicksRecords) {
  // Fz ramps by 1 mN per record: the mean of records i-n+1 .. i is Fz(i) - (n-1)/2 mN.
  NetFtEmulatorOptions eo;
  eo.first_sequence = 1;
  eo.wrench = [](double t) { return Wrench{Vec3(0, 0, -1.0 * t), Vec3(0, 0, 0.5 * t)}; };
  NetFtEmulator emu(eo);
  NetFtSensor sensor(sensor_options(emu, 1e6, 1e6));
  sensor.start();
  int checked = 0;
  run_loop(10, [&](int) {
    FtSample s;
    if (!sensor.read(s)) return false;
    const long n = sensor.last_read_count();
    if (n == 0) return true;
    const double last_t = static_cast<double>(sensor.last_read_sequence() - 1) / 1000.0;
    const double mean_t = last_t - static_cast<double>(n - 1) / 2.0 / 1000.0;
    EXPECT_NEAR(s.wrench_SS.force.z(), -mean_t, 1e-6) << "n = " << n;
    EXPECT_NEAR(s.wrench_SS.torque.z(), 0.5 * mean_t, 1e-6);
    ++checked;
    return true;
  });
  EXPECT_GE(checked, 8);
  EXPECT_EQ(sensor.stats().dropped, 0);
}

TEST(NetFtSensor, ReadGivesThePerAxisExtremesOfTheTicksRecords) {
  // Fz ramps down by 1 mN per record, Fx up: over records i-n+1 .. i the extremes are the
  // first and the last record's, and the mean lies between them.
  NetFtEmulatorOptions eo;
  eo.wrench = [](double t) { return Wrench{Vec3(2.0 * t, 0.25, -1.0 * t), Vec3::Zero()}; };
  NetFtEmulator emu(eo);
  NetFtSensor sensor(sensor_options(emu, 1e6, 1e6));
  sensor.start();
  int checked = 0;
  run_loop(10, [&](int) {
    FtSample s;
    if (!sensor.read(s)) return false;
    const long n = sensor.last_read_count();
    if (n < 2) return true;
    const double last_t = static_cast<double>(sensor.last_read_sequence() - 1) / 1000.0;
    const double first_t = last_t - static_cast<double>(n - 1) / 1000.0;
    EXPECT_NEAR(s.force_max_SS.x(), 2.0 * last_t, 1e-6);
    EXPECT_NEAR(s.force_min_SS.x(), 2.0 * first_t, 1e-6);
    EXPECT_NEAR(s.force_min_SS.z(), -last_t, 1e-6);
    EXPECT_NEAR(s.force_max_SS.z(), -first_t, 1e-6);
    EXPECT_NEAR(s.force_min_SS.y(), 0.25, 1e-6);
    EXPECT_NEAR(s.force_max_SS.y(), 0.25, 1e-6);
    EXPECT_LE(s.force_min_SS.z(), s.wrench_SS.force.z());
    EXPECT_GE(s.force_max_SS.z(), s.wrench_SS.force.z());
    ++checked;
    return true;
  });
  EXPECT_GE(checked, 8);
}

TEST(NetFtSensor, SoftwareBiasZeroesTheReadings) {
  NetFtEmulatorOptions eo;
  eo.wrench = [](double) { return Wrench{Vec3(2, -1, 4), Vec3(0.1, 0.2, -0.3)}; };
  NetFtEmulator emu(eo);
  NetFtOptions o = sensor_options(emu, 1e6, 1e6);
  o.bias_on_start = true;
  NetFtSensor sensor(o);
  sensor.start();
  std::this_thread::sleep_for(std::chrono::milliseconds(30));
  FtSample s;
  ASSERT_TRUE(sensor.read(s));  // the start-up mean may hold pre-bias records
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_TRUE(sensor.read(s)) << sensor.last_error();
  EXPECT_EQ(emu.bias_requests(), 1);
  EXPECT_LT(s.wrench_SS.force.norm(), 1e-6);
  EXPECT_LT(s.wrench_SS.torque.norm(), 1e-6);
}

TEST(NetFtSensor, CountsDroppedAndOutOfOrderRecords) {
  NetFtEmulator emu(NetFtEmulatorOptions{});
  NetFtSensor sensor(sensor_options(emu, 1e6, 1e6));
  sensor.start();
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  emu.drop_next(5);
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  emu.swap_next_pair();
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  FtSample s;
  ASSERT_TRUE(sensor.read(s)) << sensor.last_error();
  const drivers::NetFtStats stats = sensor.stats();
  // The swapped pair: the later record arrives first (a gap of one), then the earlier one, late:
  // out of order, and no longer missing.
  EXPECT_EQ(stats.dropped, 5);
  EXPECT_EQ(stats.out_of_order, 1);
  EXPECT_EQ(stats.malformed, 0);
}

TEST(NetFtSensorFaults, PacketsLostFor50ms) {
  NetFtEmulator emu(NetFtEmulatorOptions{});
  NetFtOptions o = sensor_options(emu, 1e6, 1e6);
  o.stale_s = 0.01;  // 10 records at 1 kHz: the deploy default
  NetFtSensor sensor(o);
  sensor.start();
  int ticks = 0;
  const auto failed_at = run_loop(
      50,
      [&](int k) {
        if (k == 5) emu.silence_for(0.05);
        FtSample s;
        return sensor.read(s);
      },
      &ticks);
  ASSERT_GE(ticks, 5) << "failed before the fault: " << sensor.last_error();
  ASSERT_LT(ticks, 50) << "50 ms without records went unnoticed";
  const auto start = emu.silence_start();
  ASSERT_TRUE(start.has_value());
  const double latency = seconds_between(*start, failed_at);
  std::printf("F/T lost for 50 ms: reported %.1f ms after the last record: %s\n", latency * 1e3,
              sensor.last_error().c_str());
  // Detectable once stale_s has passed; then reported at the next read.
  EXPECT_LE(latency, o.stale_s + kPeriod + kSlack);
  EXPECT_NE(sensor.last_error().find("stale F/T data"), std::string::npos) << sensor.last_error();
}

}  // namespace
}  // namespace hrcscan::emulator
