// The simulator's speed: one simulated second of the belly scan (arm, phantom,
// F/T sensor, operator, controller), reported as the real-time factor
// (`real_time_factor` = simulated seconds per CPU second; target >= 100 on one
// core), and the resident memory over a 10-minute simulated scan (flat: no
// per-tick growth).

#include <benchmark/benchmark.h>
#include <sched.h>
#include <unistd.h>

#include <cstdio>
#include <memory>

#include "core/control/hybrid_controller.hpp"
#include "sim/world.hpp"

namespace {

using namespace hrcscan;

struct Scan {
  std::unique_ptr<sim::World> world;
  std::unique_ptr<HybridController> controller;
};

Scan make_belly_scan() {
  sim::WorldConfig cfg = sim::make_world_config("belly", "volunteer_a", sim::ScanMode::kHybrid, 1);
  cfg.start_height_m = 0.005;
  Scan s;
  s.world = std::make_unique<sim::World>(cfg);
  Parameters p;
  p.load.gravity_n = s.world->arm().load_mass_kg() * 9.81;
  p.load.com_SS = s.world->arm().load_com_SS();
  p.load.force_bias_SS = cfg.ft.force_bias_n;
  p.load.torque_bias_SS = cfg.ft.torque_bias_nm;
  p.gains.kp = 0.1;  // steady gains: the bench times a scan in contact, not a limit cycle
  p.gains.ki = 1.0;
  p.gains.kd = 0.0;
  s.controller = std::make_unique<HybridController>(ControllerConfig{}, p);
  s.world->run_ticks(*s.controller, 150, nullptr, false);  // 3 s: approach and touch
  return s;
}

double rss_kib() {
  long pages = 0, resident = 0;
  FILE* f = std::fopen("/proc/self/statm", "r");
  if (!f) return 0.0;
  if (std::fscanf(f, "%ld %ld", &pages, &resident) != 2) resident = 0;
  std::fclose(f);
  return static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGESIZE)) / 1024.0;
}

void BM_BellyScanOneSimulatedSecond(benchmark::State& state) {
  Scan s = make_belly_scan();
  for (auto _ : state) s.world->run_ticks(*s.controller, 50, nullptr, false);
  state.counters["real_time_factor"] = benchmark::Counter(static_cast<double>(state.iterations()),
                                                          benchmark::Counter::kIsRate);
  state.counters["in_contact"] = s.world->last_tick_truth().contact_fraction;
  // The core it ran on (`taskset -c N` pins the run to one): on a shared VM the same
  // binary runs 1.4x slower at times, on either vCPU (see the README's figures).
  state.counters["cpu"] = sched_getcpu();
}
BENCHMARK(BM_BellyScanOneSimulatedSecond)->Unit(benchmark::kMillisecond);

void BM_BellyScanTenMinutesMemory(benchmark::State& state) {
  for (auto _ : state) {
    Scan s = make_belly_scan();
    s.world->run_ticks(*s.controller, 3000, nullptr, false);  // the first simulated minute
    const double after_1_min = rss_kib();
    s.world->run_ticks(*s.controller, 27000, nullptr, false);  // nine more
    const double after_10_min = rss_kib();
    state.counters["rss_after_1_min_kib"] = after_1_min;
    state.counters["rss_after_10_min_kib"] = after_10_min;
    state.counters["rss_growth_kib"] = after_10_min - after_1_min;
  }
  state.counters["real_time_factor"] =
      benchmark::Counter(600.0 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_BellyScanTenMinutesMemory)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace
