// The Slurm executor against a fake Slurm (tests/experiments/fake_slurm/ on PATH: sbatch,
// squeue, scancel, scontrol keeping a queue in a file), each failure mode of issue 23
// item 6: the job id comes from sbatch's stdout alone; a submission that timed out or
// failed after queuing is found by its tag, not submitted twice; squeue is asked at most
// every queue_poll_s; a requeued task's running time starts over; one odd listing does
// not make a task lost; SIGTERM cancels the arrays; a restarted master resumes the
// session and adopts its array. The test plays the tasks: it writes their traces and
// edits the queue. (The real thing, on a real Slurm: tests/cluster.)

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fcntl.h>
#include <fstream>
#include <future>
#include <sstream>
#include <thread>

#include "core/io/atomic_file.hpp"
#include "experiments/exec/parallel_runs.hpp"
#include "experiments/run/run_trace_file.hpp"
#include "experiments/run/scenario.hpp"
#include "experiments/exec/slurm_executor.hpp"

namespace hrcscan::experiments {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
const std::string kData = HRCSCAN_DATA_DIR;

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

int count_lines(const std::string& text) {
  int n = 0;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) n += line.empty() ? 0 : 1;
  return n;
}

class SlurmExecutorTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::path(HRCSCAN_BINARY_DIR) / "test_slurm_executor" / info->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "shared");
    fs::create_directories(dir_ / "slurm");
    ::setenv("FAKE_SLURM_DIR", (dir_ / "slurm").c_str(), 1);
    static const std::string path = std::string(HRCSCAN_SOURCE_DIR) + "/tests/experiments/fake_slurm:" +
                                    (std::getenv("PATH") ? std::getenv("PATH") : "/usr/bin:/bin");
    ::setenv("PATH", path.c_str(), 1);
    const Scenario s = load_scenario(kData + "/scenarios/tune_belly.yaml");
    jobs_ = {RunJob{s, false, {}}, RunJob{s, false, {}}};
    jobs_[1].scenario.world.seed = 2;
    o_.shared_dir = dir_ / "shared";
    o_.session_key = std::string("test\n") + info->name();
    o_.hrcscan = "/bin/true";
    o_.poll_s = 0.05;
    o_.queue_poll_s = 1.0;
    o_.lost_grace_s = 0.5;
    o_.submit_timeout_s = 1.0;
    o_.controller_timeout_s = 20.0;
  }

  fs::path state(const std::string& name) const { return dir_ / "slurm" / name; }
  fs::path step_dir(int step = 0) const {
    char name[32];
    std::snprintf(name, sizeof name, "step-%05d", step);
    return o_.shared_dir / slurm_session_name(o_.session_key) / name;
  }
  /// sbatch calls that submitted (not --test-only).
  int submissions() const { return count_lines(read_text(state("sbatch.log"))); }

  /// Rewrites the fake queue under its lock: `edit` gets and returns the lines.
  void edit_queue(const std::function<std::string(const std::string&)>& edit) const {
    const int fd = ::open(state("lock").c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    ASSERT_GE(fd, 0);
    ::flock(fd, LOCK_EX);
    const std::string text = edit(read_text(state("queue")));
    std::ofstream(state("queue"), std::ios::trunc) << text;
    ::close(fd);
  }
  void set_state(const std::string& key, const std::string& new_state) const {
    edit_queue([&](const std::string& text) {
      std::istringstream in(text);
      std::string out;
      for (std::string line; std::getline(in, line);) {
        if (line.rfind(key + "|", 0) == 0) {
          const auto a = line.find('|'), b = line.find('|', a + 1);
          line = line.substr(0, a + 1) + new_state + line.substr(b);
        }
        out += line + "\n";
      }
      return out;
    });
  }
  void drop(const std::string& key) const {
    edit_queue([&](const std::string& text) {
      std::istringstream in(text);
      std::string out;
      for (std::string line; std::getline(in, line);)
        if (line.rfind(key + "|", 0) != 0) out += line + "\n";
      return out;
    });
  }
  /// Task k (one run per task) ends: its trace, then out of the queue.
  void finish(int k, const std::string& job = "100") const {
    RunTrace t;
    t.push(0.0, -5.0, -5.0, 0.0, 1.0, 0.0, true);
    t.push(0.02, -5.0, -5.0, 0.0, 1.0, 0.0, true);
    write_file_atomically(step_dir() / ("run-" + std::to_string(k) + ".trace"), run_trace_bytes(t));
    drop(job + "_" + std::to_string(k));
  }
  /// Waits (10 s at most) until `ready()`.
  static bool wait_until(const std::function<bool()>& ready, double seconds = 10.0) {
    const auto until = Clock::now() + std::chrono::duration<double>(seconds);
    while (Clock::now() < until) {
      if (ready()) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return ready();
  }
  /// A master in a child process (for signals): runs the jobs, exits 0 (3 on an exception).
  pid_t master_in_a_child() {
    const pid_t pid = ::fork();
    if (pid != 0) return pid;
    try {
      SlurmExecutor ex(o_);
      ex.run(jobs_);
    } catch (...) {
      ::_exit(3);
    }
    ::_exit(0);
  }
  bool queued(const std::string& key) const { return read_text(state("queue")).find(key + "|") != std::string::npos; }

  fs::path dir_;
  std::vector<RunJob> jobs_;
  SlurmOptions o_;
};

TEST(SbatchJobId, FromStdoutsLastLineOnly) {
  EXPECT_EQ(parse_sbatch_job_id("123\n"), "123");
  EXPECT_EQ(parse_sbatch_job_id("123;cluster1\n"), "123");
  EXPECT_EQ(parse_sbatch_job_id("site banner\n4567\n\n"), "4567");
  EXPECT_EQ(parse_sbatch_job_id(""), "");
  EXPECT_EQ(parse_sbatch_job_id("Submitted batch job 12\n"), "");
  EXPECT_EQ(parse_sbatch_job_id("12a\n"), "");
}

TEST(SlurmSession, TheSameKeyNamesTheSameFolder) {
  EXPECT_EQ(slurm_session_name("a\nb"), slurm_session_name("a\nb"));
  EXPECT_NE(slurm_session_name("a\nb"), slurm_session_name("a\nc"));
  EXPECT_EQ(slurm_session_name("x").rfind("hrcscan-", 0), 0u);
}

TEST_F(SlurmExecutorTest, AWarningOnStderrDoesNotHideTheJobId) {
  std::ofstream(state("sbatch_stderr")) << "sbatch: warning: 12 nodes are drained\n";
  SlurmExecutor ex(o_);
  auto result = std::async(std::launch::async, [&] { return ex.run(jobs_); });
  ASSERT_TRUE(wait_until([&] { return queued("100_1"); }));
  finish(0);
  finish(1);
  const auto out = result.get();
  EXPECT_EQ(out.size(), 2u);
  EXPECT_EQ(submissions(), 1) << read_text(state("sbatch.log"));
  EXPECT_EQ(ex.stats().resubmitted, 0);
  EXPECT_NE(read_text(state("sbatch.log")).find("--comment=hrcscan:"), std::string::npos) << "tagged";
}

TEST_F(SlurmExecutorTest, ASbatchThatTimesOutAfterQueuingIsNotSubmittedAgain) {
  std::ofstream(state("sbatch_hang_once")) << "";
  SlurmExecutor ex(o_);
  auto result = std::async(std::launch::async, [&] { return ex.run(jobs_); });
  ASSERT_TRUE(wait_until([&] { return queued("100_1"); }));
  // Give it time to notice the timeout and look at the queue.
  ASSERT_TRUE(wait_until([&] { return ex.stats().adopted == 2; }, 15.0)) << read_text(state("sbatch.log"));
  finish(0);
  finish(1);
  EXPECT_EQ(result.get().size(), 2u);
  EXPECT_EQ(submissions(), 1) << "the tagged array was submitted twice";
  EXPECT_EQ(ex.stats().tasks, 0);
}

TEST_F(SlurmExecutorTest, ASbatchThatFailsAfterQueuingIsNotSubmittedAgain) {
  std::ofstream(state("sbatch_fail_once")) << "";
  SlurmExecutor ex(o_);
  auto result = std::async(std::launch::async, [&] { return ex.run(jobs_); });
  ASSERT_TRUE(wait_until([&] { return ex.stats().adopted == 2; }, 15.0));
  finish(0);
  finish(1);
  EXPECT_EQ(result.get().size(), 2u);
  EXPECT_EQ(submissions(), 1);
}

TEST_F(SlurmExecutorTest, SqueueIsAskedAtMostEveryQueuePollWhileResultsAreLookedForEveryPoll) {
  o_.queue_poll_s = 1.5;
  SlurmExecutor ex(o_);
  std::vector<double> seen(2, -1.0);
  const auto t0 = Clock::now();
  auto result = std::async(std::launch::async, [&] {
    return ex.run(jobs_, [&](std::size_t i) { seen[i] = std::chrono::duration<double>(Clock::now() - t0).count(); });
  });
  ASSERT_TRUE(wait_until([&] { return queued("100_1"); }));
  std::this_thread::sleep_for(std::chrono::milliseconds(2000));
  finish(0);
  std::this_thread::sleep_for(std::chrono::milliseconds(3000));
  finish(1);
  ASSERT_EQ(result.get().size(), 2u);
  std::vector<double> calls;
  std::istringstream log(read_text(state("squeue.log")));
  for (double t; log >> t;) calls.push_back(t);
  ASSERT_GE(calls.size(), 2u);
  for (std::size_t i = 1; i < calls.size(); ++i)
    EXPECT_GE(calls[i] - calls[i - 1], 1.5 - 0.02) << "squeue calls " << i - 1 << " and " << i;
  EXPECT_LE(calls.size(), 5u);  // ~5 s of waiting at one call per 1.5 s at most
  EXPECT_GE(seen[0], 0.0);
  EXPECT_LT(seen[0], seen[1]);
}

TEST_F(SlurmExecutorTest, ARequeuedTaskRunsItsTimeoutAgainFromItsNewStart) {
  o_.task_timeout_s = 4.0;
  SlurmExecutor ex(o_);
  auto result = std::async(std::launch::async, [&] { return ex.run(jobs_); });
  ASSERT_TRUE(wait_until([&] { return queued("100_1"); }));
  finish(1);
  set_state("100_0", "RUNNING");
  std::this_thread::sleep_for(std::chrono::seconds(3));
  set_state("100_0", "PENDING");  // requeued (a node failed): waits again
  std::this_thread::sleep_for(std::chrono::seconds(3));
  set_state("100_0", "RUNNING");
  std::this_thread::sleep_for(std::chrono::seconds(3));  // 9 s since it first ran, 3 s since it runs again
  finish(0);
  EXPECT_EQ(result.get().size(), 2u);
  EXPECT_EQ(read_text(state("scancel.log")), "") << "a requeued task was timed from its first start";
  EXPECT_EQ(submissions(), 1);
}

TEST_F(SlurmExecutorTest, ATaskRunningOverItsTimeoutIsCancelledAndResubmitted) {
  o_.task_timeout_s = 1.5;
  SlurmExecutor ex(o_);
  auto result = std::async(std::launch::async, [&] { return ex.run(jobs_); });
  ASSERT_TRUE(wait_until([&] { return queued("100_1"); }));
  finish(1);
  set_state("100_0", "RUNNING");
  ASSERT_TRUE(wait_until([&] { return queued("101_0"); }, 15.0));
  finish(0, "101");
  EXPECT_EQ(result.get().size(), 2u);
  EXPECT_NE(read_text(state("scancel.log")).find("100_0"), std::string::npos);
  EXPECT_EQ(ex.stats().resubmitted, 1);
}

TEST_F(SlurmExecutorTest, OneOddListingDoesNotMakeATaskLostTwoDo) {
  std::ofstream(state("squeue_empty_once")) << "";
  SlurmExecutor ex(o_);
  auto result = std::async(std::launch::async, [&] { return ex.run(jobs_); });
  ASSERT_TRUE(wait_until([&] { return queued("100_1"); }));
  ASSERT_TRUE(wait_until([&] { return !fs::exists(state("squeue_empty_once")); }));  // the odd listing was taken
  ASSERT_TRUE(wait_until([&] { return count_lines(read_text(state("squeue.log"))) >= 3; }));
  EXPECT_EQ(submissions(), 1) << "resubmitted after one empty listing";
  drop("100_1");  // really gone, without its results
  ASSERT_TRUE(wait_until([&] { return queued("101_1"); }, 15.0));
  EXPECT_NE(read_text(state("sbatch.log")).find("--array=1 "), std::string::npos);
  finish(0);
  finish(1, "101");
  EXPECT_EQ(result.get().size(), 2u);
  EXPECT_EQ(ex.stats().resubmitted, 1);
}

// A master that gets SIGTERM (scancel of the master job, a shutdown) cancels its arrays
// and then dies of the signal; the session stays for a restart. In a child process.
TEST_F(SlurmExecutorTest, SigtermCancelsTheArraysAndEndsTheMaster) {
  const pid_t pid = master_in_a_child();
  ASSERT_GT(pid, 0);
  ASSERT_TRUE(wait_until([&] { return queued("100_1"); }));
  ::kill(pid, SIGTERM);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGTERM) << "status " << status;
  EXPECT_NE(read_text(state("scancel.log")).find("100"), std::string::npos);
  EXPECT_FALSE(queued("100_0"));
  EXPECT_TRUE(fs::exists(step_dir() / "jobs.json")) << "the session is kept for a restart";
}

