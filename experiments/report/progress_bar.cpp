#include "experiments/report/progress_bar.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace hrcscan::experiments {

ProgressBar::ProgressBar(long total, std::string label)
    : total_(std::max(1L, total)), label_(std::move(label)), tty_(isatty(STDERR_FILENO) != 0) {}

void ProgressBar::update(long done, const std::string& note) {
  const int width = 30;
  const long filled = std::clamp(done * width / total_, 0L, static_cast<long>(width));
  std::string bar(static_cast<std::size_t>(filled), '#');
  bar.append(static_cast<std::size_t>(width - filled), '.');
  const long decile = done * 10 / total_;
  if (!tty_ && decile == last_decile_ && done != total_) return;
  last_decile_ = decile;
  std::fprintf(stderr, "%s[%s] %4ld/%ld %s  %s%s", tty_ ? "\r" : "", bar.c_str(), done, total_, label_.c_str(),
               note.c_str(), tty_ ? "\033[K" : "\n");
  std::fflush(stderr);
}

void ProgressBar::finish() {
  if (tty_ && !finished_) std::fprintf(stderr, "\n");
  finished_ = true;
}

}  // namespace hrcscan::experiments
