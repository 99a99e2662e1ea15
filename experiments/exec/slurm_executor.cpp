#include "experiments/exec/slurm_executor.hpp"

#include <fcntl.h>
#include <pwd.h>
#include <sys/file.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <exception>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "core/io/atomic_file.hpp"
#include "core/io/input_error.hpp"
#include "experiments/exec/run_recipe.hpp"
#include "experiments/run/run_trace_file.hpp"
#include "experiments/exec/subprocess.hpp"

namespace hrcscan::experiments {
namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

void sleep_s(double s) { std::this_thread::sleep_for(std::chrono::duration<double>(s)); }

// The signals that end a master, caught while an executor lives: the handler only
// records which; run() cancels the arrays and then ends the process with it.
constexpr int kSignals[] = {SIGINT, SIGTERM, SIGHUP};
std::atomic<int> g_signal{0};
struct sigaction g_old[3];
bool g_installed[3] = {false, false, false};
extern "C" void on_signal(int sig) { g_signal.store(sig); }

void take_signals() {
  g_signal.store(0);
  for (int i = 0; i < 3; ++i) {
    struct sigaction now {};
    sigaction(kSignals[i], nullptr, &now);
    if (now.sa_handler == SIG_IGN) continue;  // nohup: stay deaf to it
    struct sigaction sa {};
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    g_installed[i] = sigaction(kSignals[i], &sa, &g_old[i]) == 0;
  }
}

void give_signals_back() {
  for (int i = 0; i < 3; ++i)
    if (g_installed[i]) {
      sigaction(kSignals[i], &g_old[i], nullptr);
      g_installed[i] = false;
    }
}

const char* signal_name(int sig) {
  switch (sig) {
    case SIGINT:
      return "SIGINT";
    case SIGTERM:
      return "SIGTERM";
    case SIGHUP:
      return "SIGHUP";
    default:
      return "a signal";
  }
}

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

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// One line of `squeue -r -o %i|%T|%F|%k`: an array task, its state, its array's job id, its tag.
struct QueueEntry {
  std::string state, job, tag;
};

std::map<std::string, QueueEntry> parse_queue(const std::string& text) {
  std::map<std::string, QueueEntry> queue;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    const auto a = line.find('|');
    const auto b = a == std::string::npos ? a : line.find('|', a + 1);
    const auto c = b == std::string::npos ? b : line.find('|', b + 1);
    if (c == std::string::npos) continue;
    queue[line.substr(0, a)] =
        QueueEntry{line.substr(a + 1, b - a - 1), line.substr(b + 1, c - b - 1), line.substr(c + 1)};
  }
  return queue;
}

struct TaskState {
  std::string job;  ///< the array's job id
  std::string key;  ///< "<job id>_<array index>" as squeue -r prints it
  int attempts = 0;
  bool running = false;
  Clock::time_point running_since;
  int absent_listings = 0;  ///< consecutive queue listings without it
  Clock::time_point absent_since;
  bool done = false;
};

/// scancel of these job ids (nothing to do: exit code 0).
CommandResult cancel_jobs(const std::set<std::string>& jobs) {
  if (jobs.empty()) return CommandResult{0, false, "", ""};
  std::vector<std::string> argv = {"scancel"};
  argv.insert(argv.end(), jobs.begin(), jobs.end());
  return run_command(argv, 30.0);
}

}  // namespace

struct SlurmExecutor::Step {
  std::filesystem::path dir;
  std::string name;
  int n_runs = 0, n_tasks = 0, runs_per_task = 1;
  std::vector<TaskState> tasks;
  std::vector<bool> collected;
  int n_collected = 0;
  int submissions = 0;   ///< of this step, by this master: the next tag's number
  bool resumed = false;  ///< an earlier master's folder of the same runs
  std::filesystem::path trace(int i) const { return dir / ("run-" + std::to_string(i) + ".trace"); }
  std::filesystem::path log(int k) const { return dir / ("task-" + std::to_string(k) + ".out"); }

