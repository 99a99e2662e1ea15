#include "experiments/live/live_frame.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace hrcscan::live {

void append_counters_json(const LiveCounters& c, std::string& out) {
  char buf[256];
  auto count = [](long v, char* b, std::size_t size) {
    if (v < 0) return std::snprintf(b, size, "null");
    return std::snprintf(b, size, "%ld", v);
  };
  char ft[24], hl[24], late[32];
  count(c.ft_records_dropped, ft, sizeof ft);
  count(c.haptic_packets_lost, hl, sizeof hl);
  if (std::isfinite(c.lateness_p99_s))
    std::snprintf(late, sizeof late, "%.9g", c.lateness_p99_s);
  else
    std::snprintf(late, sizeof late, "null");
  const int n = std::snprintf(buf, sizeof buf,
                              "{\"ticks\":%ld,\"lateness_p99_s\":%s,\"ft_records_dropped\":%s,"
                              "\"haptic_packets_lost\":%s,\"view_missed\":%ld}",
                              c.ticks, late, ft, hl, c.view_missed);
  out.append(buf, static_cast<std::size_t>(n));
}

std::string frame_json(const std::vector<LiveSample>& samples, const LiveCounters& counters) {
  std::string out;
  out.reserve(64 + samples.size() * 300);
  out += "{\"records\":[";
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (i) out += ',';
    append_sample_json(samples[i], out);
  }
  out += "],\"counters\":";
  append_counters_json(counters, out);
  out += '}';
  return out;
}

std::string sse_event(const std::vector<LiveSample>& samples, const LiveCounters& counters) {
  return "data: " + frame_json(samples, counters) + "\n\n";
}

}  // namespace hrcscan::live
