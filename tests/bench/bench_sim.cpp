// The simulator's speed: one simulated second of the belly scan (arm, phantom,
// F/T sensor, operator, controller), reported as the real-time factor
// (`real_time_factor` = simulated seconds per CPU second; target >= 100 on one
// core), one physics step of the arm pressing a skin on the fast path and on
// Bullet's reference path, building a World with and without the robot read once
// and shared, and the resident memory over a 10-minute simulated scan (flat: no
// per-tick growth).

#include <benchmark/benchmark.h>
#include <sched.h>
#include <unistd.h>

#include <cstdio>
#include <memory>

#include "core/control/hybrid_controller.hpp"
#include "core/robot/kinematics.hpp"
#include "sim/arm_physics.hpp"
#include "sim/phantom_file.hpp"
#include "sim/robot_model.hpp"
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
  state.counters["real_time_factor"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["in_contact"] = s.world->last_tick_truth().contact_fraction;
  // The core it ran on (`taskset -c N` pins the run to one): on a shared VM the same
  // binary runs 1.4x slower at times, on either vCPU (see the README's figures).
  state.counters["cpu"] = sched_getcpu();
}
BENCHMARK(BM_BellyScanOneSimulatedSecond)->Unit(benchmark::kMillisecond);

// One 1 ms physics step of the arm held 6 mm into a flat 1000 N/m skin (μ 0.6):
// Arg 0 the fast path the World uses, Arg 1 Bullet's reference path
// (PhysicsOptions::bullet_joint_feedback; the same motion to rounding).
void BM_ArmPhysicsStepPressed(benchmark::State& state) {
  const auto urdf = sim::shipped_data_dir() / "robots" / "elite_ec66.urdf";
  const sim::ArmModel model = sim::load_arm_model(urdf);
  ChainKinematics chain(SerialChain::from_urdf_file(urdf, "", "tcp"));
  Eigen::VectorXd q(6), pressed_q(6);
  for (int i = 0; i < 6; ++i) q[i] = model.home_q[i];
  const Pose home = chain.fk(q);
  sim::PhantomSpec spec;
  spec.name = "flat";
  spec.position_RB = home.p - Vec3(0, 0, 0.01);
  spec.half_length_u_m = spec.half_length_v_m = 0.3;
  spec.stiffness_n_per_m = 1000.0;
  spec.damping_ns_per_m = 30.0;
  spec.friction_mu = 0.6;
  const sim::Phantom skin(spec, 0);
  Pose pressed = home;
  pressed.p.z() = spec.position_RB.z() - 0.006;
  if (!chain.ik(pressed, q, pressed_q)) {
    state.SkipWithError("IK failed");
    return;
  }
  sim::PhysicsOptions options;
  options.bullet_joint_feedback = state.range(0) == 1;
  sim::ArmPhysics arm(model, &skin, options);
  JointVector target;
  for (int i = 0; i < 6; ++i) target[i] = pressed_q[i];
  arm.set_motor_targets(target, JointVector::Zero());
  for (int k = 0; k < 1000; ++k) arm.step();  // press and settle
  for (auto _ : state) arm.step();
  state.counters["normal_force_n"] = arm.contact().normal_force_n;
  state.counters["cpu"] = sched_getcpu();
}
BENCHMARK(BM_ArmPhysicsStepPressed)->ArgName("reference")->Arg(0)->Arg(1);

// Building a World, what a tune does thousands of times: Arg 0 reads the robot's URDF itself
// (the arm and the chain), Arg 1 shares a RobotModel read once (sim/robot_model.hpp; what
// LocalExecutor and run_jobs do). The settling at the start pose is in both.
void BM_BuildWorld(benchmark::State& state) {
  const sim::WorldConfig cfg = sim::make_world_config("belly", "volunteer_a", sim::ScanMode::kHybrid, 1);
  const std::shared_ptr<const sim::RobotModel> robot = state.range(0) == 1 ? sim::load_robot_model(cfg) : nullptr;
  for (auto _ : state) {
    sim::World world(cfg, robot);
    benchmark::DoNotOptimize(world.start_q());
  }
}
BENCHMARK(BM_BuildWorld)->ArgName("shared")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// Reading the robot (both parses): what sharing saves per World.
void BM_LoadRobotModel(benchmark::State& state) {
  const sim::WorldConfig cfg = sim::make_world_config("belly", "volunteer_a", sim::ScanMode::kHybrid, 1);
  for (auto _ : state) benchmark::DoNotOptimize(sim::load_robot_model(cfg));
}
BENCHMARK(BM_LoadRobotModel)->Unit(benchmark::kMillisecond);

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
