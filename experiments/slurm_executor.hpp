#pragma once
// Runs a list of scenario runs as Slurm jobs, for `hrcscan tune --executor slurm`.
//
// One job array per call of run(), i.e. per optimiser step (one gain set over
// every variant × seed), each array task running `runs_per_task` of the runs
// with `hrcscan run-task`. Why an array per step rather than an srun worker pool
// inside one allocation: NLopt's CRS2 and COBYLA ask for one gain set at a time,
// so between steps there is nothing to run and a pool would hold its CPUs idle
// while the optimiser thinks (and for the whole tune, on a shared cluster); an
// array asks for exactly the step's runs, lets the scheduler place them anywhere,
// and a task that dies is one resubmittable array index with Slurm's own state
// and log, where a pool must detect and replace dead workers itself. The price
// is the scheduler's latency per step (about a second on an idle local
// controller, README "Cluster"): put several runs in a task when runs are short.
//
// Files: only below the shared folder, in one session folder per executor,
//   <shared>/hrcscan-<host>-<pid>-<time>/step-NNNNN/jobs.json      the runs (run_recipe.hpp)
//                                           /run-<i>.trace   each run's trace (run_trace_file.hpp), atomic
//                                           /task-<k>.out    the task's Slurm log
// A step's folder is removed once its results are read (kept with keep_steps).
//
// A lost task is resubmitted, never waited for forever: a task that left the
// queue without its results for lost_grace_s, or ran longer than task_timeout_s
// (then cancelled), is submitted again, at most max_attempts times in all; then
// run() throws naming the task and its log. squeue or sbatch failing for
// controller_timeout_s: the controller is unreachable, run() throws.

#include <filesystem>
#include <string>

#include "experiments/run_executor.hpp"

namespace hrcscan::experiments {

struct SlurmOptions {
  std::filesystem::path shared_dir;  ///< a folder every node sees; must exist
  std::string partition;             ///< sbatch --partition ("": the cluster's default)
  std::string time_limit;            ///< sbatch --time per task ("": the partition's default)
  std::string memory;                ///< sbatch --mem per task ("": the default)
  int runs_per_task = 1;             ///< runs one array task does, one after the other
  double task_timeout_s = 600.0;     ///< a task running this long without its results is cancelled and resubmitted
  double lost_grace_s = 10.0;        ///< a task out of the queue this long without its results is resubmitted
  double controller_timeout_s = 60.0;  ///< sbatch/squeue failing this long: the controller is unreachable
  int max_attempts = 3;              ///< submissions per task (the first one included)
  double poll_s = 0.2;               ///< how often results and the queue are looked at
  std::filesystem::path hrcscan;     ///< the binary the tasks run ("": this process's own)
  bool keep_steps = false;           ///< keep each step's folder
};

struct SlurmStats {
  long steps = 0;        ///< calls of run()
  long tasks = 0;        ///< array tasks submitted, resubmissions included
  long resubmitted = 0;  ///< of them, resubmissions
  double wall_s = 0.0;   ///< time spent in run()
  double run_s = 0.0;    ///< the runs' own wall time, summed (what the tasks spent simulating)
};

class SlurmExecutor final : public RunExecutor {
 public:
  /// Checks the options (InputError: the shared folder is missing, a value is
  /// out of range) and that the controller answers (std::runtime_error). Creates nothing.
  explicit SlurmExecutor(SlurmOptions options);
  /// Removes the session folder if it is empty.
  ~SlurmExecutor() override;
  SlurmExecutor(const SlurmExecutor&) = delete;
  SlurmExecutor& operator=(const SlurmExecutor&) = delete;

  std::vector<RunOutcome> run(const std::vector<RunJob>& jobs,
                              const std::function<void(std::size_t)>& on_done = {}) override;

  const SlurmStats& stats() const { return stats_; }

 private:
  SlurmOptions o_;
  std::filesystem::path session_;
  SlurmStats stats_;
};

/// Checks that the Slurm controller answers (`scontrol ping`); throws
/// std::runtime_error naming what it said otherwise.
void check_slurm_controller();

}  // namespace hrcscan::experiments
