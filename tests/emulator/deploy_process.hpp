#pragma once
// Child processes for the tests — any program (ChildProcess), an `hrcscan <verb>`
// (HrcscanProcess), `hrcscan deploy` (DeployProcess) — their stdout and stderr
// captured in files of a directory; killed if still running at the end.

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

/// A child process for the tests, stdout and stderr captured in files of `dir`;
/// killed if still running when destroyed.
class ChildProcess {
 public:
  /// argv[0] is the program's path. `env`: the child's whole environment (null:
  /// this process's).
  ChildProcess(std::vector<std::string> argv_s, const fs::path& dir, const std::vector<std::string>* env = nullptr)
      : err_(dir / "stderr.txt") {
    std::vector<char*> argv, envp;
    for (auto& a : argv_s) argv.push_back(a.data());
    argv.push_back(nullptr);
    std::vector<std::string> env_s = env ? *env : std::vector<std::string>{};
    for (auto& e : env_s) envp.push_back(e.data());
    envp.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, (dir / "stdout.txt").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&actions, 2, err_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int rc = posix_spawn(&pid_, argv[0], &actions, nullptr, argv.data(), env ? envp.data() : environ);
    posix_spawn_file_actions_destroy(&actions);
    if (rc != 0) pid_ = -1;
  }
  ~ChildProcess() {
    if (pid_ > 0 && !exited_) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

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
  /// Exit code, or -1 if still running after `timeout_s` (it is killed when destroyed).
  int wait(double timeout_s) {
    const auto deadline = Clock::now() + std::chrono::duration<double>(timeout_s);
    while (running()) {
      if (Clock::now() > deadline) return -1;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return code_;
  }
  /// True once stderr contains `text` (false if the process exits first or after `timeout_s`).
  bool wait_for_stderr(const std::string& text, double timeout_s) {
    const auto deadline = Clock::now() + std::chrono::duration<double>(timeout_s);
    for (;;) {
      if (stderr_text().find(text) != std::string::npos) return true;
      if (!running() || Clock::now() > deadline) return stderr_text().find(text) != std::string::npos;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  void signal(int sig) {
    if (pid_ > 0 && !exited_) kill(pid_, sig);
  }
  void interrupt() { signal(SIGINT); }
  std::string stderr_text() const { return read_text(err_); }
  bool started() const { return pid_ > 0; }
  pid_t pid() const { return pid_; }

 private:
  pid_t pid_ = -1;
  bool exited_ = false;
  int code_ = -1;
  fs::path err_;
};

/// A running `hrcscan <verb>`.
class HrcscanProcess : public ChildProcess {
 public:
  HrcscanProcess(const std::string& verb, const std::vector<std::string>& args, const fs::path& dir)
      : ChildProcess(argv_of(verb, args), dir) {}

 private:
  static std::vector<std::string> argv_of(const std::string& verb, const std::vector<std::string>& args) {
    std::vector<std::string> argv = {std::string(HRCSCAN_BINARY_DIR) + "/bin/hrcscan", verb};
    argv.insert(argv.end(), args.begin(), args.end());
    return argv;
  }
};

/// A running `hrcscan deploy` with its stderr captured.
class DeployProcess : public HrcscanProcess {
 public:
  DeployProcess(const std::vector<std::string>& args, const fs::path& dir) : HrcscanProcess("deploy", args, dir) {}
};

}  // namespace hrcscan::emulator::testing