  /// Takes the traces that are there; a task is done when all its runs' are.
  void collect(const std::function<void(std::size_t)>& on_done) {
    for (int k = 0; k < n_tasks; ++k) {
      TaskState& t = tasks[static_cast<std::size_t>(k)];
      if (t.done) continue;
      bool all_there = true;
      for (int i = k * runs_per_task; i < std::min(n_runs, (k + 1) * runs_per_task); ++i) {
        if (!collected[static_cast<std::size_t>(i)] && std::filesystem::exists(trace(i))) {
          collected[static_cast<std::size_t>(i)] = true;
          ++n_collected;
          if (on_done) on_done(static_cast<std::size_t>(i));
        }
        all_there = all_there && collected[static_cast<std::size_t>(i)];
      }
      t.done = all_there;
    }
  }
  /// What a queue listing says of the tasks still to finish: those to submit again (why
  /// in `why`), a task over its time cancelled first. A task in the queue is timed from
  /// when it is seen to run (pending again, requeued: it starts over); one missing from
  /// two listings lost_grace_s apart is lost, a single odd listing is not enough.
  std::vector<int> to_resubmit(const std::map<std::string, QueueEntry>& queue, const SlurmOptions& o,
                               std::string& why) {
    std::vector<int> again;
    for (int k = 0; k < n_tasks; ++k) {
      TaskState& t = tasks[static_cast<std::size_t>(k)];
      if (t.done) continue;
      if (const auto it = queue.find(t.key); it != queue.end()) {
        t.absent_listings = 0;
        const bool running = it->second.state == "RUNNING" || it->second.state == "COMPLETING";
        if (running && !t.running) t.running_since = Clock::now();
        t.running = running;
        if (t.running && since(t.running_since) > o.task_timeout_s) {
          run_command({"scancel", t.key}, 30.0);
          again.push_back(k);
          why = "ran over " + std::to_string(static_cast<int>(o.task_timeout_s)) + " s (--slurm-task-timeout)";
        }
        continue;
      }
      if (t.absent_listings++ == 0) t.absent_since = Clock::now();
      if (t.absent_listings >= 2 && since(t.absent_since) >= o.lost_grace_s) {
        again.push_back(k);
        why = "left the queue without its results (" + std::to_string(static_cast<int>(o.lost_grace_s)) +
              " s, --slurm-lost-grace)";
      }
    }
    return again;
  }
  /// The array jobs with a task still to finish.
  std::set<std::string> open_jobs() const {
    std::set<std::string> ids;
    for (const auto& t : tasks)
      if (!t.done && !t.job.empty()) ids.insert(t.job);
    return ids;
  }
};

void check_slurm_controller() {
  const CommandResult r = run_command({"scontrol", "ping"}, 30.0);
  if (r.exit_code != 0 || r.output.find("is UP") == std::string::npos)
    throw std::runtime_error("Slurm controller unreachable (scontrol ping: " +
                             (r.output.empty() ? std::string("no answer") : first_line(r.output)) + ")");
}

std::string parse_sbatch_job_id(const std::string& stdout_text) {
  std::istringstream lines(stdout_text);
  std::string last;
  for (std::string line; std::getline(lines, line);) {
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ' || line.back() == '\t')) line.pop_back();
    if (!line.empty()) last = line;
  }
  const std::string id = last.substr(0, last.find(';'));  // "123;cluster"
  if (id.empty() || id.size() > 18 || id.find_first_not_of("0123456789") != std::string::npos) return "";
  return id;
}

std::string slurm_session_name(const std::string& session_key) {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a, 64 bits: a name, not a secret
  for (const unsigned char c : session_key) {
    h ^= c;
    h *= 1099511628211ull;
  }
  std::string user;
  if (const passwd* pw = ::getpwuid(::geteuid()); pw != nullptr && pw->pw_name != nullptr)
    user = pw->pw_name;
  else
    user = std::to_string(::geteuid());
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return "hrcscan-" + user + "-" + hex;
}

