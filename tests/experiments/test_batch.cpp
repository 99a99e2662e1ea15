// Batches: the product, shards that partition it, resuming, the aggregate, bad files.

#include <gtest/gtest.h>

#include <fstream>
#include <set>

#include "core/io/input_error.hpp"
#include "experiments/study/batch_runner.hpp"

namespace hrcscan::experiments {
namespace {

const std::string kData = HRCSCAN_DATA_DIR;

std::filesystem::path write_batch(const std::string& name, const std::string& body) {
  const auto dir = std::filesystem::path(HRCSCAN_BINARY_DIR) / "test_batch";
  std::filesystem::create_directories(dir);
  const auto path = dir / name;
  std::ofstream(path) << body;
  return path;
}

std::string product_batch() {
  return "name: product\ntemplate: " + kData +
         "/scenarios/tune_belly.yaml\nphantoms: [belly, chest]\noperators: [volunteer_a, volunteer_c, volunteer_d]\n"
         "modes: [hybrid, teleoperation]\ngains:\n  paper: " +
         kData +
         "/params/paper.yaml\n  soft: {kp: 0.1, ki: 1.0, kd: 0.0, damping_ns_per_m: 100}\nseeds: {first: 3, count: "
         "2}\n";
}

TEST(BatchSpec, ProductOfEveryAxisWithDistinctIds) {
  const BatchSpec spec = load_batch_spec(write_batch("product.yaml", product_batch()));
  EXPECT_EQ(spec.runs.size(), 2u * 3u * 2u * 2u * 2u);
  std::set<std::string> ids;
  for (const auto& r : spec.runs) {
    ids.insert(r.id);
    EXPECT_EQ(r.scenario.world.seed, r.seed);
    EXPECT_EQ(r.scenario.world.phantom.name, r.phantom);
    EXPECT_EQ(r.scenario.world.operator_profile.name, r.operator_name);
    EXPECT_EQ(r.scenario.controller.mode == ControlMode::kHybrid, r.mode == "hybrid");
    EXPECT_DOUBLE_EQ(r.scenario.params.gains.ki, r.gains_name == "paper" ? 0.1 : 1.0);
  }
  EXPECT_EQ(ids.size(), spec.runs.size());
}

TEST(BatchSpec, ShardsPartitionTheRuns) {
  const BatchSpec spec = load_batch_spec(write_batch("product.yaml", product_batch()));
  for (int m : {1, 2, 5, 7}) {
    std::multiset<std::string> seen;
    for (int k = 1; k <= m; ++k)
      for (const BatchRun* r : shard_runs(spec, k, m)) seen.insert(r->id);
    EXPECT_EQ(seen.size(), spec.runs.size()) << m;
    EXPECT_EQ(std::set<std::string>(seen.begin(), seen.end()).size(), spec.runs.size()) << m;
  }
}

TEST(BatchSpec, MalformedBatchNamesTheKey) {
  auto error = [](const std::string& body) {
    try {
      load_batch_spec(write_batch("bad.yaml", body));
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string good = product_batch();
  auto with = [&](const std::string& from, const std::string& to) {
    std::string s = good;
    s.replace(s.find(from), from.size(), to);
    return s;
  };
  EXPECT_NE(error(with("phantoms: [belly, chest]", "phantoms: [belly, liver]")).find("phantoms"), std::string::npos);
  EXPECT_NE(error(with("phantoms: [belly, chest]", "phantoms: [belly, belly]")).find("twice"), std::string::npos);
  EXPECT_NE(error(with("modes: [hybrid, teleoperation]", "modes: [auto]")).find("modes"), std::string::npos);
  EXPECT_NE(error(with("kp: 0.1", "kp: fast")).find("gains.soft"), std::string::npos);
  EXPECT_NE(error(with("seeds: {first: 3, count: 2}", "seeds: many")).find("seeds"), std::string::npos);
  EXPECT_NE(error(good + "colour: red\n").find("colour"), std::string::npos);
  EXPECT_NE(error(with("name: product\n", "name: product\nduration_s: 5\n")).find("duration_s"), std::string::npos);
}

TEST(BatchRunner, ShardsThenResumeAggregatesEveryRunOnce) {
  const auto path = write_batch("mini.yaml", "name: mini\ntemplate: " + kData +
                                                 "/scenarios/tune_belly.yaml\nphantoms: [belly]\n"
                                                 "operators: [volunteer_a]\ngains:\n  paper: " +
                                                 kData +
                                                 "/params/paper.yaml\n  soft: {kp: 0.1, ki: 1.0, kd: 0.0, "
                                                 "damping_ns_per_m: 100}\nseeds: [21]\n");
  const BatchSpec spec = load_batch_spec(path);
  ASSERT_EQ(spec.runs.size(), 2u);
  const auto dir = std::filesystem::path(HRCSCAN_BINARY_DIR) / "test_batch" / "mini_out";
  std::filesystem::remove_all(dir);
  BatchOptions o;
  o.plot = false;
  o.progress = false;
  o.shard_m = 2;

  o.shard_k = 1;
  BatchReport r = run_batch(spec, dir, o);
  EXPECT_EQ(r.in_shard, 1);
  EXPECT_EQ(r.ran, 1);
  EXPECT_EQ(r.aggregated, 1);
  // An interrupted run leaves at most a temporary file and no summary.json: it is run again.
  const auto other = dir / "runs" / spec.runs[1].id;
  std::filesystem::create_directories(other);
  std::ofstream(other / "summary.json.tmp.12345") << "{\"settling";

  o.shard_k = 2;
  r = run_batch(spec, dir, o);
  EXPECT_EQ(r.ran, 1);
  EXPECT_EQ(r.skipped, 0);
  EXPECT_EQ(r.aggregated, 2);

  o.shard_m = o.shard_k = 1;
  r = run_batch(spec, dir, o);
  EXPECT_EQ(r.ran, 0);
  EXPECT_EQ(r.skipped, 2);
  EXPECT_EQ(r.aggregated, 2);

  std::ifstream csv(dir / "batch.csv");
  std::string header, line;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("id,phantom,operator,mode,gains,seed,kp,ki,kd,damping_ns_per_m,settling_time_s", 0), 0u);
  long rows = 0;
  std::set<std::string> ids;
  while (std::getline(csv, line)) {
    ++rows;
    ids.insert(line.substr(0, line.find(',')));
  }
  EXPECT_EQ(rows, 2);
  EXPECT_EQ(ids.size(), 2u);
}

}  // namespace
}  // namespace hrcscan::experiments
