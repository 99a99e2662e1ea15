#include "experiments/cli/interrupt_guard.hpp"

#include <pthread.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>

namespace hrcscan::cli {
namespace {

std::atomic<bool> g_interrupted{false};
std::atomic<int> g_signal{0};
extern "C" void on_interrupt(int sig) {
  int none = 0;
  g_signal.compare_exchange_strong(none, sig);  // the first signal is the one named
  g_interrupted = true;
}

sigset_t interrupt_signals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGHUP);
  return set;
}

const char* name_of(int sig) {
  switch (sig) {
    case SIGINT:
      return "SIGINT";
    case SIGTERM:
      return "SIGTERM";
    case SIGHUP:
      return "SIGHUP";
    default:
      return "";
  }
}

}  // namespace

InterruptGuard::InterruptGuard() {
  g_interrupted = false;
  g_signal = 0;
  // The handler stays for a thread that was started before the guard (signals unblocked there).
  struct sigaction sa {};
  sa.sa_handler = on_interrupt;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, &old_int_);
  sigaction(SIGTERM, &sa, &old_term_);
  sigaction(SIGHUP, &sa, &old_hup_);
  const sigset_t set = interrupt_signals();
  pthread_sigmask(SIG_BLOCK, &set, &old_mask_);  // inherited by every thread started from here
  thread_ = std::thread([this] { wait_loop(); });
}

InterruptGuard::~InterruptGuard() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
  // A signal still pending is taken by the flag handler when unblocked, then the old ones return.
  pthread_sigmask(SIG_SETMASK, &old_mask_, nullptr);
  sigaction(SIGINT, &old_int_, nullptr);
  sigaction(SIGTERM, &old_term_, nullptr);
  sigaction(SIGHUP, &old_hup_, nullptr);
}

void InterruptGuard::on_second_interrupt(std::function<void()> action) {
  std::lock_guard<std::mutex> lock(action_mutex_);
  second_action_ = std::move(action);
}

void InterruptGuard::wait_loop() {
  pthread_setname_np(pthread_self(), "hrcscan-signals");  // what ps and /proc show for it
  const sigset_t set = interrupt_signals();
  const timespec poll{0, 100 * 1000 * 1000};  // to see stop_
  while (!stop_) {
    const int sig = sigtimedwait(&set, nullptr, &poll);
    if (sig <= 0) continue;
    if (!g_interrupted.load()) {
      on_interrupt(sig);
      continue;
    }
    // A second signal: the first one's orderly stop takes too long for the operator.
    std::function<void()> action;
    {
      std::lock_guard<std::mutex> lock(action_mutex_);
      action = second_action_;
    }
    char line[160];
    const int n = std::snprintf(line, sizeof line, "hrcscan: second %s: %s exiting now\n", name_of(sig),
                                action ? "stopping the robot and" : "");
    if (n > 0) (void)!::write(STDERR_FILENO, line, static_cast<std::size_t>(std::min<int>(n, sizeof line - 1)));
    if (action) action();
    std::_Exit(128 + sig);
  }
}

const std::atomic<bool>& InterruptGuard::flag() const { return g_interrupted; }

const char* InterruptGuard::signal_name() const { return name_of(g_signal.load()); }

bool InterruptibleRobot::send_target(const Pose& tcp_RB) {
  if (interrupted_ || stop_.load()) {
    if (!interrupted_) robot_.hold();
    interrupted_ = true;
    return false;
  }
  return robot_.send_target(tcp_RB);
}

}  // namespace hrcscan::cli
