// `hrcscan calibrate` and `hrcscan identify-friction` run as a user runs them:
// files in, a parameters YAML out (or exit 2, one line on stderr, nothing written).

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sys/wait.h>

#include "core/config/parameters_file.hpp"
#include "identification/calibration_samples.hpp"
#include "identification/friction_samples.hpp"
#include "identification/load_model.hpp"
#include "identification/synthetic_data.hpp"
#include "tests/identification/identification_fixtures.hpp"

namespace hrcscan::identification {
namespace {

namespace fs = std::filesystem;

struct CliRun {
  int exit_code = -1;
  std::string out;  ///< stdout
  std::string err;  ///< stderr
};

/// Runs build/bin/hrcscan with `args` (already quoted), capturing stdout and stderr.
CliRun hrcscan(const std::string& args, const fs::path& dir) {
  const fs::path err_file = dir / "stderr.txt";
  const std::string cmd =
      std::string("\"") + HRCSCAN_BINARY_DIR + "/bin/hrcscan\" " + args + " 2>\"" + err_file.string() + "\"";
  CliRun r;
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (pipe == nullptr) return r;
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) r.out.append(buf.data(), n);
  const int status = ::pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(err_file);
  r.err.assign(std::istreambuf_iterator<char>(in), {});
  return r;
}

void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

class IdentificationCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::scratch_dir(::testing::UnitTest::GetInstance()->current_test_info()->name());
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return "\"" + (dir_ / name).string() + "\""; }
  fs::path dir_;
};

TEST_F(IdentificationCli, CalibrateThenIdentifyFrictionEndToEnd) {
  CalibrationSynthesis c;
  c.seed = 77;
  write(dir_ / "S.csv", calibration_samples_csv(synthesize_calibration(c).samples.samples));
  const CliRun cal = hrcscan("calibrate --samples " + path("S.csv") + " --out " + path("load.yaml") + " --json", dir_);
  ASSERT_EQ(cal.exit_code, 0) << cal.err;
  const Parameters p = load_parameters(dir_ / "load.yaml");
  EXPECT_TRUE(testing::within_targets(testing::load_errors(p.load, c.truth)));
  const auto j = nlohmann::json::parse(cal.out);
  EXPECT_DOUBLE_EQ(j["load"]["gravity_n"].get<double>(), p.load.gravity_n);
  EXPECT_EQ(j["calibration"]["method"], "ceres");
  EXPECT_GT(j["calibration"]["std"]["gravity_n"].get<double>(), 0.0);
  EXPECT_FALSE(j.contains("friction"));

  FrictionSynthesis f;
  f.load = c.truth;
  write(dir_ / "F.csv", friction_samples_csv(synthesize_friction(f).samples.samples));
  const CliRun fr = hrcscan("identify-friction --samples " + path("F.csv") + " --load " + path("load.yaml") +
                                " --out " + path("friction.yaml"),
                            dir_);
  ASSERT_EQ(fr.exit_code, 0) << fr.err;
  EXPECT_TRUE(fr.out.empty());  // summary goes to stderr without --json
  EXPECT_NE(fr.err.find("mu_k"), std::string::npos) << fr.err;
  EXPECT_NEAR(load_parameters(dir_ / "friction.yaml").friction.mu_k, f.mu_k, 0.02);

  const CliRun paper = hrcscan("identify-friction --method paper --json --samples " + path("F.csv") + " --load " +
                                   path("load.yaml") + " --out " + path("friction_paper.yaml"),
                               dir_);
  ASSERT_EQ(paper.exit_code, 0) << paper.err;
  EXPECT_EQ(nlohmann::json::parse(paper.out)["friction_identification"]["method"], "paper");
}

TEST_F(IdentificationCli, LeastSquaresMethodWritesTheLoadSection) {
  CalibrationSynthesis c;
  c.outlier_fraction = 0.0;
  write(dir_ / "S.csv", calibration_samples_csv(synthesize_calibration(c).samples.samples));
  const CliRun r = hrcscan("calibrate --method ls --samples " + path("S.csv") + " --out " + path("load.yaml"), dir_);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(testing::within_targets(testing::load_errors(load_parameters(dir_ / "load.yaml").load, c.truth)));
  EXPECT_NE(r.err.find("calibration (ls)"), std::string::npos) << r.err;
}

struct BadCase {
  const char* name;
  std::string csv;
  std::vector<std::string> expected;  ///< substrings of the one-line error
};

