#pragma once
// What `hrcscan deploy --realtime` asks of the OS for the control thread:
// SCHED_FIFO at realtime.priority, the thread pinned to realtime.cpp, and the
// process's memory locked (mlockall(MCL_CURRENT | MCL_FUTURE)) so that no tick
// waits for a page fault. The watchdog thread runs one priority above the
// control thread, so a control thread spinning at its priority cannot starve it;
// the log writer and the drivers' receive threads stay SCHED_OTHER (they are
// started before the control thread takes its priority).
//
// A request the OS refuses (no CAP_SYS_NICE and RLIMIT_RTPRIO below the priority,
// RLIMIT_MEMLOCK too small, a CPU not in the process's set) is a RealtimeError of
// one line naming the request and errno — deploy's exit 2 — unless
// realtime.best_effort, when it is a warning and the run goes on without it.

#include <stdexcept>
#include <string>
#include <vector>

#include "core/deploy/deploy_config.hpp"
#include "core/io/errors.hpp"

namespace hrcscan::deploy {

// RealtimeError (the OS's refusal, exit 2): core/io/errors.hpp, with the rest of the error family.

/// Checks, before any device is touched, that the OS grants `rt` (SCHED_FIFO is tried
/// on the calling thread and given back; memory is locked now, for the whole run).
/// Returns warnings for what best_effort let pass. Throws RealtimeError.
std::vector<std::string> check_realtime(const DeployRealtime& rt);

/// The calling thread becomes the control thread: SCHED_FIFO at rt.priority and pinned
/// to rt.cpu (if >= 0). Returns warnings (best_effort); throws RealtimeError.
std::vector<std::string> enter_realtime(const DeployRealtime& rt);

/// The calling thread to SCHED_FIFO at `priority` (the watchdog's); false if refused.
bool set_thread_fifo(int priority) noexcept;

}  // namespace hrcscan::deploy
