#pragma once
// Runs a program (no shell) and captures what it prints: how the Slurm executor
// talks to sbatch, squeue and scancel.

#include <string>
#include <vector>

namespace hrcscan::experiments {

struct CommandResult {
  int exit_code = -1;      ///< the program's exit code; -1 if it could not start, was killed or timed out
  bool timed_out = false;  ///< killed after the timeout
  std::string output;      ///< stdout and stderr, interleaved (for messages)
  std::string out;         ///< stdout alone (for what a program answers: sbatch's job id)
};

/// Runs argv[0] (searched in PATH) with argv, stdin from /dev/null; kills it
/// after `timeout_s` seconds.
CommandResult run_command(const std::vector<std::string>& argv, double timeout_s = 60.0);

/// The first line of `text` without its newline ("" for empty text).
std::string first_line(const std::string& text);

}  // namespace hrcscan::experiments
