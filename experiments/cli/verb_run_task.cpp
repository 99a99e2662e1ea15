// hrcscan run-task: one array task of a cluster step (experiments/exec/slurm_executor.hpp):
// runs its share of STEP/jobs.json and writes each run's trace atomically. What
// `hrcscan tune --executor slurm` submits; not meant to be typed.

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "core/io/atomic_file.hpp"
#include "core/io/input_error.hpp"
#include "experiments/cli/verb.hpp"
#include "experiments/exec/parallel_runs.hpp"
#include "experiments/exec/run_recipe.hpp"
#include "experiments/run/run_trace_file.hpp"

namespace hrcscan::cli {

class RunTaskVerb final : public Verb {
 public:
  void setup(CLI::App& app) override {
    app.add_option("step", step_, "the step folder (holds jobs.json)")->required()->check(CLI::ExistingDirectory);
    app.add_option("--task", task_, "task index (default: $SLURM_ARRAY_TASK_ID)")->check(CLI::NonNegativeNumber);
  }
  int run() override {
    if (task_ < 0) {
      const char* id = std::getenv("SLURM_ARRAY_TASK_ID");
      if (id == nullptr || *id == '\0') throw InputError("--task", "no --task and no SLURM_ARRAY_TASK_ID");
      task_ = std::atoi(id);
    }
    const std::filesystem::path step(step_);
    std::ifstream in(step / "jobs.json");
    if (!in) throw InputError((step / "jobs.json").string(), "cannot open it");
    nlohmann::json manifest;
    try {
      manifest = nlohmann::json::parse(in);
    } catch (const nlohmann::json::exception& e) {
      throw InputError((step / "jobs.json").string(), e.what());
    }
    const long per_task = manifest.value("runs_per_task", 1L);
    const long n = static_cast<long>(manifest.at("runs").size());
    const long first = task_ * per_task, last = std::min(n, first + per_task);
    if (per_task < 1 || first >= n)
      throw InputError("--task", "task " + std::to_string(task_) + " is out of range: " + std::to_string(n) +
                                     " run(s), " + std::to_string(per_task) + " per task");
    std::vector<experiments::RunJob> jobs;
    std::vector<long> index;
    for (long i = first; i < last; ++i) {
      if (std::filesystem::exists(trace_path(step, i))) continue;  // done by an earlier attempt
      jobs.push_back(experiments::job_from_recipe(manifest["runs"][static_cast<std::size_t>(i)]));
      index.push_back(i);
    }
    const char* cpus = std::getenv("SLURM_CPUS_PER_TASK");
    // Each trace as soon as its run ends: a task killed (or timed out) later keeps what it finished.
    experiments::run_jobs_each(
        jobs, cpus != nullptr ? std::atoi(cpus) : 1, [&](std::size_t j, const experiments::RunOutcome& outcome) {
          write_file_atomically(trace_path(step, index[j]), experiments::run_trace_bytes(outcome.trace));
        });
    std::printf("run-task %ld: runs %ld-%ld of %ld (%zu ran)\n", task_, first, last - 1, n, jobs.size());
    return 0;
  }

 private:
  static std::filesystem::path trace_path(const std::filesystem::path& step, long i) {
    return step / ("run-" + std::to_string(i) + ".trace");
  }
  std::string step_;
  long task_ = -1;
};

HRCSCAN_REGISTER_VERB(RunTaskVerb, "run-task", "Run one task of a cluster step (what tune --executor slurm submits)")

}  // namespace hrcscan::cli
