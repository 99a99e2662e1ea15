// The tick log and CSV reader: round trip bit for bit; errors name file, line, column.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/io/atomic_file.hpp"
#include "core/io/csv_table.hpp"
#include "core/io/input_error.hpp"
#include "core/log/tick_log.hpp"

namespace hrcscan {
namespace {

std::filesystem::path temp_path(const std::string& name) {
  return std::filesystem::path(testing::TempDir()) / ("hrcscan_" + name);
}

std::string write_temp(const std::string& name, const std::string& text) {
  const auto p = temp_path(name);
  std::ofstream(p) << text;
  return p.string();
}

std::string header() {
  std::string h;
  for (const auto& c : tick_log_input_columns()) h += (h.empty() ? "" : ",") + c;
  return h;
}

std::string row(double t, const std::string& fx = "0", const std::string& button = "1") {
  return std::to_string(t) + ",0.4,0,0.3,0,1,0,0," + fx + ",0,-5,0,0,0,0,0,0,1,0,0,0," + button;
}

TEST(TickLog, RoundTripsBitForBit) {
  ControllerInput in;
  in.t = 0.1 + 0.2;  // not representable in few digits
  in.tcp_RB.p = Vec3(1.0 / 3.0, -2e-17, 0.3);
  in.tcp_RB.q = Quat(0.5, 0.5, -0.5, 0.5);
  in.ft_SS.force = Vec3(-0.123456789012345, 1e300, -5);
  in.haptic.button = true;
  std::stringstream ss;
  TickLogWriter w(ss, {}, false);
  w.write(in, ControllerOutput{});
  const auto p = write_temp("roundtrip.csv", ss.str());
  const auto rows = read_tick_log_inputs(p);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].t, in.t);
  EXPECT_EQ(rows[0].tcp_RB.p, in.tcp_RB.p);
  EXPECT_EQ(rows[0].ft_SS.force, in.ft_SS.force);
  EXPECT_EQ(rows[0].tcp_RB.q.coeffs(), in.tcp_RB.q.coeffs());
  EXPECT_TRUE(rows[0].haptic.button);
  EXPECT_TRUE(rows[0].ft_force_min_SS.array().isNaN().all());  // none reported: none read back
}

// The tick's force extremes (the raw force limit and the touch read them) are the last six
// columns, so a deploy log replays to the same outputs; a log written before them reads NaN.
TEST(TickLog, TheForceExtremesRoundTripAndOldLogsReadNone) {
  ControllerInput in;
  in.t = 0.02;
  in.tcp_RB.q = Quat::Identity();
  in.haptic.q_TB_TT = Quat::Identity();
  in.ft_force_min_SS = Vec3(-1.0 / 3.0, -2.5, -7.125);
  in.ft_force_max_SS = Vec3(0.1 + 0.2, 2.5, -4.0);
  std::stringstream ss;
  TickLogWriter w(ss, {"truth_f"});
  w.extra()[0] = 3.0;
  w.write(in, ControllerOutput{});
  const std::string text = ss.str();
  EXPECT_NE(text.find("tick_skipped,tick_unplayed,fx_min,fy_min,fz_min,fx_max,fy_max,fz_max\n"), std::string::npos);
  const auto rows = parse_tick_log_inputs(text, "log.csv");
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].ft_force_min_SS, in.ft_force_min_SS);
  EXPECT_EQ(rows[0].ft_force_max_SS, in.ft_force_max_SS);
  const auto old = parse_tick_log_inputs(header() + "\n" + row(0.0) + "\n", "old.csv");
  EXPECT_TRUE(old[0].ft_force_min_SS.array().isNaN().all());
  EXPECT_TRUE(old[0].ft_force_max_SS.array().isNaN().all());
}

void expect_error(const std::string& text, const std::string& fragment) {
  const auto p = write_temp("bad.csv", text);
  try {
    read_tick_log_inputs(p);
    FAIL() << "no error for " << fragment;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
  }
}

TEST(TickLog, RejectsBadFiles) {
  expect_error("", "empty file");
  expect_error(header() + "\n", "no data rows");
  expect_error("t,px\n0,1\n", "missing column(s): py");
  expect_error(header() + "\n" + row(0.0) + "\n" + row(0.02, "abc") + "\n",
               ":3: column 'fx': expected a number, got 'abc'");
  expect_error(header() + "\n" + row(0.02) + "\n" + row(0.0) + "\n", ":3: column 't': time must increase");
  expect_error(header() + "\n" + row(0.0, "0", "2") + "\n", "column 'button': expected 0 or 1");
  expect_error(header() + "\n0,1\n", ":2: expected 22 cells, got 2");
}

TEST(AtomicFile, LeavesNothingBehindWithoutCommit) {
  const auto p = temp_path("atomic.txt");
  std::filesystem::remove(p);
  {
    AtomicFile f(p);
    f.stream() << "half";
  }
  EXPECT_FALSE(std::filesystem::exists(p));
  write_file_atomically(p, "whole\n");
  std::ifstream in(p);
  std::string s;
  std::getline(in, s);
  EXPECT_EQ(s, "whole");
  for (const auto& e : std::filesystem::directory_iterator(p.parent_path()))
    EXPECT_EQ(e.path().string().find("atomic.txt.tmp"), std::string::npos);
}

TEST(CsvTable, FormatDoubleRoundTrips) {
  for (double v : {0.1, 1.0 / 3.0, -2.5e-300, 12345678.9}) {
    const CsvTable t = CsvTable::parse("a\n" + format_double(v) + "\n", "x.csv");
    EXPECT_EQ(t.number(0, "a"), v);
  }
}

}  // namespace
}  // namespace hrcscan
