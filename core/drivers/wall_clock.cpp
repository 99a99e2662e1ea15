#include "core/drivers/wall_clock.hpp"

#include <cerrno>
#include <ctime>

namespace hrcscan::drivers {

// libstdc++'s steady_clock is CLOCK_MONOTONIC: its time_since_epoch() is that clock's reading.
static_assert(std::chrono::steady_clock::is_steady);

double WallClock::now() { return std::chrono::duration<double>(std::chrono::steady_clock::now() - epoch_).count(); }

void WallClock::sleep_until(double t_s) {
  const auto target =
      epoch_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(t_s));
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(target.time_since_epoch()).count();
  if (ns <= 0) return;
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(ns / 1000000000);
  ts.tv_nsec = static_cast<long>(ns % 1000000000);
  // An absolute deadline: an interrupted sleep resumes towards the same instant.
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

}  // namespace hrcscan::drivers
