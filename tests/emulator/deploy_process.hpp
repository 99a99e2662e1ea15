#pragma once
// An `hrcscan <verb>` (`hrcscan deploy` by default: DeployProcess) run as a
// child process for the tests, its stdout and stderr captured in files of a
// directory; killed if still running at the end.

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace hrcscan::emulator::testing {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

inline std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// A running `hrcscan <verb>` with its stderr captured.
class HrcscanProcess {
 public:
  HrcscanProcess(const std::string& verb, const std::vector<std::string>& args, const fs::path& dir)
      : err_(dir / "stderr.txt") {
    std::vector<std::string> argv_s = {std::string(HRCSCAN_BINARY_DIR) + "/bin/hrcscan", verb};
    argv_s.insert(argv_s.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : argv_s) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, (dir / "stdout.txt").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&actions, 2, err_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int rc = posix_spawn(&pid_, argv[0], &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (rc != 0) pid_ = -1;
  }
  ~HrcscanProcess() {
    if (pid_ > 0 && !exited_) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  bool running() {
    if (pid_ <= 0 || exited_) return false;
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) == pid_) {
      exited_ = true;
      code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      return false;
    }
    return true;
  }
  /// Exit code, or -1 if it did not exit within `timeout_s` (then it is killed).
  int wait(double timeout_s) {
    const auto deadline = Clock::now() + std::chrono::duration<double>(timeout_s);
    while (running()) {
      if (Clock::now() > deadline) return -1;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return code_;
  }
  void interrupt() { kill(pid_, SIGINT); }
  std::string stderr_text() const { return read_text(err_); }
  bool started() const { return pid_ > 0; }

 private:
  pid_t pid_ = -1;
  bool exited_ = false;
  int code_ = -1;
  fs::path err_;
};

/// A running `hrcscan deploy` with its stderr captured.
class DeployProcess : public HrcscanProcess {
 public:
  DeployProcess(const std::vector<std::string>& args, const fs::path& dir) : HrcscanProcess("deploy", args, dir) {}
};


}  // namespace hrcscan::emulator::testing
