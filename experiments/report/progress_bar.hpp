#pragma once
// A one-line progress bar on stderr: "[#####.....]  37/120 evals  best cost 0.4123".
// Redraws in place on a terminal; on a pipe or file, prints a line every 10 %.

#include <string>

namespace hrcscan::experiments {

class ProgressBar {
 public:
  /// \param[in] total  the count at 100 %
  /// \param[in] label  what is counted ("evals", "runs")
  ProgressBar(long total, std::string label);
  /// Shows `done` of total and a note (e.g. the best cost so far).
  void update(long done, const std::string& note = "");
  /// Ends the line.
  void finish();

 private:
  long total_;
  std::string label_;
  bool tty_;
  long last_decile_ = -1;
  bool finished_ = false;
};

}  // namespace hrcscan::experiments
