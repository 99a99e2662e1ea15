// The ATI Net F/T driver's integrity checks against the Net F/T emulator
// (ctest labels `emulator` and `faults`): data frozen behind a live RDT stream
// (ft_sequence stuck), a sequence restart (a sensor reboot), a nonzero status
// word — each reported with its own name within a few control periods — and
// the configuration page at start: agreeing counts per unit start, disagreeing
// ones refuse naming both, a malformed page is a named error (never a crash),
// no page at all is a note.

#include <gtest/gtest.h>

#include <cstdio>

#include "core/drivers/netft_config_page.hpp"
#include "core/drivers/netft_sensor.hpp"
#include "tests/emulator/emulator_test_support.hpp"
#include "tests/emulator/netft_emulator.hpp"

namespace hrcscan::emulator {
namespace {

using namespace testing;
using drivers::NetFtOptions;
using drivers::NetFtSensor;

NetFtOptions sensor_options(const NetFtEmulator& emu) {
  NetFtOptions o;
  o.address = "127.0.0.1";
  o.port = emu.port();
  o.local_address = "127.0.0.1";
  o.stale_s = 0.02;
  o.config_port = emu.config_port();
  return o;
}

/// Streams, runs `fault` at tick 5, reads every 20 ms until the driver fails; returns
/// the control periods from the fault to the failing read.
int ticks_to_report(NetFtEmulator& /*emu*/, NetFtSensor& sensor, const std::function<void()>& fault) {
  int ticks = 0;
  run_loop(
      60,
      [&](int k) {
        if (k == 5) fault();
        FtSample s;
        return sensor.read(s);
      },
      &ticks);
  EXPECT_GE(ticks, 5) << "failed before the fault: " << sensor.last_error();
  EXPECT_LT(ticks, 60) << "the fault went unnoticed";
  std::printf("| %-28s | %2d ticks | %s\n", ::testing::UnitTest::GetInstance()->current_test_info()->name(), ticks - 5,
              sensor.last_error().c_str());
  return ticks - 5;
}

TEST(NetFtIntegrity, DataFrozenBehindALiveStream) {
  NetFtEmulator emu(NetFtEmulatorOptions{});
  NetFtSensor sensor(sensor_options(emu));
  sensor.start();
  const int ticks = ticks_to_report(emu, sensor, [&] { emu.freeze_data(); });
  EXPECT_LE(ticks, 3);  // stale_s (1 period) then the next read
  EXPECT_NE(sensor.last_error().find("frozen F/T data: ft_sequence"), std::string::npos) << sensor.last_error();
  EXPECT_GT(emu.records_sent(), 0);
}

TEST(NetFtIntegrity, SequenceRestartIsNamed) {
  NetFtEmulator emu(NetFtEmulatorOptions{});
  NetFtSensor sensor(sensor_options(emu));
  sensor.start();
  const int ticks = ticks_to_report(emu, sensor, [&] { emu.restart_sequence(); });
  EXPECT_LE(ticks, 2);
  EXPECT_NE(sensor.last_error().find("F/T sequence restarted"), std::string::npos) << sensor.last_error();
  EXPECT_EQ(sensor.last_error().find("stale"), std::string::npos) << sensor.last_error();
}

TEST(NetFtIntegrity, ErrorStatusBitsStop) {
  NetFtEmulator emu(NetFtEmulatorOptions{});
  NetFtSensor sensor(sensor_options(emu));
  sensor.start();
  const int ticks = ticks_to_report(emu, sensor, [&] { emu.set_status(0x80000000u | 0x20u); });
  EXPECT_LE(ticks, 2);
  EXPECT_NE(sensor.last_error().find("status 0x80000020, error bit 31"), std::string::npos) << sensor.last_error();
}

TEST(NetFtIntegrity, AnyNonzeroStatusStops) {
  NetFtEmulator emu(NetFtEmulatorOptions{});
  NetFtSensor sensor(sensor_options(emu));
  sensor.start();
  ticks_to_report(emu, sensor, [&] { emu.set_status(0x00010000u); });
  EXPECT_NE(sensor.last_error().find("status 0x00010000"), std::string::npos) << sensor.last_error();
}

TEST(NetFtConfigPage, AgreeingCountsStartAndSayThatTheyAgree) {
  NetFtEmulatorOptions eo;
  eo.counts_per_force = 1e6;
  eo.counts_per_torque = 1e3;
  NetFtEmulator emu(eo);
  NetFtOptions o = sensor_options(emu);
  o.counts_per_force = 1e6;
  o.counts_per_torque = 1e3;
  NetFtSensor sensor(o);
  ASSERT_NO_THROW(sensor.start());
  EXPECT_EQ(emu.config_requests(), 1);
  EXPECT_NE(sensor.config_note().find("agree"), std::string::npos) << sensor.config_note();
}

TEST(NetFtConfigPage, DisagreeingCountsRefuseNamingBoth) {
  NetFtEmulatorOptions eo;
  eo.config_counts_per_force = 1'000'000;
  eo.config_counts_per_torque = 1'000'000;
  NetFtEmulator emu(eo);
  NetFtOptions o = sensor_options(emu);
  o.counts_per_force = 500'000;  // the wrong calibration's scale: every force doubled
  NetFtSensor sensor(o);
  try {
    sensor.start();
    FAIL() << "started with counts per force that disagree with the sensor";
  } catch (const drivers::DriverError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("counts_per_force 500000 here vs cfgcpf 1000000 there"), std::string::npos) << what;
  }
  EXPECT_EQ(emu.start_requests(), 0);  // refused before streaming
}

void expect_malformed(const std::string& reply, const std::string& why) {
  NetFtEmulatorOptions eo;
  eo.config_reply = reply;
  NetFtEmulator emu(eo);
  NetFtSensor sensor(sensor_options(emu));
  try {
    sensor.start();
    ADD_FAILURE() << "accepted the configuration page " << reply;
  } catch (const drivers::DriverError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("malformed configuration page"), std::string::npos) << what;
    EXPECT_NE(what.find(why), std::string::npos) << what;
  }
}

