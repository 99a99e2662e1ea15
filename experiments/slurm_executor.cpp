#include "experiments/slurm_executor.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "core/io/atomic_file.hpp"
#include "core/io/input_error.hpp"
#include "experiments/run_recipe.hpp"
#include "experiments/run_trace_file.hpp"
#include "experiments/subprocess.hpp"

namespace hrcscan::experiments {
namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

std::vector<std::string> sbatch_resources(const SlurmOptions& o) {
  std::vector<std::string> a = {"--cpus-per-task=1"};
  if (!o.partition.empty()) a.push_back("--partition=" + o.partition);
  if (!o.time_limit.empty()) a.push_back("--time=" + o.time_limit);
  if (!o.memory.empty()) a.push_back("--mem=" + o.memory);
  return a;
}

std::string quoted(const std::filesystem::path& p) {
  const std::string s = p.string();
  if (s.find('\'') != std::string::npos) throw InputError(s, "a path with a single quote cannot be handed to sbatch");
  return "'" + s + "'";
}

/// "1,4,5" from the task indices.
std::string array_list(const std::vector<int>& tasks) {
  std::string out;
  for (const int t : tasks) out += (out.empty() ? "" : ",") + std::to_string(t);
  return out;
}

/// The last non-empty line of a task's log ("" if none).
std::string last_log_line(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  return last;
}

struct TaskState {
  std::string key;  ///< "<job id>_<array index>" as squeue -r prints it
  int attempts = 0;
  Clock::time_point last_seen;
  Clock::time_point running_since;
  bool running = false;
  bool done = false;
};

}  // namespace

void check_slurm_controller() {
  const CommandResult r = run_command({"scontrol", "ping"}, 30.0);
  if (r.exit_code != 0 || r.output.find("is UP") == std::string::npos)
    throw std::runtime_error("Slurm controller unreachable (scontrol ping: " +
                             (r.output.empty() ? std::string("no answer") : first_line(r.output)) + ")");
}

SlurmExecutor::SlurmExecutor(SlurmOptions options) : o_(std::move(options)) {
  if (o_.shared_dir.empty()) throw InputError("--shared", "the slurm executor needs a shared folder");
  if (!std::filesystem::is_directory(o_.shared_dir))
    throw InputError("--shared", "shared folder '" + o_.shared_dir.string() + "' does not exist");
  o_.shared_dir = std::filesystem::absolute(o_.shared_dir);
  if (o_.runs_per_task < 1) throw InputError("--slurm-runs-per-task", "expected >= 1");
  if (o_.max_attempts < 1) throw InputError("--slurm-attempts", "expected >= 1");
  if (!(o_.task_timeout_s > 0.0)) throw InputError("--slurm-task-timeout", "expected > 0 s");
  if (o_.hrcscan.empty()) o_.hrcscan = std::filesystem::read_symlink("/proc/self/exe");
  check_slurm_controller();
  // Partition, time and memory as sbatch will see them, before anything is written.
  std::vector<std::string> test = {"sbatch", "--test-only"};
  for (const auto& a : sbatch_resources(o_)) test.push_back(a);
  test.insert(test.end(), {"--wrap", "true"});
  const CommandResult r = run_command(test, 30.0);
  if (r.exit_code != 0)
    throw InputError("--slurm-partition/--slurm-time/--slurm-mem", "sbatch refuses them: " + first_line(r.output));
  char host[256] = "host";
  gethostname(host, sizeof host - 1);
  char name[512];
  std::snprintf(name, sizeof name, "hrcscan-%s-%ld-%ld", host, static_cast<long>(getpid()),
                static_cast<long>(std::time(nullptr)));
  session_ = o_.shared_dir / name;
}

SlurmExecutor::~SlurmExecutor() {
  std::error_code ec;
  if (std::filesystem::is_directory(session_, ec) && std::filesystem::is_empty(session_, ec))
    std::filesystem::remove(session_, ec);
}

