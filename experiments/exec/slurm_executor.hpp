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
// Files: only below the shared folder, in one session folder per tune, named from
// `session_key` (the same command: the same folder),
//   <shared>/hrcscan-<user>-<hash of the key>/master.lock   held (flock) by the master
//                                             /step-NNNNN/jobs.json      the runs (run_recipe.hpp)
//                                                        /run-<i>.trace   each run's trace, written when it ends
//                                                        /task-<k>.out    the task's Slurm log
// Resuming: a master that is restarted (the same command, e.g. a requeued master job)
// finds the session folder, reuses each step whose jobs.json is the same (the optimiser
// asks again what it asked before: same --seed, same steps) with the traces already
// there, and adopts the arrays still queued for it: every submission carries a
// deterministic tag (sbatch --comment "hrcscan:<session>:step-N:sub-M"), looked for in
// the queue before it is submitted again. So a timed-out sbatch that did queue the
// array is not submitted twice either. The session folder is removed when the executor
// ends without an exception (kept with keep_steps); until then each step's traces stay
// (about 35 kB per 8 s run).
//
// The controller is shared: squeue is asked at most every queue_poll_s (15 s); the
// results (trace files) are looked for every poll_s. A lost task is resubmitted, never
// waited for forever: a task missing from two queue listings lost_grace_s apart
// without its results (confirmed: the files are looked for again), or running
// (RUNNING, timed from when it was seen to start; a requeued task starts again)
// longer than task_timeout_s (then cancelled), is submitted again, at most
// max_attempts times in all; then run() throws naming the task and its log. squeue or
// sbatch failing for controller_timeout_s: the controller is unreachable, run() throws.
// On any throw, and on SIGINT/SIGTERM/SIGHUP while the executor lives, the session's
// arrays are cancelled (scancel); a signal then ends the process as it would have.

#include <chrono>
#include <filesystem>
#include <string>

#include "experiments/exec/run_executor.hpp"

namespace hrcscan::experiments {

struct SlurmOptions {
  std::filesystem::path shared_dir;    ///< a folder every node sees; must exist
  std::string session_key;             ///< names the session folder: the same key, the same folder (resumed); required
  std::string partition;               ///< sbatch --partition ("": the cluster's default)
  std::string time_limit;              ///< sbatch --time per task ("": the partition's default)
  std::string memory;                  ///< sbatch --mem per task ("": the default)
  int runs_per_task = 1;               ///< runs one array task does, one after the other
  double task_timeout_s = 600.0;       ///< a task running this long without its results is cancelled and resubmitted
  double lost_grace_s = 10.0;          ///< a task out of the queue this long without its results is resubmitted
  double controller_timeout_s = 60.0;  ///< sbatch/squeue failing this long: the controller is unreachable
  int max_attempts = 3;                ///< submissions per task (the first one included)
  double poll_s = 0.2;                 ///< how often the results (trace files) are looked for
  double queue_poll_s = 15.0;          ///< squeue at most this often (a shared controller); >= 1 s
  double submit_timeout_s = 60.0;      ///< one sbatch call may take this long (then the queue is asked)
  std::filesystem::path hrcscan;       ///< the binary the tasks run ("": this process's own)
  bool keep_steps = false;             ///< keep the session's folder at the end
};

struct SlurmStats {
  long steps = 0;         ///< calls of run()
  long tasks = 0;         ///< array tasks submitted, resubmissions included
  long resubmitted = 0;   ///< of them, resubmissions
  long adopted = 0;       ///< array tasks found in the queue by their tag instead of submitted
  long resumed_runs = 0;  ///< runs whose trace an earlier master had left in the session
  long queue_polls = 0;   ///< squeue calls
  double wall_s = 0.0;    ///< time spent in run()
  double run_s = 0.0;     ///< the runs' own wall time, summed (what the tasks spent simulating)
};

class SlurmExecutor final : public RunExecutor {
 public:
  /// Checks the options (InputError: the shared folder is missing, a value is out of
  /// range) and that the controller answers (std::runtime_error); then takes the
  /// session folder (std::runtime_error if another master holds it) and the signals.
  explicit SlurmExecutor(SlurmOptions options);
  /// Gives the signals back. Without an exception in flight, removes the session folder
  /// (unless keep_steps); with one, leaves it for the restarted master.
  ~SlurmExecutor() override;
  SlurmExecutor(const SlurmExecutor&) = delete;
  SlurmExecutor& operator=(const SlurmExecutor&) = delete;

  std::vector<RunOutcome> run(const std::vector<RunJob>& jobs,
                              const std::function<void(std::size_t)>& on_done = {}) override;

  const SlurmStats& stats() const { return stats_; }
  const std::filesystem::path& session_dir() const { return session_; }

 private:
  struct Step;
  std::string query_queue(bool& ok);
  std::string submit(Step& step, const std::vector<int>& which);
  [[noreturn]] void interrupted(Step& step, int sig);

  SlurmOptions o_;
  std::filesystem::path session_;
  int lock_fd_ = -1;
  int exceptions_at_start_ = 0;
  std::chrono::steady_clock::time_point last_queue_poll_{};
  SlurmStats stats_;
};

/// Checks that the Slurm controller answers (`scontrol ping`); throws
/// std::runtime_error naming what it said otherwise.
void check_slurm_controller();

/// The job id in sbatch --parsable's stdout ("123" or "123;cluster", on its last
/// non-empty line); "" if there is none. Whatever sbatch wrote on stderr is not looked at.
std::string parse_sbatch_job_id(const std::string& stdout_text);

/// The folder name of a session: "hrcscan-<user>-<16 hex digits of the key's hash>".
std::string slurm_session_name(const std::string& session_key);

}  // namespace hrcscan::experiments
