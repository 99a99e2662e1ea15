// The Net F/T's RDT datagrams (UDP, from the network), as the receiver thread ingests
// them, with a read() (the tick's mean) between some of them. Input: a stream of
// datagrams, each a length byte (low 2 bits: that many 36-byte records; bit 7 set:
// bits 0-5 are a raw length, usually not whole records) followed by its bytes.
// The counters must stay consistent and a successful read finite.
#include <cmath>
#include <cstdint>
#include <cstdlib>

#include "core/drivers/netft_sensor.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace hrcscan::drivers;
  NetFtOptions options;
  options.counts_per_force = 1e6;
  options.counts_per_torque = 1e6;
  options.stale_s = 1e9;  // no wall-clock staleness in a fuzzer: the stream's own checks only
  NetFtSensor sensor(options);
  std::size_t at = 0;
  long datagrams = 0, malformed = 0;
  while (at < size) {
    const std::uint8_t k = data[at++];
    std::size_t n = (k & 0x80) ? (k & 0x3f) : (k & 3) * rdt::kRecordBytes;
    if (n > size - at) n = size - at;
    sensor.ingest(data + at, n, 0.001 * static_cast<double>(++datagrams));
    if (n == 0 || n % rdt::kRecordBytes != 0) ++malformed;
    at += n;
    const NetFtStats s = sensor.stats();
    if (s.records < 0 || s.out_of_order < 0 || s.dropped < 0 || s.malformed != malformed) std::abort();
    if (k & 0x40) {
      hrcscan::FtSample sample;
      if (sensor.read(sample)) {
        if (!sample.wrench_SS.force.allFinite() || !sample.wrench_SS.torque.allFinite() ||
            !std::isfinite(sample.stamp_s) || !(sample.force_min_SS.array() <= sample.force_max_SS.array()).all()) {
          std::abort();
        }
      } else if (sensor.last_error().empty()) {
        std::abort();
      }
    }
  }
  return 0;
}
