#pragma once
// Shared pieces of the emulator tests: the EC66 model, a 20 ms control loop
// that stops at the first driver failure, and the latency bound.

#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <functional>
#include <string>
#include <thread>

#include "core/robot/interfaces.hpp"
#include "tests/emulator/ec_controller_emulator.hpp"

namespace hrcscan::emulator::testing {

inline std::string ec66_urdf() { return std::string(HRCSCAN_DATA_DIR) + "/robots/elite_ec66.urdf"; }

/// The URDF's home (scanning) joints: tcp at (0.45, 0.12152, 0.35) m, tool Z down.
inline JointVector ec66_home() {
  JointVector q;
  q << 0, -1.1850623, 0.9936606, 1.7621980, -1.5707963, 1.5707963;
  return q;
}

/// The EC emulator with the EC66 at its home joints.
inline EcEmulatorOptions ec66_home_emulator() {
  EcEmulatorOptions o;
  o.urdf = ec66_urdf();
  o.q0_rad = ec66_home();
  return o;
}

/// A fresh, empty directory for one test's files: <temp>/<prefix>_<pid>_<name>.
inline std::filesystem::path fresh_test_dir(const std::string& prefix, const std::string& name) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / (prefix + "_" + std::to_string(getpid()) + "_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline constexpr double kPeriod = 0.02;
/// Scheduling allowance on a loaded 2-core machine (and under sanitizers).
inline constexpr double kSlack = 0.025;

/// Runs `tick(k)` every 20 ms until it returns false or `max_ticks` pass.
/// Returns the steady-clock time of the failing tick (or of the end).
inline std::chrono::steady_clock::time_point run_loop(int max_ticks, const std::function<bool(int)>& tick,
                                                      int* ticks_run = nullptr) {
  auto next = std::chrono::steady_clock::now();
  int k = 0;
  for (; k < max_ticks; ++k) {
    if (!tick(k)) break;
    next += std::chrono::milliseconds(20);
    std::this_thread::sleep_until(next);
  }
  if (ticks_run) *ticks_run = k;
  return std::chrono::steady_clock::now();
}

/// Polls `done` every millisecond until it holds or `timeout_s` passes (what a receiver
/// thread takes in is not there after any fixed sleep on a loaded machine); returns `done()`.
inline bool wait_until(const std::function<bool()>& done, double timeout_s = 5.0) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (!done() && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return done();
}

inline double seconds_between(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

}  // namespace hrcscan::emulator::testing
