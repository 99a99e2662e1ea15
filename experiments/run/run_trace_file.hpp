#pragma once
// A RunTrace as a file, bit for bit: what a cluster task sends back to the
// process that asked for the run (slurm_executor.hpp). Little-endian binary:
// the magic "HRCTRACE", a format version, then each column as a length and its
// raw values, then wall_time_s. The summary is not stored: summarize(trace)
// rebuilds it exactly. A new RunTrace column goes into both functions.

#include <filesystem>
#include <string>

#include "experiments/run/run_trace.hpp"

namespace hrcscan::experiments {

/// The file's bytes.
std::string run_trace_bytes(const RunTrace& trace);

/// Reads a file written from run_trace_bytes(). Throws InputError naming the file
/// if it is missing, truncated or not a trace.
RunTrace read_run_trace(const std::filesystem::path& path);

}  // namespace hrcscan::experiments
