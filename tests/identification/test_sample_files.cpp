// Calibration and friction sample files: round trip and every bad-input error
// names the file, the row (line) and the column.

#include <gtest/gtest.h>

#include <fstream>

#include "core/io/input_error.hpp"
#include "identification/calibration_samples.hpp"
#include "identification/friction_samples.hpp"
#include "identification/synthetic_data.hpp"
#include "identification_fixtures.hpp"

namespace hrcscan::identification {
namespace {

std::string error_of(const std::string& text) {
  try {
    parse_calibration_samples(text, "S.csv");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

const char* kHeader = "qw,qx,qy,qz,fx,fy,fz,tx,ty,tz\n";

TEST(CalibrationSamplesFile, RoundTripsBitIdentically) {
  CalibrationSynthesis o;
  o.samples = 20;
  const auto syn = synthesize_calibration(o);
  const auto back = parse_calibration_samples(calibration_samples_csv(syn.samples.samples), "x.csv");
  ASSERT_EQ(back.samples.size(), syn.samples.samples.size());
  for (std::size_t i = 0; i < back.samples.size(); ++i) {
    // Normalising a unit quaternion read back may move it by an ulp; the reading must be exact.
    EXPECT_NEAR(back.samples[i].q_RB_SS.angularDistance(syn.samples.samples[i].q_RB_SS), 0.0, 1e-12);
    EXPECT_EQ(back.samples[i].ft_SS.force, syn.samples.samples[i].ft_SS.force);
    EXPECT_EQ(back.samples[i].ft_SS.torque, syn.samples.samples[i].ft_SS.torque);
  }
}

TEST(CalibrationSamplesFile, ColumnOrderIsFreeAndExtraColumnsAreIgnored) {
  const auto s = parse_calibration_samples("t,tz,ty,tx,fz,fy,fx,qz,qy,qx,qw\n0,6,5,4,3,2,1,0,0,0,1\n", "S.csv");
  ASSERT_EQ(s.samples.size(), 1u);
  EXPECT_EQ(s.samples[0].ft_SS.force, Vec3(1, 2, 3));
  EXPECT_EQ(s.samples[0].ft_SS.torque, Vec3(4, 5, 6));
}

TEST(CalibrationSamplesFile, NearlyUnitQuaternionIsNormalised) {
  const auto s = parse_calibration_samples(std::string(kHeader) + "1.0008,0,0,0,0,0,0,0,0,0\n", "S.csv");
  EXPECT_NEAR(s.samples[0].q_RB_SS.norm(), 1.0, 1e-15);
}

TEST(CalibrationSamplesFile, NonUnitQuaternionNamesTheRow) {
  const std::string e = error_of(std::string(kHeader) + "1,0,0,0,0,0,0,0,0,0\n0.9,0,0,0,0,0,0,0,0,0\n");
  EXPECT_NE(e.find("S.csv:3"), std::string::npos) << e;
  EXPECT_NE(e.find("qw,qx,qy,qz"), std::string::npos) << e;
  EXPECT_NE(e.find("0.9"), std::string::npos) << e;
}

TEST(CalibrationSamplesFile, NonNumericCellNamesFileRowAndColumn) {
  const std::string e = error_of(std::string(kHeader) + "1,0,0,0,0,0,0,0,0,0\n1,0,0,0,0,abc,0,0,0,0\n");
  EXPECT_NE(e.find("S.csv:3"), std::string::npos) << e;
  EXPECT_NE(e.find("'fy'"), std::string::npos) << e;
  EXPECT_NE(e.find("abc"), std::string::npos) << e;
}

TEST(CalibrationSamplesFile, NonFiniteCellIsRejected) {
  const std::string e = error_of(std::string(kHeader) + "1,0,0,0,0,0,nan,0,0,0\n");
  EXPECT_NE(e.find("S.csv:2"), std::string::npos) << e;
  EXPECT_NE(e.find("'fz'"), std::string::npos) << e;
}

TEST(CalibrationSamplesFile, MissingColumnIsNamed) {
  const std::string e = error_of("qw,qx,qy,qz,fx,fy,fz,tx,ty\n1,0,0,0,0,0,0,0,0\n");
  EXPECT_NE(e.find("S.csv"), std::string::npos) << e;
  EXPECT_NE(e.find("tz"), std::string::npos) << e;
}

TEST(CalibrationSamplesFile, EmptyFileAndHeaderOnlyAreErrors) {
  EXPECT_NE(error_of("").find("S.csv"), std::string::npos);
  EXPECT_NE(error_of("").find("empty"), std::string::npos);
  EXPECT_NE(error_of(kHeader).find("no data rows"), std::string::npos);
}

TEST(CalibrationSamplesFile, RaggedRowNamesTheLine) {
  EXPECT_NE(error_of(std::string(kHeader) + "1,0,0,0,0,0\n").find("S.csv:2"), std::string::npos);
}

TEST(CalibrationSamplesFile, MissingFileIsAnInputError) {
  EXPECT_THROW(read_calibration_samples("/nonexistent/S.csv"), InputError);
}

TEST(FrictionSamplesFile, RoundTripsAndReportsBadCells) {
  FrictionSynthesis o;
  o.samples = 10;
  const auto syn = synthesize_friction(o);
  const auto dir = testing::scratch_dir("friction_file");
  { std::ofstream(dir / "F.csv") << friction_samples_csv(syn.samples.samples); }
  const auto back = read_friction_samples(dir / "F.csv");
  ASSERT_EQ(back.samples.size(), 10u);
  for (std::size_t i = 0; i < 10; ++i) {
    EXPECT_EQ(back.samples[i].v_RE, syn.samples.samples[i].v_RE);
    EXPECT_EQ(back.samples[i].ft_SS.force, syn.samples.samples[i].ft_SS.force);
  }
  try {
    parse_friction_samples("qw,qx,qy,qz,vx,vy,fx,fy,fz,tx,ty,tz\n1,0,0,0,fast,0,0,0,0,0,0,0\n", "F.csv");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("F.csv:2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("'vx'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_friction_samples("qw,qx,qy,qz,fx,fy,fz,tx,ty,tz\n1,0,0,0,0,0,0,0,0,0\n", "F.csv"), InputError);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace hrcscan::identification
