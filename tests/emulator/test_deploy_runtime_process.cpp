// `hrcscan deploy` as a process against the emulators: the runtime around the
// loop. SIGTERM and SIGHUP stop like Ctrl-C (the arm gets `stop`, the tick log is
// complete, exit 0, the signal named in the summary); a tick log that cannot be
// written refuses to start (/dev/full) or stops the run (a reader that goes away)
// with the reason, exit 1; --realtime refused by the OS is one line and exit 2.

#include <gtest/gtest.h>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "tests/emulator/deploy_rig.hpp"

namespace hrcscan::emulator {
namespace {

using namespace testing;
namespace fs = std::filesystem;

nlohmann::json summary_of(const fs::path& dir, const std::string& log_stem = "log") {
  std::ifstream in(dir / (log_stem + ".summary.json"));
  return nlohmann::json::parse(in, nullptr, false);
}

void expect_signal_stops_safely(int sig, const std::string& name) {
  DeployRig rig(name);
  const fs::path config = rig.write_config();
  DeployProcess deploy({"--config", config.string(), kUnvalidated}, rig.dir());
  ASSERT_TRUE(rig.wait_streaming(deploy, 25)) << deploy.stderr_text();
  const auto t_sig = Clock::now();
  deploy.signal(sig);
  const int code = deploy.wait(15.0);
  const std::string err = deploy.stderr_text();
  EXPECT_EQ(code, 0) << err;
  EXPECT_NE(err.find("interrupted (" + name + "): stopped safely"), std::string::npos) << err;
  // The arm was told to stop: TT buffer cleared, then stop, after the signal.
  const auto cleared = rig.ec().last_call_time("tt_clear_servo_joint_buf");
  ASSERT_TRUE(cleared.has_value()) << err;
  EXPECT_GT(*cleared, t_sig);
  const auto stopped = rig.ec().last_call_time("stop");
  ASSERT_TRUE(stopped.has_value()) << err;
  EXPECT_GT(*stopped, t_sig);
  EXPECT_FALSE(rig.ec().tt_active());
  // The log is complete: every tick the deploy ran is a row, and the summary says why it ended.
  const LogSummary log = summarize_log(rig.dir() / "log.csv");
  EXPECT_GE(log.rows, 25u);
  EXPECT_EQ(log.ok_rows, log.rows);
  EXPECT_EQ(static_cast<long>(log.rows), reported_ticks(err)) << err;
  const nlohmann::json summary = summary_of(rig.dir());
  ASSERT_FALSE(summary.is_discarded());
  EXPECT_EQ(summary["ended"], "interrupted");
  EXPECT_EQ(summary["interrupted_by"], name);
  EXPECT_EQ(summary["log_rows"], static_cast<long>(log.rows));
  EXPECT_EQ(summary["log_rows_dropped"], 0);
  EXPECT_TRUE(summary["log_error"].is_null());
  // The streams' counters, as the closing line prints them.
  ASSERT_TRUE(summary["ft"].is_object() && summary["haptic"].is_object()) << summary.dump();
  EXPECT_GT(summary["ft"]["records"].get<long>(), 0);
  EXPECT_GT(summary["haptic"]["packets"].get<long>(), 0);
  EXPECT_EQ(summary["haptic"]["bad_mac"], 0);
  EXPECT_NE(err.find("F/T " + std::to_string(summary["ft"]["records"].get<long>()) + " records"), std::string::npos)
      << err;
  EXPECT_NE(err.find("haptic " + std::to_string(summary["haptic"]["packets"].get<long>()) + " packets"),
            std::string::npos)
      << err;
}

TEST(DeployRuntime, SigtermStopsSafelyAndCompletesTheLog) { expect_signal_stops_safely(SIGTERM, "SIGTERM"); }
TEST(DeployRuntime, SighupStopsSafelyAndCompletesTheLog) { expect_signal_stops_safely(SIGHUP, "SIGHUP"); }

TEST(DeployRuntime, AClosedStderrPipeDoesNotKillTheRun) {
  // stderr into a pipe whose reader is gone (`| tee` killed): SIGPIPE is ignored, the run
  // goes on to its duration and stops the arm.
  DeployRig rig("sigpipe");
  const fs::path config = rig.write_config();
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  ::close(fds[0]);
  std::vector<std::string> args = {std::string(HRCSCAN_BINARY_DIR) + "/bin/hrcscan",
                                   "deploy",
                                   "--config",
                                   config.string(),
                                   "--duration",
                                   "1",
                                   kUnvalidated};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[1], 2);  // stderr: the pipe with no reader
  posix_spawn_file_actions_addclose(&actions, fds[1]);
  pid_t pid = -1;
  ASSERT_EQ(posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&actions);
  ::close(fds[1]);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  EXPECT_TRUE(WIFEXITED(status)) << "killed by signal " << (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  EXPECT_EQ(WEXITSTATUS(status), 0);
  EXPECT_TRUE(rig.ec().last_call_time("stop").has_value());
  const LogSummary log = summarize_log(rig.dir() / "log.csv");
  EXPECT_GE(log.rows, 40u);
}

TEST(DeployRuntime, ALogThatCannotBeWrittenRefusesToStart) {
  DeployRig rig("dev_full");
  const fs::path config = rig.write_config();
  fs::create_symlink("/dev/full", rig.dir() / "full.csv");
  DeployProcess deploy({"--config", config.string(), "--log", (rig.dir() / "full.csv").string(), kUnvalidated},
                       rig.dir());
  const int code = deploy.wait(15.0);
  const std::string err = deploy.stderr_text();
  EXPECT_EQ(code, 1) << err;
  EXPECT_NE(err.find("tick log: cannot write"), std::string::npos) << err;
  EXPECT_NE(err.find("No space left on device"), std::string::npos) << err;
  EXPECT_TRUE(rig.ec().tt_targets_deg().empty());  // the arm never moved
}

TEST(DeployRuntime, ALogWriteErrorDuringTheRunStopsSafelyWithTheReason) {
  // The log is a FIFO read by a process that goes away after 20 kB: the writer's next
  // write fails (EPIPE), and the run stops naming it.
  DeployRig rig("fifo");
  const fs::path config = rig.write_config();
  const fs::path fifo = rig.dir() / "fifo.csv";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  std::thread reader([&] {
    const int fd = ::open(fifo.c_str(), O_RDONLY);
    char buf[4096];
    std::size_t total = 0;
    while (total < 20000) {
      const ssize_t n = ::read(fd, buf, sizeof buf);
      if (n <= 0) break;
      total += static_cast<std::size_t>(n);
    }
    ::close(fd);
  });
  DeployProcess deploy({"--config", config.string(), "--log", fifo.string(), kUnvalidated}, rig.dir());
  const int code = deploy.wait(20.0);
  reader.join();
  const std::string err = deploy.stderr_text();
  EXPECT_EQ(code, 1) << err;
  EXPECT_NE(err.find("stopped: tick log: cannot write"), std::string::npos) << err;
  EXPECT_NE(err.find("Broken pipe"), std::string::npos) << err;
  const auto stopped = rig.ec().last_call_time("stop");
  ASSERT_TRUE(stopped.has_value()) << err;
  EXPECT_FALSE(rig.ec().tt_active());
  const nlohmann::json summary = summary_of(rig.dir(), "fifo");
  ASSERT_FALSE(summary.is_discarded());
  EXPECT_EQ(summary["stop_reason"], "log_failure");
  EXPECT_NE(summary["log_error"].get<std::string>().find("Broken pipe"), std::string::npos);
}

TEST(DeployRuntime, RealtimeRefusedByTheOsIsOneLineAndExitTwo) {
  DeployRig rig("rt_refused");
  const fs::path config = rig.write_config();
  // Without CAP_SYS_NICE (and RLIMIT_RTPRIO 0) SCHED_FIFO is refused, even to root.
  const std::vector<std::string> argv = {
      "/usr/bin/setpriv", "--bounding-set", "-sys_nice",
      "--inh-caps",       "-sys_nice",      std::string(HRCSCAN_BINARY_DIR) + "/bin/hrcscan",
      "deploy",           "--config",       config.string(),
      "--realtime",       kUnvalidated};
  if (!fs::exists(argv[0])) GTEST_SKIP() << "no setpriv";
  ChildProcess deploy(argv, rig.dir());
  const int code = deploy.wait(15.0);
  const std::string err = deploy.stderr_text();
  EXPECT_EQ(code, 2) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 2) << err;  // the unvalidated-gains note, then the refusal
  EXPECT_NE(err.find("--realtime: SCHED_FIFO priority 80 (realtime.priority) not permitted"), std::string::npos) << err;
  EXPECT_TRUE(rig.ec().methods().empty());  // refused before any device was touched
  EXPECT_FALSE(fs::exists(rig.dir() / "log.csv"));
}

TEST(DeployRuntime, RealtimeBestEffortWarnsAndRuns) {
  DeployRig rig("rt_best_effort");
  const fs::path config = rig.write_config(0.05, "", "", "realtime: {best_effort: true, cpu: 1000}\n");
  DeployProcess deploy({"--config", config.string(), "--realtime", "--duration", "0.5", "--quiet", kUnvalidated},
                       rig.dir());
  const int code = deploy.wait(20.0);
  const std::string err = deploy.stderr_text();
  EXPECT_EQ(code, 0) << err;
  EXPECT_NE(err.find("--realtime (best effort): realtime.cpu 1000 is not a CPU this process may run on"),
            std::string::npos)
      << err;
}

TEST(DeployRuntime, ABadRealtimeKeyExitsTwoNamingIt) {
  DeployRig rig("rt_bad");
  const fs::path config = rig.write_config(0.05, "", "", "realtime: {max_consecutive_overruns: 0}\n");
  DeployProcess deploy({"--config", config.string(), kUnvalidated}, rig.dir());
  const int code = deploy.wait(15.0);
  const std::string err = deploy.stderr_text();
  EXPECT_EQ(code, 2) << err;
  EXPECT_NE(err.find("realtime.max_consecutive_overruns"), std::string::npos) << err;
  EXPECT_TRUE(rig.ec().methods().empty());
}

}  // namespace
}  // namespace hrcscan::emulator