// A master killed outright (SIGKILL: nothing cancelled) is started again with the same
// command: it finds its session, takes the finished run's trace, adopts the array still
// queued for the other by its tag (no new sbatch), and removes the session at the end.
// While the first one lives, a second master of the same session is refused.
TEST_F(SlurmExecutorTest, ARestartedMasterResumesTheSessionAndAdoptsItsArray) {
  const pid_t pid = master_in_a_child();
  ASSERT_GT(pid, 0);
  ASSERT_TRUE(wait_until([&] { return queued("100_1"); }));
  try {
    SlurmExecutor twin(o_);
    ADD_FAILURE() << "a second master took the same session";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("another master"), std::string::npos) << e.what();
  }
  ::kill(pid, SIGKILL);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  finish(0);  // ran on while no master watched

  SlurmExecutor again(o_);
  auto result = std::async(std::launch::async, [&] { return again.run(jobs_); });
  ASSERT_TRUE(wait_until([&] { return again.stats().adopted == 1; }, 15.0));
  finish(1);
  EXPECT_EQ(result.get().size(), 2u);
  EXPECT_EQ(submissions(), 1) << "the restarted master submitted again";
  EXPECT_EQ(again.stats().resumed_runs, 1);
  const fs::path session = again.session_dir();
  EXPECT_EQ(session, step_dir().parent_path());
  EXPECT_TRUE(fs::exists(session));
}

