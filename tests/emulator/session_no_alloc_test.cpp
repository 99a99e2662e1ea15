// Proves that a whole deploy tick allocates nothing on the control thread: a
// Session with the real drivers (EliteRobot, NetFtSensor, the haptic UDP
// receiver) against the emulators, logging through the TickLogThread. The global
// operator new is replaced by one that counts the allocations of the calling
// thread while its flag is up: the emulators' and the log writer's threads
// allocate freely and are not counted.

#include <gtest/gtest.h>

#include <cstdlib>
#include <new>

#include <fcntl.h>

#include "core/log/tick_log_thread.hpp"
#include "tests/emulator/in_process_deploy.hpp"

namespace {
thread_local bool t_counting = false;
std::atomic<long> g_allocations{0};
}  // namespace

#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

void* operator new(std::size_t n) {
  if (t_counting) g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace hrcscan::emulator {
namespace {

using namespace testing;

TEST(RealTime, ADeployTickAllocatesNothing) {
  DeployRig rig("no_alloc");
  InProcessDeploy d(rig.write_config());
  const int fd = ::open((rig.dir() / "log.csv").c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  ASSERT_GE(fd, 0);
  TickLogThread log(fd, "log.csv", 4096);
  SessionOptions opt;
  opt.period_s = d.cfg.period_s;
  opt.duration_s = 4.0;  // 200 ticks: in contact with the rig's spring surface from about tick 5
  Session session(d.devices->robot(), d.devices->ft(), *d.haptic, d.devices->clock(), *d.controller, opt);
  session.set_sink(&log);
  long ticks = 0, counted = 0;
  session.set_observer([&](const ControllerInput&, const ControllerOutput&) {
    // The first ticks may size what they use once (the warm-up); every later one must not allocate.
    if (++ticks == 20) t_counting = true;
    if (t_counting) ++counted;
  });
  const long before = g_allocations.load();
  const SessionResult r = session.run();
  t_counting = false;
  const long allocations = g_allocations.load() - before;
  EXPECT_EQ(r.stop, SafetyReason::kOk) << r.reason;
  EXPECT_GE(counted, 150);
  EXPECT_EQ(allocations, 0) << allocations << " allocations in " << counted << " ticks";
  const TickLogStats& stats = log.finish();
  EXPECT_TRUE(stats.error.empty()) << stats.error;
  EXPECT_EQ(stats.rows_written, r.ticks);
}

TEST(RealTime, TheCounterCountsOnThisThreadOnly) {
  t_counting = true;
  void* p = ::operator new(16);
  t_counting = false;
  ::operator delete(p);
  const long before = g_allocations.load();
  std::thread([] {
    void* q = ::operator new(16);
    ::operator delete(q);
  }).join();
  EXPECT_EQ(g_allocations.load(), before);
  EXPECT_GE(before, 1);
}

}  // namespace
}  // namespace hrcscan::emulator
