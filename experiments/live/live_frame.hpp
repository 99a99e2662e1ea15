#pragma once
// One Server-Sent Events frame of the live view: the samples read since the last
// frame and the counters, as `data: {"records":[...],"counters":{...}}` and a blank line.

#include <string>
#include <vector>

#include "experiments/live/live_counters.hpp"
#include "experiments/live/live_sample.hpp"

namespace hrcscan::live {

/// The JSON object of the counters (NaN and -1, "not reported", as null).
void append_counters_json(const LiveCounters& c, std::string& out);

/// `{"records":[...],"counters":{...}}`.
std::string frame_json(const std::vector<LiveSample>& samples, const LiveCounters& counters);

/// The SSE event carrying frame_json: "data: " + json + "\n\n".
std::string sse_event(const std::vector<LiveSample>& samples, const LiveCounters& counters);

}  // namespace hrcscan::live
