// hrcscan batch: phantoms x operators x gains x seeds, parallel, resumable, shardable.

#include <cstdio>
#include <iostream>

#include "core/io/input_error.hpp"
#include "experiments/study/batch_runner.hpp"
#include "experiments/cli/verb.hpp"
#include "sim/physics_engine.hpp"

namespace hrcscan::cli {

class BatchVerb final : public Verb {
 public:
  void setup(CLI::App& app) override {
    app.add_option("batch", batch_, "batch YAML (data/batches/*.yaml)")->required()->check(CLI::ExistingFile);
    app.add_option("-j,--jobs", options_.jobs, "parallel runs (default: all cores)")->check(CLI::Range(1, 1024));
    app.add_option("--shard", shard_, "run the K-th of M slices (K/M, 1-based), e.g. for a job array");
    app.add_option("--out", out_, "output folder: runs/<id>/summary.json, batch.csv, batch.png")->required();
    app.add_flag("--aggregate-only", options_.aggregate_only, "run nothing; rebuild batch.csv and the plot");
    app.add_flag("--no-plot", no_plot_, "skip batch.png");
    app.add_option("--engine", engine_, "physics engine of every run: bullet (default) or mujoco (where built)")
        ->check(CLI::IsMember({"bullet", "mujoco"}));
    app.add_flag(
        "--require-complete", require_complete_,
        "exit 1, naming the missing runs, unless every run of the batch has finished (a job array's last job)");
  }
  int run() override {
    if (!shard_.empty()) {
      int k = 0, m = 0;
      char tail = 0;
      if (std::sscanf(shard_.c_str(), "%d/%d%c", &k, &m, &tail) != 2 || m < 1 || k < 1 || k > m)
        throw InputError("--shard", "expected K/M with 1 <= K <= M, got '" + shard_ + "'");
      options_.shard_k = k;
      options_.shard_m = m;
    }
    options_.plot = !no_plot_;
    auto spec = experiments::load_batch_spec(batch_);
    const sim::PhysicsEngineKind engine = sim::parse_engine_kind(engine_);
    for (auto& run : spec.runs) run.scenario.world.engine = engine;
    const auto r = experiments::run_batch(spec, out_, options_);
    std::printf("batch %s: %zu runs in all; shard %d/%d has %ld: %ld ran, %ld already done, %ld failed\n",
                spec.name.c_str(), spec.runs.size(), options_.shard_k, options_.shard_m, r.in_shard, r.ran, r.skipped,
                r.failed);
    if (r.ran > 0)
      std::printf("throughput: %ld runs in %.2f s = %.3f runs/s (-j %d)\n", r.ran, r.wall_s,
                  static_cast<double>(r.ran) / r.wall_s, options_.jobs);
    std::printf("aggregate: %s/batch.csv (%ld rows)\n", out_.c_str(), r.aggregated);
    if (r.plotted)
      std::printf("plot: %s/batch.png\n", out_.c_str());
    else if (!no_plot_ && r.aggregated > 0)
      std::fprintf(stderr, "plot not drawn: %s\n", r.plot_error.c_str());
    if (require_complete_ && r.aggregated < static_cast<long>(spec.runs.size())) {
      const auto missing = experiments::missing_runs(spec, out_);
      std::string names;
      for (std::size_t i = 0; i < missing.size() && i < 5; ++i) names += (i ? ", " : "") + missing[i];
      if (missing.size() > 5) names += ", ...";
      std::fprintf(stderr, "incomplete: %ld of %zu runs finished in %s; missing %s: resubmit their shards\n",
                   r.aggregated, spec.runs.size(), out_.c_str(), names.c_str());
      return 1;
    }
    return r.failed > 0 ? 1 : 0;
  }

 private:
  std::string batch_, out_, shard_;
  experiments::BatchOptions options_;
  std::string engine_ = "bullet";
  bool no_plot_ = false;
  bool require_complete_ = false;
};

HRCSCAN_REGISTER_VERB(BatchVerb, "batch", "Run a batch: phantoms x operators x gains x seeds (resumable, shardable)")

}  // namespace hrcscan::cli
