#include "experiments/live/live_thread_priority.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace hrcscan::live {

ThreadPriority lower_this_thread() noexcept {
  ThreadPriority p;
  try {
    pthread_setname_np(pthread_self(), kLiveThreadName);
    sched_param sp{};
    sp.sched_priority = 0;
    const int idle_error = pthread_setschedparam(pthread_self(), SCHED_IDLE, &sp);
    if (idle_error == 0) {
      p.idle = true;
      p.how = "SCHED_IDLE";
      return p;
    }
    const std::string idle_why = std::string("SCHED_IDLE refused: ") + std::strerror(idle_error);
    if (::setpriority(PRIO_PROCESS, static_cast<id_t>(::gettid()), 19) == 0) {
      p.how = "nice 19 (" + idle_why + ")";
    } else {
      p.how = "normal priority (" + idle_why + "; nice 19 refused: " + std::strerror(errno) + ")";
    }
  } catch (...) {  // std::bad_alloc building the text
    p.how = "unknown";
  }
  return p;
}

}  // namespace hrcscan::live