SlurmExecutor::SlurmExecutor(SlurmOptions options) : o_(std::move(options)) {
  if (o_.shared_dir.empty()) throw InputError("--shared", "the slurm executor needs a shared folder");
  if (!std::filesystem::is_directory(o_.shared_dir))
    throw InputError("--shared", "shared folder '" + o_.shared_dir.string() + "' does not exist");
  if (o_.session_key.empty()) throw std::invalid_argument("SlurmOptions::session_key is empty");
  o_.shared_dir = std::filesystem::absolute(o_.shared_dir);
  if (o_.runs_per_task < 1) throw InputError("--slurm-runs-per-task", "expected >= 1");
  if (o_.max_attempts < 1) throw InputError("--slurm-attempts", "expected >= 1");
  if (!(o_.task_timeout_s > 0.0)) throw InputError("--slurm-task-timeout", "expected > 0 s");
  if (!(o_.queue_poll_s >= 1.0)) throw InputError("--slurm-queue-poll", "expected >= 1 s (the controller is shared)");
  if (!(o_.submit_timeout_s > 0.0)) throw InputError("--slurm-submit-timeout", "expected > 0 s");
  if (!(o_.poll_s > 0.0)) throw std::invalid_argument("SlurmOptions::poll_s must be > 0");
  if (o_.hrcscan.empty()) o_.hrcscan = std::filesystem::read_symlink("/proc/self/exe");
  check_slurm_controller();
  // Partition, time and memory as sbatch will see them, before anything is written.
  std::vector<std::string> test = {"sbatch", "--test-only"};
  for (const auto& a : sbatch_resources(o_)) test.push_back(a);
  test.insert(test.end(), {"--wrap", "true"});
  const CommandResult r = run_command(test, 30.0);
  if (r.exit_code != 0)
    throw InputError("--slurm-partition/--slurm-time/--slurm-mem", "sbatch refuses them: " + first_line(r.output));

  session_ = o_.shared_dir / slurm_session_name(o_.session_key);
  std::filesystem::create_directories(session_);
  const std::filesystem::path lock = session_ / "master.lock";
  lock_fd_ = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (lock_fd_ < 0) throw std::runtime_error(lock.string() + ": cannot open (" + std::strerror(errno) + ")");
  if (::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
    ::close(lock_fd_);
    throw std::runtime_error(session_.string() + ": another master holds this session (the same tune running twice?)");
  }
  exceptions_at_start_ = std::uncaught_exceptions();
  last_queue_poll_ = Clock::now() - std::chrono::hours(1);  // the first listing may come at once
  take_signals();
}

SlurmExecutor::~SlurmExecutor() {
  give_signals_back();
  if (lock_fd_ >= 0) ::close(lock_fd_);
  // A signal after the last step (nothing of ours queued): it still ends the process.
  if (const int sig = g_signal.exchange(0); sig != 0) std::raise(sig);
  // An exception on its way: the restarted master resumes from what is there.
  if (std::uncaught_exceptions() > exceptions_at_start_ || o_.keep_steps) return;
  std::error_code ec;
  std::filesystem::remove_all(session_, ec);
}

std::string SlurmExecutor::query_queue(bool& ok) {
  // At most every queue_poll_s, whoever asks: a signal cuts the wait short.
  while (since(last_queue_poll_) < o_.queue_poll_s && g_signal.load() == 0) sleep_s(0.05);
  last_queue_poll_ = Clock::now();
  ++stats_.queue_polls;
  const CommandResult q = run_command({"squeue", "-h", "-r", "--me", "--name=hrcscan-tune", "-o", "%i|%T|%F|%k"}, 30.0);
  ok = q.exit_code == 0;
  return ok ? q.out : q.output;
}

