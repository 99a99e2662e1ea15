#pragma once
// A batch of experiments (data/batches/*.yaml): the product of phantoms ×
// operators × modes × gain sets × seeds, each run built from one template
// scenario whose phantom, operator, mode, seed and gains are replaced.
//
//   name: example
//   template: ../scenarios/tune_belly.yaml   # controller, start, duration, load
//   duration_s: 30                           # optional: replaces the template's
//   phantoms: [belly, chest]
//   operators: [volunteer_a, volunteer_b]
//   modes: [hybrid]                          # optional (hybrid | teleoperation)
//   gains:                                   # named sets: a parameters file or inline gains
//     paper: ../params/paper.yaml
//     soft: {kp: 0.1, ki: 1.0, kd: 0.0, damping_ns_per_m: 100}
//   seeds: [1, 2, 3]                         # or {first: 1, count: 3}
//   write_logs: false                        # optional: keep each run's log.csv
//
// Relative paths resolve against the batch file. Unknown keys are rejected;
// errors are InputError naming the file and key.

#include <filesystem>
#include <string>
#include <vector>

#include "experiments/run/scenario.hpp"

namespace hrcscan::experiments {

struct BatchRun {
  std::string id;  ///< "<phantom>__<operator>__<mode>__<gains>__s<seed>", a folder name
  std::string phantom, operator_name, mode, gains_name;
  std::uint64_t seed = 0;
  Scenario scenario;  ///< ready to run (gains included)
};

struct BatchSpec {
  std::string name;
  std::filesystem::path source;
  bool write_logs = false;
  std::vector<BatchRun> runs;  ///< the whole product, in a fixed order
};

BatchSpec load_batch_spec(const std::filesystem::path& path);

/// The runs of shard `k` of `m` (1 <= k <= m): every m-th run starting at k − 1.
std::vector<const BatchRun*> shard_runs(const BatchSpec& spec, int k, int m);

}  // namespace hrcscan::experiments