std::vector<RunOutcome> SlurmExecutor::run(const std::vector<RunJob>& jobs,
                                           const std::function<void(std::size_t)>& on_done) {
  const auto start = Clock::now();
  if (jobs.empty()) return {};
  char step_name[32];
  std::snprintf(step_name, sizeof step_name, "step-%05ld", stats_.steps++);
  const std::filesystem::path step = session_ / step_name;
  nlohmann::json manifest = {{"runs_per_task", o_.runs_per_task}, {"runs", nlohmann::json::array()}};
  for (const auto& job : jobs) manifest["runs"].push_back(run_recipe(job));
  std::filesystem::create_directories(step);
  write_file_atomically(step / "jobs.json", manifest.dump(1) + "\n");

  const int n_runs = static_cast<int>(jobs.size());
  const int n_tasks = (n_runs + o_.runs_per_task - 1) / o_.runs_per_task;
  std::vector<TaskState> tasks(static_cast<std::size_t>(n_tasks));
  auto trace_path = [&](int i) { return step / ("run-" + std::to_string(i) + ".trace"); };
  auto log_path = [&](int k) { return step / ("task-" + std::to_string(k) + ".out"); };

  // sbatch, retried while the controller does not answer.
  auto submit = [&](const std::vector<int>& which) {
    std::vector<std::string> argv = {"sbatch", "--parsable", "--job-name=hrcscan-tune", "--array=" + array_list(which),
                                     "--output=" + (step / "task-%a.out").string(), "--open-mode=append"};
    for (const auto& a : sbatch_resources(o_)) argv.push_back(a);
    argv.insert(argv.end(), {"--wrap", "exec " + quoted(o_.hrcscan) + " run-task " + quoted(step)});
    const auto first_try = Clock::now();
    for (;;) {
      const CommandResult r = run_command(argv, 60.0);
      const std::string id = first_line(r.output).substr(0, first_line(r.output).find(';'));
      if (r.exit_code == 0 && !id.empty() && id.find_first_not_of("0123456789") == std::string::npos) {
        for (const int k : which) {
          TaskState& t = tasks[static_cast<std::size_t>(k)];
          t.key = id + "_" + std::to_string(k);
          ++t.attempts;
          t.last_seen = Clock::now();
          t.running = false;
        }
        stats_.tasks += static_cast<long>(which.size());
        return;
      }
      if (since(first_try) > o_.controller_timeout_s)
        throw std::runtime_error("sbatch failed for " + std::to_string(static_cast<int>(o_.controller_timeout_s)) +
                                 " s (--slurm-controller-timeout): " + first_line(r.output));
      std::this_thread::sleep_for(std::chrono::seconds(1));
    }
  };
  std::vector<int> all(static_cast<std::size_t>(n_tasks));
  for (int k = 0; k < n_tasks; ++k) all[static_cast<std::size_t>(k)] = k;
  submit(all);

  std::vector<bool> collected(jobs.size(), false);
  int n_collected = 0;
  try {
  auto last_queue_ok = Clock::now();
  while (n_collected < n_runs) {
    std::this_thread::sleep_for(std::chrono::duration<double>(o_.poll_s));
    for (int k = 0; k < n_tasks; ++k) {
      TaskState& t = tasks[static_cast<std::size_t>(k)];
      if (t.done) continue;
      bool all_there = true;
      for (int i = k * o_.runs_per_task; i < std::min(n_runs, (k + 1) * o_.runs_per_task); ++i) {
        if (!collected[static_cast<std::size_t>(i)] && std::filesystem::exists(trace_path(i))) {
          collected[static_cast<std::size_t>(i)] = true;
          ++n_collected;
          if (on_done) on_done(static_cast<std::size_t>(i));
        }
        all_there = all_there && collected[static_cast<std::size_t>(i)];
      }
      t.done = all_there;
    }
    if (n_collected == n_runs) break;

    const CommandResult q = run_command({"squeue", "-h", "-r", "--me", "-o", "%i|%T"}, 30.0);
    if (q.exit_code != 0) {
      if (since(last_queue_ok) > o_.controller_timeout_s)
        throw std::runtime_error("squeue failed for " + std::to_string(static_cast<int>(o_.controller_timeout_s)) +
                                 " s (--slurm-controller-timeout): " + first_line(q.output));
      continue;
    }
    last_queue_ok = Clock::now();
    std::map<std::string, std::string> queue;
    std::istringstream lines(q.output);
    for (std::string line; std::getline(lines, line);) {
      const auto bar = line.find('|');
      if (bar != std::string::npos) queue[line.substr(0, bar)] = line.substr(bar + 1);
    }
    std::vector<int> again;
    std::string why;
    for (int k = 0; k < n_tasks; ++k) {
      TaskState& t = tasks[static_cast<std::size_t>(k)];
      if (t.done) continue;
      const auto it = queue.find(t.key);
      if (it != queue.end()) {
        t.last_seen = Clock::now();
        if (it->second == "RUNNING" && !t.running) {
          t.running = true;
          t.running_since = Clock::now();
        }
        if (t.running && since(t.running_since) > o_.task_timeout_s) {
          run_command({"scancel", t.key}, 30.0);
          again.push_back(k);
          why = "ran over " + std::to_string(static_cast<int>(o_.task_timeout_s)) + " s (--slurm-task-timeout)";
        }
      } else if (since(t.last_seen) > o_.lost_grace_s) {
        again.push_back(k);
        why = "left the queue without its results (" + std::to_string(static_cast<int>(o_.lost_grace_s)) +
              " s, --slurm-lost-grace)";
      }
    }
    if (again.empty()) continue;
    for (const int k : again)
      if (tasks[static_cast<std::size_t>(k)].attempts >= o_.max_attempts) {
        const std::string line = last_log_line(log_path(k));
        throw std::runtime_error("task " + std::to_string(k) + " of " + step.string() + " " + why + " " +
                                 std::to_string(o_.max_attempts) + " time(s) (--slurm-attempts); its log " +
                                 log_path(k).string() + (line.empty() ? std::string(" is empty") : " ends: " + line));
      }
    std::cerr << "slurm: resubmitting task(s) " << array_list(again) << " of " << step.filename().string() << ": "
              << why << "\n";
    stats_.resubmitted += static_cast<long>(again.size());
    submit(again);
  }
  } catch (...) {
    // Nothing of this step keeps running: cancel what is still queued (its folder stays, for the logs).
    for (const auto& t : tasks)
      if (!t.done && !t.key.empty()) run_command({"scancel", t.key}, 30.0);
    throw;
  }

  std::vector<RunOutcome> out(jobs.size());
  for (int i = 0; i < n_runs; ++i) {
    RunOutcome& r = out[static_cast<std::size_t>(i)];
    r.trace = read_run_trace(trace_path(i));
    r.summary = summarize(r.trace);
    r.params = jobs[static_cast<std::size_t>(i)].scenario.params;
    if (jobs[static_cast<std::size_t>(i)].override_gains) r.params.gains = jobs[static_cast<std::size_t>(i)].gains;
    stats_.run_s += r.trace.wall_time_s;
  }
  if (!o_.keep_steps) {
    std::error_code ec;
    std::filesystem::remove_all(step, ec);
  }
  stats_.wall_s += since(start);
  return out;
}

}  // namespace hrcscan::experiments
