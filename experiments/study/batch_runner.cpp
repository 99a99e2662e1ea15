#include "experiments/study/batch_runner.hpp"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/io/atomic_file.hpp"
#include "core/io/csv_table.hpp"
#include "experiments/report/plot_script.hpp"
#include "experiments/report/progress_bar.hpp"
#include "experiments/run/run_output.hpp"

namespace hrcscan::experiments {
namespace {

std::filesystem::path run_dir(const std::filesystem::path& dir, const BatchRun& run) { return dir / "runs" / run.id; }

/// Writes the run's files; summary.json last, so its presence means "finished".
void execute(const BatchRun& run, const std::filesystem::path& d, bool write_logs, sim::RobotModelCache& robots) {
  std::filesystem::create_directories(d);
  RunOutcome outcome;
  if (write_logs) {
    AtomicFile log(d / "log.csv");
    outcome = run_scenario(run.scenario, &log.stream(), nullptr, nullptr, robots.get(run.scenario.world));
    log.commit();
  } else {
    outcome = run_scenario(run.scenario, nullptr, nullptr, nullptr, robots.get(run.scenario.world));
  }
  write_file_atomically(d / "summary.json", summary_document(run.scenario, outcome));
}

}  // namespace

long aggregate_batch(const BatchSpec& spec, const std::filesystem::path& dir) {
  std::string text = "id,phantom,operator,mode,gains,seed,kp,ki,kd,damping_ns_per_m";
  for (const char* k : summary_keys()) text += std::string(",") + k;
  text += "\n";
  long rows = 0;
  for (const auto& run : spec.runs) {
    const auto path = run_dir(dir, run) / "summary.json";
    if (!std::filesystem::exists(path)) continue;
    std::ifstream in(path);
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(in);
    } catch (const nlohmann::json::exception&) {
      continue;  // cannot happen with atomic writes; a foreign file is not aggregated
    }
    const ForceGains& g = run.scenario.params.gains;
    text += run.id + "," + run.phantom + "," + run.operator_name + "," + run.mode + "," + run.gains_name + "," +
            std::to_string(run.seed) + "," + format_double(g.kp) + "," + format_double(g.ki) + "," +
            format_double(g.kd) + "," + format_double(g.damping_ns_per_m);
    for (const char* k : summary_keys()) {
      text += ",";
      if (j.contains(k) && j[k].is_number())
        text += format_double(j[k].get<double>());
      else
        text += "nan";
    }
    text += "\n";
    ++rows;
  }
  write_file_atomically(dir / "batch.csv", text);
  return rows;
}

std::vector<std::string> missing_runs(const BatchSpec& spec, const std::filesystem::path& dir) {
  std::vector<std::string> out;
  for (const auto& run : spec.runs)
    if (!std::filesystem::exists(run_dir(dir, run) / "summary.json")) out.push_back(run.id);
  return out;
}

BatchReport run_batch(const BatchSpec& spec, const std::filesystem::path& dir, const BatchOptions& options) {
  BatchReport report;
  std::filesystem::create_directories(dir / "runs");
  const auto shard = shard_runs(spec, options.shard_k, options.shard_m);
  report.in_shard = static_cast<long>(shard.size());
  std::vector<const BatchRun*> todo;
  for (const BatchRun* r : shard) {
    if (std::filesystem::exists(run_dir(dir, *r) / "summary.json"))
      ++report.skipped;
    else
      todo.push_back(r);
  }
  if (!options.aggregate_only && !todo.empty()) {
    ProgressBar bar(static_cast<long>(todo.size()), "runs");
    std::mutex mutex;
    std::atomic<long> done{0}, failed{0};
    std::vector<std::string> errors;
    sim::RobotModelCache robots;  // the URDF read once for the whole batch
    const auto start = std::chrono::steady_clock::now();
    tbb::task_arena arena(options.jobs > 0 ? options.jobs : tbb::task_arena::automatic);
    arena.execute([&] {
      tbb::parallel_for(std::size_t{0}, todo.size(), [&](std::size_t i) {
        try {
          execute(*todo[i], run_dir(dir, *todo[i]), spec.write_logs, robots);
        } catch (const std::exception& e) {
          ++failed;
          std::lock_guard<std::mutex> lock(mutex);
          errors.push_back(todo[i]->id + ": " + e.what());
        }
        const long n = ++done;
        if (options.progress) {
          std::lock_guard<std::mutex> lock(mutex);
          const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
          char note[64];
          std::snprintf(note, sizeof note, "%.2f runs/s", static_cast<double>(n) / s);
          bar.update(n, note);
        }
      });
    });
    if (options.progress) bar.finish();
    report.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    report.ran = done.load() - failed.load();
    report.failed = failed.load();
    for (const auto& e : errors) std::cerr << "run failed: " << e << "\n";
  }
  report.aggregated = aggregate_batch(spec, dir);
  if (options.plot && report.aggregated > 0)
    report.plotted = run_plot_script("plot_batch.py", {(dir / "batch.csv").string(), (dir / "batch.png").string()},
                                     report.plot_error);
  return report;
}

}  // namespace hrcscan::experiments