TEST_F(IdentificationCli, BadSamplesExitTwoNameTheProblemAndWriteNothing) {
  const std::string h = "qw,qx,qy,qz,fx,fy,fz,tx,ty,tz\n";
  const std::string ok = "1,0,0,0,0,0,4.9,0,0,0\n";
  const std::vector<BadCase> cases = {
      {"missing_column", "qw,qx,qy,qz,fx,fy,fz,tx,ty\n1,0,0,0,0,0,0,0,0\n", {"bad.csv", "tz"}},
      {"non_numeric", h + ok + "1,0,0,0,0,x1,0,0,0,0\n", {"bad.csv:3", "'fy'", "x1"}},
      {"non_unit_quaternion", h + ok + ok + "0.5,0.5,0,0,0,0,0,0,0,0\n", {"bad.csv:4", "quaternion"}},
      {"empty", "", {"bad.csv", "empty"}},
      {"unobservable", h + ok + ok + ok, {"bad.csv", "1 distinct orientation"}},
  };
  for (const auto& c : cases) {
    write(dir_ / "bad.csv", c.csv);
    const CliRun r = hrcscan("calibrate --samples " + path("bad.csv") + " --out " + path("load.yaml"), dir_);
    EXPECT_EQ(r.exit_code, 2) << c.name << ": " << r.err;
    for (const auto& s : c.expected) EXPECT_NE(r.err.find(s), std::string::npos) << c.name << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << c.name << ": " << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "load.yaml")) << c.name;
    for (const auto& e : fs::directory_iterator(dir_))
      EXPECT_EQ(e.path().filename().string().find("load.yaml"), std::string::npos) << e.path();
  }
  const CliRun missing = hrcscan("calibrate --samples " + path("nope.csv") + " --out " + path("load.yaml"), dir_);
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("nope.csv"), std::string::npos) << missing.err;
}

TEST_F(IdentificationCli, UnobservableOrientationsExitTwo) {
  // Turning only about the vertical: G cannot be told from the force bias.
  std::string csv = "qw,qx,qy,qz,fx,fy,fz,tx,ty,tz\n";
  const LoadParameters L = example_load();
  for (int i = 0; i < 8; ++i) {
    const Quat q = Quat(Eigen::AngleAxisd(0.7 * i, Vec3::UnitZ())) * Quat(0, 1, 0, 0);
    csv += calibration_samples_csv({{q, static_reading_SS(L, q)}}).substr(30);
  }
  write(dir_ / "U.csv", csv);
  const CliRun r = hrcscan("calibrate --samples " + path("U.csv") + " --out " + path("load.yaml"), dir_);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("the weight G"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "load.yaml"));
}

TEST_F(IdentificationCli, IdentifyFrictionRejectsBadInput) {
  write(dir_ / "noload.yaml", "gains: {kp: 0.1}\n");
  write(dir_ / "F.csv", "qw,qx,qy,qz,vx,vy,fx,fy,fz,tx,ty,tz\n1,0,0,0,0.01,0,1,0,-3,0,0,0\n");
  CliRun r = hrcscan(
      "identify-friction --samples " + path("F.csv") + " --load " + path("noload.yaml") + " --out " + path("fr.yaml"),
      dir_);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("noload.yaml"), std::string::npos) << r.err;
  write(dir_ / "load.yaml", "load: {gravity_n: 0}\n");
  write(dir_ / "G.csv",
        "qw,qx,qy,qz,vx,vy,fx,fy,fz,tx,ty,tz\n1,0,0,0,0.01,0,1,0,-3,0,0,0\n1,0,0,0,0.01,0,1,?,-3,0,0,0\n");
  r = hrcscan(
      "identify-friction --samples " + path("G.csv") + " --load " + path("load.yaml") + " --out " + path("fr.yaml"),
      dir_);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("G.csv:3"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("'fy'"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "fr.yaml"));
}

TEST_F(IdentificationCli, CollectInTheSimulatorThenIdentify) {
  const CliRun cal =
      hrcscan("collect-calibration --robot sim --poses 8 --settle 0.3 --average 0.2 --out " + path("S.csv"), dir_);
  ASSERT_EQ(cal.exit_code, 0) << cal.err;
  EXPECT_NE(cal.err.find("condition number"), std::string::npos) << cal.err;
  EXPECT_EQ(read_calibration_samples(dir_ / "S.csv").samples.size(), 8u);
  const CliRun fit = hrcscan("calibrate --samples " + path("S.csv") + " --out " + path("load.yaml"), dir_);
  ASSERT_EQ(fit.exit_code, 0) << fit.err;
  const LoadParameters load = load_parameters(dir_ / "load.yaml").load;
  EXPECT_NEAR(load.gravity_n, 0.5 * 9.81, 0.025);  // the URDF's 0.5 kg probe (+ 0.2 g of frame links)

  const CliRun fr =
      hrcscan("collect-friction --robot sim --slide 1 --phantom \"" HRCSCAN_DATA_DIR "/phantoms/belly.yaml\" --load " +
                  path("load.yaml") + " --out " + path("F.csv"),
              dir_);
  ASSERT_EQ(fr.exit_code, 0) << fr.err;
  const CliRun id = hrcscan("identify-friction --json --samples " + path("F.csv") + " --load " + path("load.yaml") +
                                " --out " + path("friction.yaml"),
                            dir_);
  ASSERT_EQ(id.exit_code, 0) << id.err;
  EXPECT_NEAR(nlohmann::json::parse(id.out)["friction"]["mu_k"].get<double>(), 0.6, 0.02);  // belly.yaml's mu

  const CliRun bad = hrcscan("collect-calibration --robot elite --out " + path("X.csv"), dir_);
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("unknown robot 'elite'"), std::string::npos) << bad.err;
  const CliRun few = hrcscan("collect-calibration --robot sim --poses 2 --out " + path("X.csv"), dir_);
  EXPECT_EQ(few.exit_code, 2);
  EXPECT_FALSE(fs::exists(dir_ / "X.csv"));
}

}  // namespace
}  // namespace hrcscan::identification

