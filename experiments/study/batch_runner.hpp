#pragma once
// Runs a batch (experiments/study/batch_spec.hpp) into a folder:
//   DIR/runs/<id>/summary.json   (and log.csv if the batch asks) — one folder per run
//   DIR/batch.csv                one row per finished run: its parameters and summary
//   DIR/batch.png                the comparison plot (scripts/plot_batch.py)
// Resumable: a run whose summary.json exists is skipped. Every file is written
// atomically and summary.json last, so an interrupted batch never leaves a
// corrupt row or file, and its finished runs count as done.

#include <filesystem>
#include <string>
#include <vector>

#include "experiments/study/batch_spec.hpp"

namespace hrcscan::experiments {

struct BatchOptions {
  int jobs = 0;     ///< parallel runs (<= 0: all cores)
  int shard_k = 1;  ///< this process runs shard k of m
  int shard_m = 1;
  bool plot = true;
  bool aggregate_only = false;  ///< run nothing; rebuild batch.csv (and the plot) from what is there
  bool progress = true;
};

struct BatchReport {
  long in_shard = 0;  ///< runs of this shard
  long skipped = 0;   ///< already finished
  long ran = 0;
  long failed = 0;      ///< a run that threw (e.g. an unreachable start): reported, not written
  double wall_s = 0.0;  ///< time spent running
  long aggregated = 0;  ///< rows of batch.csv
  bool plotted = false;
  std::string plot_error;
};

BatchReport run_batch(const BatchSpec& spec, const std::filesystem::path& dir, const BatchOptions& options);

/// Rebuilds DIR/batch.csv from every run of `spec` whose summary.json exists. Returns the row count.
long aggregate_batch(const BatchSpec& spec, const std::filesystem::path& dir);

/// The ids of the runs of `spec` with no summary.json in DIR, in batch order.
std::vector<std::string> missing_runs(const BatchSpec& spec, const std::filesystem::path& dir);

}  // namespace hrcscan::experiments
