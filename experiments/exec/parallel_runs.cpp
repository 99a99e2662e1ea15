#include "experiments/exec/parallel_runs.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <exception>
#include <mutex>

namespace hrcscan::experiments {

std::vector<RunOutcome> run_jobs(const std::vector<RunJob>& jobs, int threads,
                                 const std::function<void(std::size_t)>& on_done, sim::RobotModelCache* robots) {
  if (!on_done) return run_jobs_each(jobs, threads, {}, robots);
  return run_jobs_each(
      jobs, threads, [&on_done](std::size_t i, const RunOutcome&) { on_done(i); }, robots);
}

std::vector<RunOutcome> run_jobs_each(const std::vector<RunJob>& jobs, int threads,
                                      const std::function<void(std::size_t, const RunOutcome&)>& on_outcome,
                                      sim::RobotModelCache* robots) {
  sim::RobotModelCache own;
  sim::RobotModelCache& cache = robots ? *robots : own;
  std::vector<RunOutcome> out(jobs.size());
  std::mutex mutex;
  std::exception_ptr error;
  tbb::task_arena arena(threads > 0 ? threads : tbb::task_arena::automatic);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, jobs.size(), 1), [&](const auto& range) {
      for (std::size_t i = range.begin(); i != range.end(); ++i) {
        try {
          const RunJob& job = jobs[i];
          out[i] = run_scenario(job.scenario, nullptr, job.override_gains ? &job.gains : nullptr, nullptr,
                                cache.get(job.scenario.world));
          if (on_outcome) {
            std::lock_guard<std::mutex> lock(mutex);
            on_outcome(i, out[i]);
          }
        } catch (...) {
          std::lock_guard<std::mutex> lock(mutex);
          if (!error) error = std::current_exception();
        }
      }
    });
  });
  if (error) std::rethrow_exception(error);
  return out;
}

}  // namespace hrcscan::experiments