TEST_F(SlurmExecutorTest, TheSessionIsRemovedAfterANormalEndAndKeptAfterAnException) {
  fs::path session;
  {
    SlurmExecutor ex(o_);
    session = ex.session_dir();
    auto result = std::async(std::launch::async, [&] { return ex.run(jobs_); });
    ASSERT_TRUE(wait_until([&] { return queued("100_1"); }));
    finish(0);
    finish(1);
    EXPECT_EQ(result.get().size(), 2u);
    EXPECT_TRUE(fs::exists(step_dir()));  // kept while the tune goes on: a restart reuses it
  }
  EXPECT_FALSE(fs::exists(session));
  try {
    SlurmExecutor ex(o_);
    throw std::runtime_error("the tune failed");
  } catch (const std::runtime_error&) {
  }
  EXPECT_TRUE(fs::exists(session)) << "removed although an exception ended the tune";
}

// A cluster task writes each run's trace when that run ends (run-task), not after all
// of its runs: the hand-over comes between one run and the next.
TEST(RunJobsEach, EachOutcomeIsHandedOverWhenItsRunEnds) {
  Scenario s = load_scenario(kData + "/scenarios/tune_belly.yaml");
  s.duration_s = 1.0;
  std::vector<RunJob> jobs = {RunJob{s, false, {}}, RunJob{s, false, {}}};
  std::vector<std::pair<std::size_t, Clock::time_point>> handed;
  const auto out = run_jobs_each(jobs, 1, [&](std::size_t i, const RunOutcome& o) {
    EXPECT_GT(o.trace.size(), 10u);
    handed.emplace_back(i, Clock::now());
  });
  ASSERT_EQ(handed.size(), 2u);
  ASSERT_NE(handed[0].first, handed[1].first);
  const double between = std::chrono::duration<double>(handed[1].second - handed[0].second).count();
  EXPECT_GE(between, 0.9 * out[handed[1].first].trace.wall_time_s) << "the first was handed over only at the end";
}