std::string SlurmExecutor::submit(Step& step, const std::vector<int>& which) {
  const std::string tag =
      "hrcscan:" + session_.filename().string() + ":" + step.name + ":sub-" + std::to_string(step.submissions++);
  const auto take = [&](const std::string& id, bool adopted) {
    for (const int k : which) {
      TaskState& t = step.tasks[static_cast<std::size_t>(k)];
      t.job = id;
      t.key = id + "_" + std::to_string(k);
      ++t.attempts;
      t.running = false;
      t.absent_listings = 0;
    }
    (adopted ? stats_.adopted : stats_.tasks) += static_cast<long>(which.size());
    return id;
  };
  // The array this tag names, if it is queued (an earlier master's, or a timed-out sbatch's).
  const auto find_tagged = [&]() -> std::string {
    bool ok = false;
    const std::string text = query_queue(ok);
    if (!ok) return "";
    for (const auto& [key, e] : parse_queue(text))
      if (e.tag == tag && !e.job.empty()) return e.job;
    return "";
  };
  if (step.resumed) {
    const std::string id = find_tagged();
    if (!id.empty()) {
      std::cerr << "slurm: " << step.name << ": adopting job " << id << " (" << tag << ") of an earlier master\n";
      return take(id, true);
    }
  }
  std::vector<std::string> argv = {"sbatch",
                                   "--parsable",
                                   "--job-name=hrcscan-tune",
                                   "--comment=" + tag,
                                   "--array=" + array_list(which),
                                   "--output=" + (step.dir / "task-%a.out").string(),
                                   "--open-mode=append"};
  for (const auto& a : sbatch_resources(o_)) argv.push_back(a);
  argv.insert(argv.end(), {"--wrap", "exec " + quoted(o_.hrcscan) + " run-task " + quoted(step.dir)});
  const auto first_try = Clock::now();
  for (;;) {
    const CommandResult r = run_command(argv, o_.submit_timeout_s);
    if (r.exit_code == 0) {
      const std::string id = parse_sbatch_job_id(r.out);
      if (!id.empty()) return take(id, false);
    }
    // Failed, timed out or unreadable: the controller may have queued it all the same.
    if (const std::string id = find_tagged(); !id.empty()) {
      std::cerr << "slurm: sbatch did not answer a job id (" << first_line(r.output) << "); job " << id
                << " carries its tag: not submitted again\n";
      return take(id, true);
    }
    if (g_signal.load() != 0) interrupted(step, g_signal.load());
    if (since(first_try) > o_.controller_timeout_s)
      throw std::runtime_error("sbatch failed for " + std::to_string(static_cast<int>(o_.controller_timeout_s)) +
                               " s (--slurm-controller-timeout): " + first_line(r.output));
    sleep_s(1.0);
  }
}

void SlurmExecutor::interrupted(Step& step, int sig) {
  const std::set<std::string> jobs = step.open_jobs();
  const CommandResult r = cancel_jobs(jobs);
  std::string ids;
  for (const auto& j : jobs) ids += (ids.empty() ? "" : ",") + j;
  std::cerr << "slurm: " << signal_name(sig) << ": "
            << (jobs.empty() ? std::string("no array was running")
                             : (r.exit_code == 0 ? "cancelled job(s) " : "scancel failed for job(s) ") + ids)
            << "; " << session_.string() << " is kept: the same command resumes it\n";
  give_signals_back();
  std::raise(sig);  // the default action ends the process as the signal meant to
  throw std::runtime_error(std::string("interrupted (") + signal_name(sig) + ")");
}

