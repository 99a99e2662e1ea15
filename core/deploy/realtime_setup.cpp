#include "core/deploy/realtime_setup.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstring>

namespace hrcscan::deploy {
namespace {

std::string errno_text(int err) { return std::string(std::strerror(err)) + " (errno " + std::to_string(err) + ")"; }

/// A refusal: thrown, or a warning when best-effort.
void refuse(const DeployRealtime& rt, const std::string& what, std::vector<std::string>& warnings) {
  if (!rt.best_effort) throw RealtimeError("--realtime: " + what);
  warnings.push_back("--realtime (best effort): " + what + "; running without it");
}

int fifo(int priority) {
  sched_param sp{};
  sp.sched_priority = priority;
  return pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
}

void pin(const DeployRealtime& rt, std::vector<std::string>& warnings) {
  if (rt.cpu < 0) return;
  if (rt.cpu >= CPU_SETSIZE) {
    refuse(rt, "realtime.cpu " + std::to_string(rt.cpu) + " is beyond CPU_SETSIZE", warnings);
    return;
  }
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(static_cast<std::size_t>(rt.cpu), &set);
  if (const int e = pthread_setaffinity_np(pthread_self(), sizeof set, &set); e != 0)
    refuse(rt, "cannot pin the control thread to CPU " + std::to_string(rt.cpu) + " (realtime.cpu): " + errno_text(e),
           warnings);
}

}  // namespace

std::vector<std::string> check_realtime(const DeployRealtime& rt) {
  std::vector<std::string> warnings;
  if (!rt.enabled) return warnings;
  int policy = 0;
  sched_param old{};
  pthread_getschedparam(pthread_self(), &policy, &old);
  if (const int e = fifo(rt.priority); e != 0) {
    refuse(
        rt,
        "SCHED_FIFO priority " + std::to_string(rt.priority) + " (realtime.priority) not permitted: " + errno_text(e) +
            "; needs CAP_SYS_NICE or an RLIMIT_RTPRIO of at least " + std::to_string(rt.priority + 1) + " (ulimit -r)",
        warnings);
  } else {
    pthread_setschedparam(pthread_self(), policy, &old);  // taken for real by enter_realtime
  }
  if (rt.cpu >= 0) {
    cpu_set_t allowed;
    CPU_ZERO(&allowed);
    if (sched_getaffinity(0, sizeof allowed, &allowed) != 0 || rt.cpu >= CPU_SETSIZE ||
        !CPU_ISSET(static_cast<std::size_t>(rt.cpu), &allowed))
      refuse(rt, "realtime.cpu " + std::to_string(rt.cpu) + " is not a CPU this process may run on", warnings);
  }
  if (rt.lock_memory && mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
    const int e = errno;
    refuse(rt,
           "mlockall(MCL_CURRENT | MCL_FUTURE) (realtime.lock_memory) not permitted: " + errno_text(e) +
               "; needs CAP_IPC_LOCK or a larger RLIMIT_MEMLOCK (ulimit -l)",
           warnings);
  }
  return warnings;
}

std::vector<std::string> enter_realtime(const DeployRealtime& rt) {
  std::vector<std::string> warnings;
  if (!rt.enabled) return warnings;
  if (const int e = fifo(rt.priority); e != 0)
    refuse(rt, "SCHED_FIFO priority " + std::to_string(rt.priority) + " not permitted: " + errno_text(e), warnings);
  pin(rt, warnings);
  return warnings;
}

bool set_thread_fifo(int priority) noexcept { return fifo(priority) == 0; }

}  // namespace hrcscan::deploy
