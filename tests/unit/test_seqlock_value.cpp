// SeqlockValue, and the drivers' counters read through it: what a reader that must not
// disturb the control thread (the live view) copies is always a value one store wrote,
// never a mix of two, while the writer keeps storing; and at the end it is the last one.

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <thread>
#include <vector>

#include "core/drivers/byte_order.hpp"
#include "core/drivers/netft_sensor.hpp"
#include "core/io/seqlock_value.hpp"

namespace hrcscan {
namespace {

struct Counters {  // 5 words: a torn copy would mix two stores
  long a = 0, b = 0, c = 0, d = 0;
  std::uint32_t e = 0;
};

TEST(SeqlockValue, ReadersSeeWholeStoresInOrderWhileTheWriterStores) {
  SeqlockValue<Counters> value;
  EXPECT_EQ(value.load().a, 0);
  constexpr long kStores = 200000;
  std::atomic<bool> done{false};
  std::atomic<long> torn{0}, backwards{0}, reads{0};
  auto reader = [&] {
    long last = 0;
    while (!done.load(std::memory_order_acquire)) {
      const Counters c = value.load();
      if (c.b != 3 * c.a || c.c != -c.a || c.d != c.a + 7 * (c.a > 0) || c.e != static_cast<std::uint32_t>(c.a))
        torn.fetch_add(1);
      if (c.a < last) backwards.fetch_add(1);
      last = c.a;
      reads.fetch_add(1);
    }
  };
  std::thread r1(reader), r2(reader);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  for (long k = 1; k <= kStores; ++k) {
    value.store(Counters{k, 3 * k, -k, k + 7, static_cast<std::uint32_t>(k)});
    // Every 1000 stores, until the readers have read as often: they overlap the stores.
    while (k % 1000 == 0 && reads.load() < k / 1000 && std::chrono::steady_clock::now() < deadline)
      std::this_thread::yield();
  }
  done.store(true, std::memory_order_release);
  r1.join();
  r2.join();
  EXPECT_EQ(torn.load(), 0);
  EXPECT_EQ(backwards.load(), 0);
  EXPECT_GE(reads.load(), kStores / 1000);
  const Counters last = value.load();
  EXPECT_EQ(last.a, kStores);
  EXPECT_EQ(last.d, kStores + 7);
  EXPECT_EQ(value.stores(), static_cast<std::uint64_t>(kStores) + 1);  // and the constructor's
}

// NetFtSensor::stats() (what the live view reads each frame) while the receiver ingests
// records 1..N without the multiples of 10 and the control thread read()s: every copy is
// one the receiver published (dropped = (records + dropped) / 10), and the last is exact.
TEST(SeqlockValue, NetFtStatsReadByTheLiveSideMatchWhatTheReceiverCounted) {
  drivers::NetFtOptions options;
  options.stale_s = 1e9;
  drivers::NetFtSensor sensor(options);
  constexpr std::uint32_t kLast = 20000;
  std::atomic<bool> done{false};
  std::atomic<long> inconsistent{0}, snapshots{0};
  std::thread live([&] {
    while (!done.load(std::memory_order_acquire)) {
      const drivers::NetFtStats s = sensor.stats();
      const long seq = s.records + s.dropped;  // the newest rdt_sequence ingested (0: none yet)
      if (s.dropped != seq / 10 || s.out_of_order != 0) inconsistent.fetch_add(1);
      snapshots.fetch_add(1);
    }
  });
  std::vector<std::uint8_t> record(drivers::rdt::kRecordBytes, 0);
  auto ingest = [&](std::uint32_t seq) {
    drivers::store_be<std::uint32_t>(record.data(), seq);
    drivers::store_be<std::uint32_t>(record.data() + 4, seq);  // ft_sequence advances
    sensor.ingest(record.data(), record.size(), 1e-3 * seq);
  };
  ingest(1);  // before the control thread's first read(), which would fail (and stay failed) on none
  std::atomic<long> control_reads{0};
  std::thread control([&] {
    FtSample sample;
    while (!done.load(std::memory_order_acquire))
      if (sensor.read(sample)) control_reads.fetch_add(1);
  });
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  for (std::uint32_t seq = 2; seq <= kLast; ++seq) {
    if (seq % 10 != 0) ingest(seq);  // the multiples of 10 are lost on the wire
    // Every 500 records, until both other threads have had a go: the three overlap.
    const long k = seq / 500;
    while (seq % 500 == 0 && (control_reads.load() < k || snapshots.load() < k) &&
           std::chrono::steady_clock::now() < deadline)
      std::this_thread::yield();
  }
  done.store(true, std::memory_order_release);
  live.join();
  control.join();
  EXPECT_EQ(inconsistent.load(), 0) << "of " << snapshots.load() << " copies";
  EXPECT_GE(control_reads.load(), static_cast<long>(kLast / 500)) << sensor.last_error();
  const drivers::NetFtStats s = sensor.stats();
  EXPECT_EQ(s.records, static_cast<long>(kLast - kLast / 10));
  EXPECT_EQ(s.dropped, static_cast<long>(kLast / 10 - 1));  // 20000 itself was never followed
}

}  // namespace
}  // namespace hrcscan
