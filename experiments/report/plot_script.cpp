#include "experiments/report/plot_script.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>

namespace hrcscan::experiments {

std::filesystem::path scripts_dir() {
  if (const char* env = std::getenv("HRCSCAN_SCRIPTS")) return env;
  return HRCSCAN_SCRIPTS_DIR;
}

bool run_plot_script(const std::string& script, const std::vector<std::string>& args, std::string& error) {
  const std::string python = "/usr/bin/python3";
  const std::filesystem::path path = scripts_dir() / script;
  if (!std::filesystem::exists(python)) {
    error = python + " not found (install python3-matplotlib)";
    return false;
  }
  if (!std::filesystem::exists(path)) {
    error = "plot script " + path.string() + " not found";
    return false;
  }
  std::vector<std::string> argv_s = {python, path.string()};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid < 0) {
    error = "fork failed";
    return false;
  }
  if (pid == 0) {
    setenv("MPLBACKEND", "Agg", 1);
    execv(argv[0], argv.data());
    _exit(127);
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    error = script + " failed (exit " + std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + ")";
    return false;
  }
  return true;
}

}  // namespace hrcscan::experiments