namespace hrcscan::identification {
namespace {

// hrcscan tune over conditions: bad ranges are one line and exit 2, nothing written; a
// small run writes gains that record the latency and stiffness range they were tuned for.
class TuneCli : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = testing::scratch_dir("TuneCli"); }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(TuneCli, RejectsAReversedLatencyRangeAndRecordsWhatItTunedFor) {
  const std::string scen = std::string(HRCSCAN_DATA_DIR) + "/scenarios/tune_belly.yaml";
  const fs::path out = dir_ / "gains.yaml";
  CliRun bad =
      hrcscan("tune --scenarios \"" + scen + "\" --latency 0.12,0.02 --budget 8 --out \"" + out.string() + "\"", dir_);
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--latency"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(out));
  CliRun ok = hrcscan("tune --scenarios \"" + scen +
                          "\" --latency 0.02,0.04 --stiff 0 --heights 0.005 --seeds 1 "
                          "--budget 8 --duration 5 --no-boundary --validate-seeds 1001 --out \"" +
                          out.string() + "\"",
                      dir_);
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  const Parameters p = load_parameters(out);
  ASSERT_TRUE(p.gains_validated.latency_s.has_value());
  EXPECT_DOUBLE_EQ(p.gains_validated.latency_s->min, 0.02);
  EXPECT_DOUBLE_EQ(p.gains_validated.latency_s->max, 0.04);
  ASSERT_TRUE(p.gains_validated.stiffness_n_per_m.has_value());
  EXPECT_DOUBLE_EQ(p.gains_validated.stiffness_n_per_m->min, 600.0);  // the belly's own k_0
  EXPECT_NE(ok.out.find("@40 ms"), std::string::npos) << ok.out;      // the table's latency columns
}

TEST_F(TuneCli, LatencyPointsTuneOneSetEachAndValidateBetweenThem) {
  const std::string scen = std::string(HRCSCAN_DATA_DIR) + "/scenarios/tune_belly.yaml";
  const fs::path out = dir_ / "schedule.yaml";
  const std::string base = "tune --scenarios \"" + scen +
                           "\" --stiff 0 --heights 0.005 --seeds 1 --budget 8 "
                           "--duration 5 --no-boundary --validate-seeds 1001 --out \"" +
                           out.string() + "\" ";
  for (const std::string& bad : {std::string("--latency-points 0.04,0.02"), std::string("--latency-points 0.02,0.02"),
                                 std::string("--latency-points 0.002"), std::string("--latency-points 0.02,x"),
                                 std::string("--latency-points 0.02,0.04 --latency 0.02,0.04"),
                                 std::string("--latency-points 0.02,0.04 --latency-reference 0.02"),
                                 std::string("--latency-points 0.02,0.04 --schedule-reference 0,1000,1000")}) {
    CliRun r = hrcscan(base + bad, dir_);
    EXPECT_EQ(r.exit_code, 2) << bad << ": " << r.err;
    EXPECT_TRUE(r.err.find("--latency-points") != std::string::npos ||
                r.err.find("--schedule-reference") != std::string::npos)
        << bad << ": " << r.err;
    EXPECT_FALSE(fs::exists(out)) << bad;
  }
  CliRun ok = hrcscan(base + "--latency-points 0.02,0.04 --schedule-reference 0,1000", dir_);
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  const Parameters p = load_parameters(out);
  // The first set for 20 ms with a fixed b, one further set for 40 ms with b on the stiffness.
  EXPECT_DOUBLE_EQ(p.gains.reference_latency_s, 0.02);
  EXPECT_EQ(p.gains.reference_stiffness_n_per_m, 0.0);
  ASSERT_EQ(p.gains.by_latency_count, 1);
  EXPECT_DOUBLE_EQ(p.gains.by_latency[0].reference_latency_s, 0.04);
  EXPECT_EQ(p.gains.by_latency[0].reference_stiffness_n_per_m, 1000.0);
  ASSERT_TRUE(p.gains_validated.latency_s.has_value());
  EXPECT_DOUBLE_EQ(p.gains_validated.latency_s->min, 0.02);
  EXPECT_LE(p.gains_validated.latency_s->max, 0.04);
  // Validated at the points and halfway between them; a convergence record per set.
  for (const char* column : {"@20 ms", "@30 ms", "@40 ms"}) EXPECT_NE(ok.out.find(column), std::string::npos) << ok.out;
  EXPECT_NE(ok.out.find("from 40 ms: kp"), std::string::npos) << ok.out;
  EXPECT_TRUE(fs::exists(dir_ / "schedule.yaml.20ms.convergence.csv"));
  EXPECT_TRUE(fs::exists(dir_ / "schedule.yaml.40ms.convergence.csv"));
  std::ifstream in(out);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("# Validation on seeds not used for tuning"), std::string::npos) << text;
  EXPECT_NE(text.find("by_latency:"), std::string::npos) << text;
}

