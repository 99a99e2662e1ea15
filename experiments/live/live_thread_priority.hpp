#pragma once
// The live view's threads run at the lowest priority Linux grants without privileges,
// so that serving a page never delays the control thread: SCHED_IDLE (a thread of any
// normal policy that wakes preempts it at once), or, where that is refused, nice 19.
// Threads inherit both, so the server's listening thread sets it before it starts
// httplib's worker pool; all of them are named kLiveThreadName (see /proc/PID/task).

#include <string>

namespace hrcscan::live {

inline constexpr const char* kLiveThreadName = "hrcscan-live";

struct ThreadPriority {
  bool idle = false;  ///< SCHED_IDLE was granted
  std::string how;    ///< "SCHED_IDLE", else what the thread got and why (one line)
};

/// Names the calling thread kLiveThreadName and lowers it: SCHED_IDLE, else nice 19
/// (setpriority on its TID), else left as it was; `how` says which and why.
ThreadPriority lower_this_thread() noexcept;

}  // namespace hrcscan::live
