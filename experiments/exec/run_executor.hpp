#pragma once
// Who runs a list of scenario runs: this process on its cores (LocalExecutor,
// today's TBB evaluation), or a cluster (SlurmExecutor, slurm_executor.hpp).
// The tuner, the stability bisection and the gain comparison hand their runs to
// an executor and get the outcomes back in input order; what they compute from
// them does not depend on who ran them.

#include <cstddef>
#include <functional>
#include <vector>

#include "experiments/exec/parallel_runs.hpp"

namespace hrcscan::experiments {

class RunExecutor {
 public:
  virtual ~RunExecutor() = default;
  /// Runs every job; outcomes in input order. `on_done` (may be empty) gets
  /// each finished job's index. Throws what a job throws, or std::runtime_error
  /// for a cluster that cannot run them.
  virtual std::vector<RunOutcome> run(const std::vector<RunJob>& jobs,
                                      const std::function<void(std::size_t)>& on_done = {}) = 0;
};

/// Runs in this process on up to `threads` threads (<= 0: all cores): run_jobs(), every
/// robot's URDF read once for all the runs of this executor's life (a whole tune).
class LocalExecutor final : public RunExecutor {
 public:
  explicit LocalExecutor(int threads = 0) : threads_(threads) {}
  std::vector<RunOutcome> run(const std::vector<RunJob>& jobs,
                              const std::function<void(std::size_t)>& on_done = {}) override {
    return run_jobs(jobs, threads_, on_done, &robots_);
  }

 private:
  int threads_;
  sim::RobotModelCache robots_;
};

}  // namespace hrcscan::experiments