TEST(NetFtConfigPage, AMalformedPageIsANamedError) {
  expect_malformed("garbage\r\n", "not an HTTP reply");
  expect_malformed("HTTP/1.0 404 Not Found\r\n\r\n", "HTTP status 404");
  expect_malformed("HTTP/1.0 200 OK\r\n\r\n<netft><cfgcpt>1000000</cfgcpt></netft>", "no <cfgcpf>");
  expect_malformed("HTTP/1.0 200 OK\r\n\r\n<netft><cfgcpf>lots</cfgcpf><cfgcpt>1</cfgcpt></netft>",
                   "<cfgcpf> is 'lots'");
  expect_malformed("HTTP/1.0 200 OK\r\n\r\n<netft><cfgcpf>-5</cfgcpf><cfgcpt>1</cfgcpt></netft>", "positive");
  expect_malformed("HTTP/1.0 200 OK\r\n\r\n<netft><cfgcpf>1000000</cfgcpf><cfgcpt>1e6", "no <cfgcpt>");
  expect_malformed("HTTP/1.0 200 OK", "without a header end");
}

TEST(NetFtConfigPage, ForceUnitsOtherThanNewtonRefuse) {
  NetFtEmulatorOptions eo;
  eo.config_reply =
      "HTTP/1.0 200 OK\r\n\r\n<netft><scfgfu>lbf</scfgfu><scfgtu>lbf-in</scfgtu><cfgcpf>1000000</cfgcpf>"
      "<cfgcpt>1000000</cfgcpt></netft>";
  NetFtEmulator emu(eo);
  NetFtSensor sensor(sensor_options(emu));
  try {
    sensor.start();
    FAIL() << "accepted forces in lbf";
  } catch (const drivers::DriverError& e) {
    EXPECT_NE(std::string(e.what()).find("'lbf'"), std::string::npos) << e.what();
  }
}

TEST(NetFtConfigPage, NoPageIsANoteNotAStop) {
  NetFtEmulatorOptions eo;
  eo.serve_config = false;
  NetFtEmulator emu(eo);
  NetFtOptions o = sensor_options(emu);
  {
    drivers::Socket probe = drivers::tcp_listen("127.0.0.1", 0);  // a port nothing listens on afterwards
    o.config_port = drivers::local_port(probe);
  }
  NetFtSensor sensor(o);
  ASSERT_NO_THROW(sensor.start());
  EXPECT_NE(sensor.config_note().find("did not answer"), std::string::npos) << sensor.config_note();
  FtSample s;
  std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_TRUE(sensor.read(s)) << sensor.last_error();
}

TEST(NetFtConfigPage, ParsesTheSensorsFields) {
  drivers::NetFtConfiguration c;
  std::string error;
  ASSERT_TRUE(drivers::parse_netft_configuration(
      "<?xml version=\"1.0\"?><netft><scfgfu>N</scfgfu><scfgtu>Nm</scfgtu><cfgcpf> 1000000 </cfgcpf>"
      "<cfgcpt>1000</cfgcpt></netft>",
      c, error))
      << error;
  EXPECT_DOUBLE_EQ(c.counts_per_force, 1e6);
  EXPECT_DOUBLE_EQ(c.counts_per_torque, 1e3);
  EXPECT_EQ(c.force_unit, "N");
  EXPECT_EQ(c.torque_unit, "Nm");
  EXPECT_FALSE(drivers::parse_netft_configuration("", c, error));
  EXPECT_FALSE(drivers::parse_netft_configuration("<cfgcpf>1e6</cfgcpf><cfgcpt>inf</cfgcpt>", c, error));
}

}  // namespace
}  // namespace hrcscan::emulator
