// The live view's pure parts: a ring record -> sample -> JSON, the counters, the
// lateness p99, the token file and its constant-time check, ADDR:PORT, a log.csv.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/io/input_error.hpp"
#include "experiments/live/live_endpoint.hpp"
#include "experiments/live/live_frame.hpp"
#include "experiments/live/live_log.hpp"
#include "experiments/live/live_token.hpp"

namespace hrcscan::live {
namespace {

std::filesystem::path temp_file(const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::temp_directory_path() / ("hrcscan_live_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / name) << text;
  return dir / name;
}

TickRecord stopped_record() {
  TickRecord r;
  r.index = 41;
  r.in.t = 0.82;
  r.in.tcp_RB.p = Vec3(0.45, -0.02, 0.26);
  r.in.haptic.button = true;
  r.out.cmd_RB.p = Vec3(0.451, -0.021, 0.259);
  r.out.cmd_RB.q = Quat(Eigen::AngleAxisd(0.1, Vec3::UnitX()));
  r.out.external_SS.force.z() = -8.25;
  r.out.desired_force_n = -5.0;
  r.out.in_contact = true;
  r.out.safety = SafetyReason::kForceLimit;
  r.out.safety_value = 8.25;
  r.timing.lateness_s = 0.0004;
  return r;
}

TEST(LiveSample, FromRecordCarriesWhatThePageShows) {
  const LiveSample s = sample_from_record(stopped_record());
  EXPECT_EQ(s.index, 41u);
  EXPECT_DOUBLE_EQ(s.t, 0.82);
  EXPECT_DOUBLE_EQ(s.f_ez, -8.25);
  EXPECT_DOUBLE_EQ(s.f_d, -5.0);
  EXPECT_EQ(s.contact, 1);
  EXPECT_TRUE(s.clutch);
  EXPECT_DOUBLE_EQ(s.x, 0.45);
  EXPECT_DOUBLE_EQ(s.cmd_y, -0.021);
  EXPECT_EQ(s.safety, "force_limit");
  EXPECT_EQ(s.safety_unit, "N");
  EXPECT_DOUBLE_EQ(s.safety_value, 8.25);
  // No truth in the record: the commanded turn (0.1 rad about X between measured and commanded Z).
  EXPECT_FALSE(s.angle_is_truth);
  EXPECT_NEAR(s.angle_deg, 0.1 * 180.0 / M_PI, 1e-9);
}

TEST(LiveSample, TruthAngleWinsWhenTheRecordHasIt) {
  TickRecord r = stopped_record();
  r.normal_angle_rad = 0.05;
  const LiveSample s = sample_from_record(r);
  EXPECT_TRUE(s.angle_is_truth);
  EXPECT_NEAR(s.angle_deg, 0.05 * 180.0 / M_PI, 1e-12);
}

TEST(LiveFrame, JsonParsesBackToTheSamplesAndCounters) {
  TickRecord ok = stopped_record();
  ok.out.safety = SafetyReason::kOk;
  ok.out.safety_value = std::nan("");
  ok.index = 40;
  LiveCounters c;
  c.ticks = 42;
  c.lateness_p99_s = 0.0012;
  c.view_missed = 3;  // F/T and haptic counters not reported: null
  const std::string event = sse_event({sample_from_record(ok), sample_from_record(stopped_record())}, c);
  ASSERT_EQ(event.rfind("data: ", 0), 0u);
  ASSERT_EQ(event.substr(event.size() - 2), "\n\n");
  const auto j = nlohmann::json::parse(event.substr(6));
  ASSERT_EQ(j["records"].size(), 2u);
  EXPECT_EQ(j["records"][0]["i"], 40);
  EXPECT_EQ(j["records"][0]["safety"], "ok");
  EXPECT_TRUE(j["records"][0]["safety_value"].is_null());
  EXPECT_EQ(j["records"][1]["safety"], "force_limit");
  EXPECT_DOUBLE_EQ(j["records"][1]["f_ez"].get<double>(), -8.25);
  EXPECT_DOUBLE_EQ(j["records"][1]["safety_value"].get<double>(), 8.25);
  EXPECT_EQ(j["records"][1]["contact"], 1);
  EXPECT_EQ(j["records"][1]["clutch"], 1);
  EXPECT_EQ(j["records"][1]["angle_src"], "commanded");
  EXPECT_EQ(j["counters"]["ticks"], 42);
  EXPECT_DOUBLE_EQ(j["counters"]["lateness_p99_s"].get<double>(), 0.0012);
  EXPECT_TRUE(j["counters"]["ft_records_dropped"].is_null());
  EXPECT_TRUE(j["counters"]["haptic_packets_lost"].is_null());
  EXPECT_EQ(j["counters"]["view_missed"], 3);
}

TEST(LatenessWindow, P99IsTheNearestRankOfTheLastValues) {
  LatenessWindow w(100);
  EXPECT_TRUE(std::isnan(w.p99()));
  for (int i = 1; i <= 100; ++i) w.push(i * 1e-3);
  EXPECT_DOUBLE_EQ(w.p99(), 0.099);
  for (int i = 0; i < 100; ++i) w.push(0.5e-3);  // the old values leave the window
  EXPECT_DOUBLE_EQ(w.p99(), 0.5e-3);
}

TEST(LiveToken, EqualOnlyForTheSameNonEmptyToken) {
  EXPECT_TRUE(token_equal("abcdefghijklmnop", "abcdefghijklmnop"));
  EXPECT_FALSE(token_equal("abcdefghijklmnop", "abcdefghijklmnoq"));
  EXPECT_FALSE(token_equal("abcdefghijklmnop", "abcdefghijklmno"));
  EXPECT_FALSE(token_equal("abcdefghijklmnop", "abcdefghijklmnopq"));
  EXPECT_FALSE(token_equal("abcdefghijklmnop", ""));
  EXPECT_FALSE(token_equal("", ""));
}

TEST(LiveToken, BearerHeader) {
  EXPECT_EQ(bearer_token("Bearer s3cr3t-token"), "s3cr3t-token");
  EXPECT_EQ(bearer_token("bearer  s3cr3t "), "s3cr3t");
  EXPECT_EQ(bearer_token("Basic dXNlcjpwYXNz"), "");
  EXPECT_EQ(bearer_token("Bearer"), "");
}

TEST(LiveToken, FileIsReadTrimmedAndCheckedNamingTheFile) {
  EXPECT_EQ(read_token_file(temp_file("good", "  0123456789abcdef_XYZ\n")), "0123456789abcdef_XYZ");
  const auto expect_error = [](const std::filesystem::path& p, const std::string& what) {
    try {
      read_token_file(p);
      FAIL() << "no error for " << p;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(p.string()), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  expect_error("/nonexistent/token", "no such token file");
  expect_error(temp_file("empty", "\n"), "empty");
  expect_error(temp_file("short", "abc\n"), "shorter than 16");
  expect_error(temp_file("bad", "0123456789abcdef&x=1\n"), "may hold only");
}

TEST(LiveEndpoint, ParsesAddressAndPortAndKnowsTheLoopback) {
  const LiveEndpoint e = parse_live_endpoint("0.0.0.0:9000");
  EXPECT_EQ(e.host, "0.0.0.0");
  EXPECT_EQ(e.port, 9000);
  EXPECT_EQ(parse_live_endpoint(kDefaultLiveEndpoint).text(), "127.0.0.1:8088");
  for (const char* bad : {"8088", ":8088", "127.0.0.1:", "127.0.0.1:http", "127.0.0.1:70000", "example.org:80"})
    EXPECT_THROW(parse_live_endpoint(bad), InputError) << bad;
  EXPECT_TRUE(is_loopback("127.0.0.1"));
  EXPECT_TRUE(is_loopback("127.1.2.3"));
  EXPECT_TRUE(is_loopback("localhost"));
  EXPECT_FALSE(is_loopback("0.0.0.0"));
  EXPECT_FALSE(is_loopback("192.168.1.10"));
}

TEST(LiveLog, ReadsTheSamplesOfAShippedLogAndNamesAMissingColumn) {
  const auto log = temp_file("log.csv",
                             "t,px,py,pz,qw,qx,qy,qz,cmd_px,cmd_py,cmd_qw,cmd_qx,cmd_qy,cmd_qz,fez,fd,safety,"
                             "safety_value,button,true_contact,normal_angle_deg,tick_late_s\n"
                             "0.02,0.4,0.1,0.2,1,0,0,0,0.41,0.11,1,0,0,0,-4.5,-5,ok,nan,0,1,2.5,0.001\n"
                             "0.04,0.4,0.1,0.2,1,0,0,0,0.41,0.11,1,0,0,0,-9.5,-5,force_limit,9.5,1,1,2.6,0.002\n");
  const auto samples = read_log_samples(log);
  ASSERT_EQ(samples.size(), 2u);
  EXPECT_DOUBLE_EQ(samples[1].f_ez, -9.5);
  EXPECT_EQ(samples[1].safety, "force_limit");
  EXPECT_EQ(samples[1].safety_unit, "N");
  EXPECT_DOUBLE_EQ(samples[1].safety_value, 9.5);
  EXPECT_TRUE(samples[1].clutch);
  EXPECT_EQ(samples[0].contact, 1);
  EXPECT_TRUE(samples[0].angle_is_truth);
  EXPECT_DOUBLE_EQ(samples[0].angle_deg, 2.5);
  EXPECT_EQ(log_counters(samples).ticks, 2);
  EXPECT_DOUBLE_EQ(log_counters(samples).lateness_p99_s, 0.002);
  try {
    read_log_samples(temp_file("nofez.csv", "t,px\n0,0\n"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("fez"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hrcscan::live
