#pragma once
// Many scenario runs at once: each run builds its own sim::World (a World is
// not thread-safe, separate Worlds are independent), spread over the cores
// with TBB, the robot's URDF read once per (file, tool, F/T joint) and shared
// (sim/robot_model.hpp). Results come back in input order, bit-identical to
// sequential runs.

#include <cstddef>
#include <functional>
#include <vector>

#include "experiments/run/scenario.hpp"
#include "experiments/run/scenario_run.hpp"
#include "sim/robot_model.hpp"

namespace hrcscan::experiments {

/// One job: a scenario and, optionally, gains that replace its own.
struct RunJob {
  Scenario scenario;
  bool override_gains = false;
  ForceGains gains;
};

/// Runs every job on up to `threads` threads (<= 0: all cores). `on_done`
/// (may be empty; called from worker threads, serialised) gets each finished
/// job's index. The first exception of any job is rethrown after all finish.
/// `robots` (may be null: one for this call) reads each job's robot once for all.
std::vector<RunOutcome> run_jobs(const std::vector<RunJob>& jobs, int threads = 0,
                                 const std::function<void(std::size_t)>& on_done = {},
                                 sim::RobotModelCache* robots = nullptr);

/// run_jobs(), with each job's outcome handed to `on_outcome` (called from worker
/// threads, serialised) as soon as that job ends: what a cluster task writes out at
/// once, so a task killed later loses only the runs it had not finished.
std::vector<RunOutcome> run_jobs_each(const std::vector<RunJob>& jobs, int threads,
                                      const std::function<void(std::size_t, const RunOutcome&)>& on_outcome,
                                      sim::RobotModelCache* robots = nullptr);

}  // namespace hrcscan::experiments