TEST_F(TuneCli, ASingleSetsMarginIsReportedAtTheHighestLatencyItIsConstrainedAt) {
  // One set over 20-60 ms: the search constrains its margin behind 60 ms, the worst of the
  // range, and the header reports it there (it had reported it behind 20 ms).
  const std::string scen = std::string(HRCSCAN_DATA_DIR) + "/scenarios/tune_belly.yaml";
  const fs::path out = dir_ / "single.yaml";
  CliRun ok = hrcscan("tune --scenarios \"" + scen +
                          "\" --latency 0.02,0.06 --min-gain-margin 2 --stiff 0 --heights 0.005 --seeds 1 --budget 8 "
                          "--duration 5 --no-boundary --validate-seeds 1001 --out \"" +
                          out.string() + "\"",
                      dir_);
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  std::ifstream in(out);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto at = text.find("# Computed: gain margin ");
  ASSERT_NE(at, std::string::npos) << text;
  EXPECT_NE(text.find("behind 0.06 s over", at), std::string::npos) << text;
  if (ok.err.find("no evaluated gain set met") == std::string::npos) {
    EXPECT_GE(std::stod(text.substr(at + std::string("# Computed: gain margin ").size())), 2.0) << text;
  }
}

TEST_F(TuneCli, AMarginConstraintAndTheSpeedChannelReachTheGainsFile) {
  // Through the speed channel at a 20 ms delay (chosen by 40 ms: the delay + one period), on an
  // undamped belly too, with a computed gain margin of at least 2 a constraint of the search.
  const std::string scen = std::string(HRCSCAN_DATA_DIR) + "/scenarios/tune_belly.yaml";
  const fs::path out = dir_ / "speed.yaml";
  CliRun ok = hrcscan("tune --scenarios \"" + scen +
                          "\" --channel speed --latency-points 0.02 --damping own,0 --min-gain-margin 2 --stiff 0 "
                          "--heights 0.005 --seeds 1 --budget 10 --duration 5 --no-boundary --validate-seeds 1001 "
                          "--out \"" +
                          out.string() + "\"",
                      dir_);
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  const Parameters p = load_parameters(out);
  EXPECT_EQ(p.gains_validated.command_channel, "speed");
  EXPECT_DOUBLE_EQ(p.gains.reference_latency_s, 0.04);
  if (p.gains_validated.latency_s) {
    EXPECT_DOUBLE_EQ(p.gains_validated.latency_s->min, 0.04);
  }
  EXPECT_NE(ok.out.find("c 0 N·s/m"), std::string::npos) << ok.out;  // the undamped variant ran
  std::ifstream in(out);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("# Through the speed channel"), std::string::npos) << text;
  EXPECT_NE(text.find("# Constraint: a computed gain margin >= 2"), std::string::npos) << text;
  // The margin the header computes for the tuned set meets the constraint (unless no evaluated
  // set did, which the tune warns about).
  const auto at = text.find("# Computed: gain margin ");
  ASSERT_NE(at, std::string::npos) << text;
  const double gm = std::stod(text.substr(at + std::string("# Computed: gain margin ").size()));
  if (ok.err.find("no evaluated gain set met") == std::string::npos) {
    EXPECT_GE(gm, 2.0) << text;
  }
  // A damping list that is not one is refused, nothing written.
  fs::remove(out);
  CliRun bad =
      hrcscan("tune --scenarios \"" + scen + "\" --damping soft --budget 8 --out \"" + out.string() + "\"", dir_);
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--damping"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace hrcscan::identification