std::vector<RunOutcome> SlurmExecutor::run(const std::vector<RunJob>& jobs,
                                           const std::function<void(std::size_t)>& on_done) {
  const auto start = Clock::now();
  if (jobs.empty()) return {};
  Step step;
  char step_name[32];
  std::snprintf(step_name, sizeof step_name, "step-%05ld", stats_.steps++);
  step.name = step_name;
  step.dir = session_ / step_name;
  step.runs_per_task = o_.runs_per_task;
  step.n_runs = static_cast<int>(jobs.size());
  step.n_tasks = (step.n_runs + o_.runs_per_task - 1) / o_.runs_per_task;
  step.tasks.resize(static_cast<std::size_t>(step.n_tasks));
  step.collected.assign(jobs.size(), false);

  nlohmann::json manifest = {{"runs_per_task", o_.runs_per_task}, {"runs", nlohmann::json::array()}};
  for (const auto& job : jobs) manifest["runs"].push_back(run_recipe(job));
  const std::string manifest_text = manifest.dump(1) + "\n";
  if (std::filesystem::is_directory(step.dir)) {
    // An earlier master's step: the same runs (resume with its traces), or not ours any more.
    step.resumed = read_text(step.dir / "jobs.json") == manifest_text;
    if (!step.resumed) std::filesystem::remove_all(step.dir);
  }
  if (!step.resumed) {
    std::filesystem::create_directories(step.dir);
    write_file_atomically(step.dir / "jobs.json", manifest_text);
  }
  step.collect(on_done);
  if (step.resumed) stats_.resumed_runs += step.n_collected;

  try {
    std::vector<int> pending;
    for (int k = 0; k < step.n_tasks; ++k)
      if (!step.tasks[static_cast<std::size_t>(k)].done) pending.push_back(k);
    if (g_signal.load() != 0) interrupted(step, g_signal.load());  // came between two steps
    if (!pending.empty()) submit(step, pending);
    auto last_queue_ok = Clock::now();
    while (step.n_collected < step.n_runs) {
      if (g_signal.load() != 0) interrupted(step, g_signal.load());
      sleep_s(o_.poll_s);
      if (g_signal.load() != 0) interrupted(step, g_signal.load());
      step.collect(on_done);
      if (step.n_collected == step.n_runs || since(last_queue_poll_) < o_.queue_poll_s) continue;

      bool ok = false;
      const std::string text = query_queue(ok);
      if (!ok) {
        if (since(last_queue_ok) > o_.controller_timeout_s)
          throw std::runtime_error("squeue failed for " + std::to_string(static_cast<int>(o_.controller_timeout_s)) +
                                   " s (--slurm-controller-timeout): " + first_line(text));
        continue;
      }
      last_queue_ok = Clock::now();
      step.collect(on_done);  // what ended between the look at the files and the listing
      std::string why;
      std::vector<int> again = step.to_resubmit(parse_queue(text), o_, why);
      step.collect(on_done);  // confirmed: still no results
      std::erase_if(again, [&](int k) { return step.tasks[static_cast<std::size_t>(k)].done; });
      if (again.empty()) continue;
      for (const int k : again)
        if (step.tasks[static_cast<std::size_t>(k)].attempts >= o_.max_attempts) {
          const std::string line = last_log_line(step.log(k));
          throw std::runtime_error("task " + std::to_string(k) + " of " + step.dir.string() + " " + why + " " +
                                   std::to_string(o_.max_attempts) + " time(s) (--slurm-attempts); its log " +
                                   step.log(k).string() + (line.empty() ? std::string(" is empty") : " ends: " + line));
        }
      std::cerr << "slurm: resubmitting task(s) " << array_list(again) << " of " << step.name << ": " << why << "\n";
      stats_.resubmitted += static_cast<long>(again.size());
      submit(step, again);
    }
  } catch (...) {
    // Nothing of this step keeps running: cancel what is still queued (its folder stays, for the logs).
    cancel_jobs(step.open_jobs());
    throw;
  }

  std::vector<RunOutcome> out(jobs.size());
  for (int i = 0; i < step.n_runs; ++i) {
    RunOutcome& r = out[static_cast<std::size_t>(i)];
    r.trace = read_run_trace(step.trace(i));
    r.summary = summarize(r.trace);
    r.params = jobs[static_cast<std::size_t>(i)].scenario.params;
    if (jobs[static_cast<std::size_t>(i)].override_gains) r.params.gains = jobs[static_cast<std::size_t>(i)].gains;
    stats_.run_s += r.trace.wall_time_s;
  }
  stats_.wall_s += since(start);
  return out;
}

}  // namespace hrcscan::experiments
