// Issue 23, item 7, labels `unit` and `security`: the tick ring's lossy readers copy
// through atomic words (a reader racing the producer gets a whole record or nothing,
// never a mix; ThreadSanitizer-clean: `scripts/test --tsan`), the status line never
// blocks the log writer, and the lateness percentiles live in bounded memory.

#include <gtest/gtest.h>
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <random>
#include <thread>
#include <vector>

#include "core/log/lateness_histogram.hpp"
#include "core/log/tick_log_thread.hpp"
#include "core/log/tick_ring.hpp"
#include "core/log/tick_status_thread.hpp"

namespace hrcscan {
namespace {

/// Record k's fields all derive from k: a torn copy mixes two records and shows.
void fill(std::uint64_t k, ControllerInput& in, ControllerOutput& out, TickTiming& timing) {
  const double x = static_cast<double>(k);
  in.t = x;
  in.tcp_RB.p = Vec3(x, 2 * x, 3 * x);
  in.haptic.p_TB = Vec3(-x, x, 0.5 * x);
  in.haptic_stamp = x + 0.25;
  out.cmd_RB.p = Vec3(4 * x, 5 * x, 6 * x);
  out.desired_force_n = -x;
  out.retract_m = 7 * x;
  timing.lateness_s = 1e-6 * x;
  timing.skipped = static_cast<long>(k);
}

bool consistent(const TickRecord& r) {
  const double x = static_cast<double>(r.index);
  return r.in.t == x && r.in.tcp_RB.p == Vec3(x, 2 * x, 3 * x) && r.in.haptic.p_TB == Vec3(-x, x, 0.5 * x) &&
         r.in.haptic_stamp == x + 0.25 && r.out.cmd_RB.p == Vec3(4 * x, 5 * x, 6 * x) && r.out.desired_force_n == -x &&
         r.out.retract_m == 7 * x && r.timing.lateness_s == 1e-6 * x && r.timing.skipped == static_cast<long>(r.index);
}

TEST(TickRingReaders, LossyReadersRacingTheProducerSeeWholeRecordsOnly) {
  TickRing ring(8);                          // small: the producer laps the readers all the time
  constexpr std::uint64_t kRecords = 20000;  // laps the 8 slots 2500 times (and quick under TSan)
  std::atomic<bool> done{false};
  std::atomic<long> torn{0}, seen{0}, backwards{0};
  auto reader = [&] {
    std::uint64_t last = 0;
    TickRecord r;
    while (!done.load(std::memory_order_acquire)) {
      if (!ring.read_latest(r)) continue;
      if (!consistent(r)) torn.fetch_add(1);
      if (r.index < last) backwards.fetch_add(1);
      last = r.index;
      seen.fetch_add(1);
    }
  };
  std::thread r1(reader), r2(reader);
  std::thread consumer([&] {  // the primary consumer: takes every record, in order
    TickRecord r;
    std::uint64_t next = 0;
    while (next < kRecords) {
      if (!ring.try_pop(r)) continue;
      if (r.index != next || !consistent(r)) torn.fetch_add(1);
      ++next;
    }
  });
  ControllerInput in;
  ControllerOutput out;
  TickTiming timing;
  for (std::uint64_t k = 0; k < kRecords;) {
    fill(k, in, out, timing);
    if (ring.try_push(in, out, timing)) ++k;
  }
  consumer.join();
  done = true;
  r1.join();
  r2.join();
  EXPECT_EQ(torn.load(), 0);
  EXPECT_EQ(backwards.load(), 0);
  EXPECT_GT(seen.load(), 0);
  TickRecord last;
  ASSERT_TRUE(ring.read_latest(last));
  EXPECT_EQ(last.index, kRecords - 1);
  EXPECT_TRUE(consistent(last));
  EXPECT_FALSE(ring.read(kRecords - 1 - ring.capacity(), last)) << "an overwritten record was returned";
  EXPECT_FALSE(ring.read(kRecords, last)) << "a record not written yet was returned";
}

TEST(TickStatusLine, ABlockedStatusLineNeverStopsTheLogWriter) {
  const int fd = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
  ASSERT_GE(fd, 0);
  TickLogThread log(fd, "/dev/null", 64);
  // The status line's output is a terminal paused with Ctrl-S: its first print never returns
  // until released.
  std::mutex m;
  std::condition_variable cv;
  bool released = false;
  std::atomic<long> entered{0};
  TickStatusThread status(log.ring(), std::chrono::milliseconds(1), [&](const TickRecord&) {
    entered.fetch_add(1);
    std::unique_lock<std::mutex> lock(m);
    cv.wait(lock, [&] { return released; });
  });
  ControllerInput in;
  ControllerOutput out;
  TickTiming timing;
  // 100 times the ring: the writer must keep draining it while the status line is stuck.
  // Pushed no faster than the writer drains (its backlog under 3/4 of the ring); a writer
  // that stops draining for 2 s is stuck.
  long pushed = 0;
  bool stuck = false;
  for (std::uint64_t k = 0; k < 6400 && !stuck; ++k) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
    while (log.ring().backlog() >= 48 && !(stuck = std::chrono::steady_clock::now() > deadline)) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    fill(k, in, out, timing);
    log.set_timing(timing);
    log.write(in, out);
    ++pushed;
  }
  EXPECT_FALSE(stuck) << "the log writer stopped draining the ring while the status line was blocked";
  EXPECT_EQ(log.failure(), nullptr) << log.failure();
  EXPECT_GE(entered.load(), 1) << "the status line never printed: the test proves nothing";
  {
    std::lock_guard<std::mutex> lock(m);
    released = true;
  }
  cv.notify_all();
  status.stop();
  const TickLogStats& stats = log.finish();
  EXPECT_EQ(stats.rows_written, pushed);
  EXPECT_EQ(stats.rows_dropped, 0);
  EXPECT_TRUE(stats.error.empty()) << stats.error;
}

TEST(TickStatusLine, PrintsTheNewestRecordsInOrderNeverTwice) {
  TickRing ring(16);
  std::vector<std::uint64_t> printed;
  std::mutex m;
  {
    TickStatusThread status(ring, std::chrono::milliseconds(1), [&](const TickRecord& r) {
      std::lock_guard<std::mutex> lock(m);
      printed.push_back(r.index);
    });
    ControllerInput in;
    ControllerOutput out;
    TickTiming timing;
    TickRecord r;
    for (std::uint64_t k = 0; k < 500; ++k) {
      fill(k, in, out, timing);
      ASSERT_TRUE(ring.try_push(in, out, timing));
      ASSERT_TRUE(ring.try_pop(r));  // the writer's part
      if (k % 50 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(3));
    }
    status.stop();  // prints the newest, if not yet
  }
  ASSERT_FALSE(printed.empty());
  EXPECT_TRUE(std::is_sorted(printed.begin(), printed.end()));
  EXPECT_EQ(std::adjacent_find(printed.begin(), printed.end()), printed.end()) << "a record printed twice";
  EXPECT_EQ(printed.back(), 499u);
}

TEST(LatenessHistogram, PercentilesWithinOneMicrosecondInFixedMemory) {
  LatenessHistogram h;
  EXPECT_TRUE(std::isnan(h.percentile(0.5)));
  EXPECT_TRUE(std::isnan(h.max()));
  std::mt19937_64 rng(7);
  std::lognormal_distribution<double> late(std::log(200e-6), 1.0);  // ~0.2 ms, a long tail
  std::vector<double> all;
  for (int k = 0; k < 200000; ++k) {
    const double v = std::min(late(rng), 0.2);
    all.push_back(v);
    h.add(v);
  }
  h.add(std::nan(""));  // ignored
  h.add(-1e-9);         // clock granularity: counts as 0
  all.push_back(0.0);
  std::sort(all.begin(), all.end());
  for (const double q : {0.5, 0.9, 0.99, 0.999}) {
    SCOPED_TRACE(q);
    const double exact = all[static_cast<std::size_t>(std::ceil(q * all.size())) - 1];
    const double got = h.percentile(q);
    EXPECT_GE(got, exact);  // the bin's upper edge: never optimistic
    EXPECT_LE(got - exact, exact < 10e-3 ? 1e-6 + 1e-12 : 100e-6 + 1e-12);
  }
  EXPECT_EQ(h.max(), all.back());
  EXPECT_EQ(h.count(), all.size());
  EXPECT_EQ(h.percentile(1.0), all.back());
  // Far beyond the bins: the maximum bounds the answer, exactly.
  LatenessHistogram wide;
  wide.add(3.0);
  EXPECT_EQ(wide.percentile(0.99), 3.0);
}

}  // namespace
}  // namespace hrcscan
