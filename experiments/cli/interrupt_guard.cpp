#include "experiments/cli/interrupt_guard.hpp"

namespace hrcscan::cli {
namespace {

std::atomic<bool> g_interrupted{false};
extern "C" void on_interrupt(int) { g_interrupted = true; }

}  // namespace

InterruptGuard::InterruptGuard() {
  g_interrupted = false;
  struct sigaction sa {};
  sa.sa_handler = on_interrupt;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, &old_int_);
  sigaction(SIGTERM, &sa, &old_term_);
}

InterruptGuard::~InterruptGuard() {
  sigaction(SIGINT, &old_int_, nullptr);
  sigaction(SIGTERM, &old_term_, nullptr);
}

const std::atomic<bool>& InterruptGuard::flag() const { return g_interrupted; }

bool InterruptibleRobot::send_target(const Pose& tcp_RB) {
  if (interrupted_ || stop_.load()) {
    if (!interrupted_) robot_.hold();
    interrupted_ = true;
    return false;
  }
  return robot_.send_target(tcp_RB);
}

}  // namespace hrcscan::cli
