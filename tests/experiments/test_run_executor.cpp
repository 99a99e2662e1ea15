// What a cluster task sends back and what it is sent: a run trace through its file
// bit for bit, and a run rebuilt from its recipe giving the same trace as the job
// it was written from (the Slurm executor's same-seed-same-gains rests on both).

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>

#include "core/io/atomic_file.hpp"
#include "core/io/input_error.hpp"
#include "experiments/study/run_conditions.hpp"
#include "experiments/exec/run_executor.hpp"
#include "experiments/exec/run_recipe.hpp"
#include "experiments/run/run_trace_file.hpp"
#include "sim/physics_engine.hpp"

namespace hrcscan::experiments {
namespace {

const std::string kData = HRCSCAN_DATA_DIR;
const std::filesystem::path kDir = std::filesystem::path(HRCSCAN_BINARY_DIR) / "test_run_executor";

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  // memcmp of an empty vector's null data() is UB even for 0 bytes.
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

void expect_same_trace(const RunTrace& a, const RunTrace& b) {
  EXPECT_TRUE(same_bits(a.t_s, b.t_s));
  EXPECT_TRUE(same_bits(a.f_ez_n, b.f_ez_n));
  EXPECT_TRUE(same_bits(a.f_d_n, b.f_d_n));
  EXPECT_TRUE(same_bits(a.true_normal_n, b.true_normal_n));
  EXPECT_TRUE(same_bits(a.contact, b.contact));
  EXPECT_TRUE(same_bits(a.angle_rad, b.angle_rad));
  EXPECT_EQ(a.safety_ok, b.safety_ok);
  EXPECT_TRUE(same_bits(a.x_m, b.x_m));
  EXPECT_TRUE(same_bits(a.y_m, b.y_m));
  EXPECT_TRUE(same_bits(a.z_m, b.z_m));
  EXPECT_TRUE(same_bits(a.gap_m, b.gap_m));
}

TEST(RunTraceFile, RoundTripsEveryColumnBitForBitNaNIncluded) {
  RunTrace t;
  for (int i = 0; i < 50; ++i) {
    t.push(0.02 * i, -5.0 + 1e-17 * i, -5.0, 0.1 * i, i % 2, i == 3 ? std::nan("") : 0.01 * i, i != 7);
    t.push_position(0.1 / 3.0, -1e-300, 1e300);
  }
  t.wall_time_s = 0.123456789;
  std::filesystem::create_directories(kDir);
  const auto path = kDir / "t.trace";
  write_file_atomically(path, run_trace_bytes(t));
  const RunTrace r = read_run_trace(path);
  expect_same_trace(t, r);
  EXPECT_TRUE(r.gap_m.empty());
  EXPECT_TRUE(std::isnan(r.angle_rad[3]));
  EXPECT_EQ(r.wall_time_s, t.wall_time_s);
  EXPECT_EQ(summary_json(summarize(r)).dump(), summary_json(summarize(t)).dump());  // the summary is rebuilt exactly
}

TEST(RunTraceFile, TruncatedOrForeignFileIsAnInputErrorNamingIt) {
  RunTrace t;
  t.push(0.0, -1.0, -5.0, 0.0, 0.0, 0.0, true);
  std::filesystem::create_directories(kDir);
  const std::string bytes = run_trace_bytes(t);
  const auto cut = kDir / "cut.trace", foreign = kDir / "foreign.trace";
  write_file_atomically(cut, bytes.substr(0, bytes.size() - 3));
  write_file_atomically(foreign, "t,f\n0,1\n");
  try {
    read_run_trace(cut);
    FAIL() << "a truncated trace was read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cut.trace: truncated run trace"), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_run_trace(foreign), InputError);
  EXPECT_THROW(read_run_trace(kDir / "none.trace"), InputError);
}

TEST(RunRecipe, RebuiltJobRunsBitIdenticalToTheConditionedOne) {
  RunConditions c;
  c.lookahead_s = {0.06};
  c.stiffness_n_per_m = {3000.0};
  c.start_height_m = {0.01};
  c.contact_damping_ns_per_m = {0.0};  // an undamped spring travels too
  c.duration_after_contact_s = 5.0;
  const auto variants = expand_conditions({load_scenario(kData + "/scenarios/tune_belly.yaml")}, c);
  ASSERT_EQ(variants.size(), 1u);
  EXPECT_EQ(variants[0].scenario.world.phantom.damping_ns_per_m, 0.0);
  RunJob job{variants[0].scenario, true, ForceGains{0.5, 2.0, 0.0, 800.0, 1000.0, 0.06}};
  job.gains.by_latency[0] = GainSet{0.4, 1.0, 0.01, 900.0, 1000.0, 0.1};  // a latency schedule travels too
  job.gains.by_latency_count = 1;
  job.scenario.world.seed = 9;
  job.scenario.world.timing.jitter_s = 0.001;
  job.scenario.world.stroke_start_s = 1.5;  // a still hand for a while (tune's stability boundary)

  const RunJob back = job_from_recipe(nlohmann::json::parse(run_recipe(job).dump()));
  EXPECT_EQ(back.scenario.world.seed, 9u);
  EXPECT_EQ(back.scenario.world.timing.lookahead_s, 0.06);
  EXPECT_EQ(back.scenario.world.stiffness_override_n_per_m, 3000.0);
  EXPECT_EQ(back.scenario.world.phantom.damping_ns_per_m, 0.0);
  EXPECT_EQ(back.scenario.duration_s, job.scenario.duration_s);
  EXPECT_EQ(back.scenario.world.stroke_start_s, 1.5);
  EXPECT_EQ(back.gains.reference_stiffness_n_per_m, 1000.0);
  EXPECT_EQ(back.gains.reference_latency_s, 0.06);
  ASSERT_EQ(back.gains.by_latency_count, 1);
  EXPECT_EQ(back.gains.by_latency[0].damping_ns_per_m, 900.0);
  EXPECT_EQ(back.gains.by_latency[0].kd, 0.01);
  EXPECT_EQ(back.gains.by_latency[0].reference_latency_s, 0.1);

  LocalExecutor local(2);
  const auto runs = local.run({job, back});
  ASSERT_EQ(runs.size(), 2u);
  ASSERT_GT(runs[0].trace.size(), 100u);
  expect_same_trace(runs[0].trace, runs[1].trace);
  EXPECT_EQ(runs[0].summary.steady_rms_error_n, runs[1].summary.steady_rms_error_n);
  EXPECT_EQ(runs[0].summary.first_contact_peak_n, runs[1].summary.first_contact_peak_n);
}

TEST(RunRecipe, ScenarioWithoutAFileCannotBeSentAndABadRecipeNamesItsKey) {
  RunJob job;
  job.scenario.name = "inline";
  EXPECT_THROW(run_recipe(job), std::invalid_argument);
  RunJob plain;
  plain.scenario = load_scenario(kData + "/scenarios/tune_belly.yaml");
  nlohmann::json r = run_recipe(plain);
  r.erase("start_height_m");
  try {
    job_from_recipe(r);
    FAIL() << "a recipe without start_height_m was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("start_height_m"), std::string::npos) << e.what();
  }
}

TEST(RunRecipe, CarriesTheEngine) {
  RunJob job;
  job.scenario = load_scenario(kData + "/scenarios/tune_belly.yaml");
  job.scenario.world.engine = sim::PhysicsEngineKind::kMujoco;
  nlohmann::json r = run_recipe(job);
  EXPECT_EQ(r["engine"], "mujoco");
  EXPECT_EQ(job_from_recipe(r).scenario.world.engine, sim::PhysicsEngineKind::kMujoco);
  r.erase("engine");  // a recipe written before the engine travelled: Bullet, as it ran
  EXPECT_EQ(job_from_recipe(r).scenario.world.engine, sim::PhysicsEngineKind::kBullet);
  r["engine"] = "ode";
  try {
    job_from_recipe(r);
    FAIL() << "engine 'ode' was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("engine"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("ode"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hrcscan::experiments