TEST(AtomicFile, TemporaryNamesCarryHostPidAndARandomPart) {
  char host[256] = "";
  ::gethostname(host, sizeof host - 1);
  const fs::path a = temporary_name("/x/run-1.trace"), b = temporary_name("/x/run-1.trace");
  EXPECT_NE(a, b);
  const std::string name = a.filename().string();
  EXPECT_EQ(name.rfind("run-1.trace.tmp.", 0), 0u) << name;
  EXPECT_NE(name.find(std::string(".") + host + "."), std::string::npos) << name;
  EXPECT_NE(name.find("." + std::to_string(::getpid()) + "."), std::string::npos) << name;
}

// A write the file system refuses (here RLIMIT_FSIZE; a full disk or a quota alike) shows
// at flush or close: commit() throws naming the file, and neither it nor a temporary is left.
TEST(AtomicFile, AWriteTheFileSystemRefusesThrowsAndLeavesNothing) {
  const fs::path dir = fs::path(HRCSCAN_BINARY_DIR) / "test_slurm_executor" / "atomic";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path path = dir / "big.trace";
  struct sigaction ignore {
  }, old{};
  ignore.sa_handler = SIG_IGN;
  sigaction(SIGXFSZ, &ignore, &old);
  rlimit before{};
  ::getrlimit(RLIMIT_FSIZE, &before);
  rlimit small = before;
  small.rlim_cur = 4096;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  bool threw = false;
  std::string what;
  try {
    write_file_atomically(path, std::string(100000, 'x'));
  } catch (const std::exception& e) {
    threw = true;
    what = e.what();
  }
  ::setrlimit(RLIMIT_FSIZE, &before);
  sigaction(SIGXFSZ, &old, nullptr);
  EXPECT_TRUE(threw);
  EXPECT_NE(what.find("big.trace"), std::string::npos) << what;
  EXPECT_TRUE(fs::is_empty(dir)) << "something was left behind";
}

}  // namespace
}  // namespace hrcscan::experiments
