// Integration: `hrcscan deploy` against the three emulators with sim::World
// supplying the contact physics behind them, a 10 s scan of the belly phantom
// (belly_hrc's operator, the default controller with the tuned gains of
// data/params/tuned.yaml — what a user deploys — starting 4 mm above the skin,
// so the 10 s hold the touch, settling and stroking); every metric must match a
// pure simulator run of the same scenario within 10 % (or a small absolute floor).
//
// The world is lock-stepped to the command stream: each TT joint target the
// EC emulator receives becomes the world's target, played by the world as the EC
// plays its TT buffer at the deploy file's lookahead (20 ms, and the shipped deploy
// file's 0.1 s; the pure run has the same timing block), and one control period
// of physics runs; then the world's joints go out on the monitor port, its tick-mean
// F/T reading as Net F/T records, its operator's stylus as a haptic packet —
// the same sequence of world calls as the pure simulator's Session, but every
// value through the real drivers, sockets and wire formats.

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>

#include "core/config/parameters_file.hpp"
#include "core/io/csv_table.hpp"
#include "core/robot/kinematics.hpp"
#include "experiments/run/run_metrics.hpp"
#include "experiments/run/scenario.hpp"
#include "experiments/run/scenario_run.hpp"
#include "sim/world.hpp"
#include "tests/emulator/deploy_process.hpp"
#include "tests/emulator/ec_controller_emulator.hpp"
#include "tests/emulator/emulator_test_support.hpp"
#include "tests/emulator/haptic_emulator.hpp"
#include "tests/emulator/netft_emulator.hpp"

namespace hrcscan::emulator {
namespace {

using namespace testing;
constexpr double kDeg = 3.14159265358979323846 / 180.0;
constexpr double kScanS = 10.0;

struct TickTruthRow {
  double normal_n = 0.0;
  double contact = 0.0;
  double angle_rad = 0.0;
  Vec3 tcp_p = Vec3::Zero();  ///< what the world published: the TCP position ...
  Vec3 force = Vec3::Zero();  ///< ... and the F/T force
};

/// The pure run's TT switches for the EC model of this run (HRCSCAN_EC_MODEL): a clear that
/// ends TT takes no target for ~0.1 s after it (the emulator's 0.06 s settle, seen at the next
/// tick, then the init's reply at the one after: the driver skips four targets, the fifth goes).
std::string tt_model_timing() {
  const EcTtBehaviour b = ec_tt_model_from_env();
  return b.clear_ends_tt ? std::string(", tt_clear_ends: true, tt_reinit_s: 0.09") : std::string();
}

/// |deploy − sim| <= max(relative · |sim|, floor).
void expect_close(const char* key, double deploy, double sim, double floor, double relative = 0.10) {
  if (std::isnan(sim) || std::isnan(deploy)) {
    EXPECT_EQ(std::isnan(sim), std::isnan(deploy)) << key << ": deploy " << deploy << ", sim " << sim;
    return;
  }
  const double tol = std::max(relative * std::fabs(sim), floor);
  EXPECT_NEAR(deploy, sim, tol) << key;
  std::printf("  %-24s deploy %10.4f   sim %10.4f   (|diff| %.4f, allowed %.4f)\n", key, deploy, sim,
              std::fabs(deploy - sim), tol);
}

struct DeployAttempt {
  experiments::RunSummary summary;
  long late_advances = 0;  ///< world advances that took > 15 ms
  long stale_ticks = 0;    ///< ticks whose logged pose or F/T is not what the world published for them
};

/// One `hrcscan deploy` run against the emulators, the world lock-stepped behind them.
void run_deploy_once(const experiments::Scenario& scenario, const experiments::RunOutcome& pure,
                     const std::string& controller_yaml, DeployAttempt& out) {
  // The same world behind the emulators.
  const fs::path dir = fs::temp_directory_path() / ("hrcscan_deploy_sim_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  sim::World world(scenario.world);
  ChainKinematics chain(SerialChain::from_urdf_file(ec66_urdf()));

  EcEmulatorOptions eo;
  eo.urdf = ec66_urdf();
  eo.q0_rad = world.start_q();
  EcControllerEmulator ec(eo);
  NetFtEmulatorOptions fo;
  fo.periodic = false;
  // Fine counts (1e-8 N, 1e-9 N·m; the probe's readings stay within the int32 range) so the
  // wire adds no noise the pure run does not have.
  fo.counts_per_force = 1e8;
  fo.counts_per_torque = 1e9;
  NetFtEmulator ft(fo);
  std::uint16_t haptic_port;
  {
    drivers::Socket probe = drivers::udp_bind("127.0.0.1", 0);
    haptic_port = drivers::local_port(probe);
  }
  HapticEmulatorOptions ho;
  ho.port = haptic_port;
  ho.rate_hz = 0.0;
  HapticEmulator haptic(ho);

  std::vector<TickTruthRow> truth;
  std::atomic<bool> stop{false};
  std::string sim_error;
  double max_advance_s = 0.0, sum_advance_s = 0.0;
  long late_advances = 0;  // a world step that may have finished after the next tick read
  std::thread sim_thread([&] {
    RobotState state;
    FtSample f;
    HapticReading h;
    auto publish = [&] {
      world.read_state(state);
      world.read(f);
      world.read(h);
      ec.set_measured_joints(state.q);
      ft.publish(f.wrench_SS, 20);
      haptic.send_now(h.sample, world.now());
      const sim::TickTruth& t = world.last_tick_truth();
      truth.push_back(
          {t.normal_force_n, t.contact_fraction, world.tool_normal_angle_rad(), state.tcp_RB.p, f.wrench_SS.force});
    };
    publish();
    std::size_t next = 0;
    long clears_seen = 0;
    std::vector<double> deg;
    auto last = Clock::now();
    while (!stop) {
      if (ec.wait_target(next, deg, 0.001)) {
        const auto got = Clock::now();
        ++next;
        Eigen::VectorXd q(6);
        for (int i = 0; i < 6; ++i) q[i] = deg[static_cast<std::size_t>(i)] * kDeg;
        const Pose target = chain.fk(q);
        // The driver's brake (tt_clear_servo_joint_buf before this target) empties the
        // world's TT buffer, as the EC's own.
        const auto calls = ec.methods();
        const long clears = std::count(calls.begin(), calls.end(), std::string("tt_clear_servo_joint_buf"));
        if (clears > clears_seen) {
          world.brake();
          clears_seen = clears;
        }
        if (!world.send_target(target) && sim_error.empty()) sim_error = world.last_error();
        world.sleep_until(world.now() + scenario.world.control_period_s);
        publish();
        last = Clock::now();
        const double took = seconds_between(got, last);
        if (took > 0.015) ++late_advances;
        max_advance_s = std::max(max_advance_s, took);
        sum_advance_s += took;
      } else if (!ec.tt_active() && Clock::now() - last > std::chrono::milliseconds(22) &&
                 Clock::now() - last < std::chrono::milliseconds(100) &&
                 (clears_seen > 0 || ec.calls("tt_clear_servo_joint_buf") > 0)) {
        // A clear that ended TT (the EC model's): no target comes while the driver sets TT up
        // again, but the world goes on, the arm resting where the clear stopped it, as the pure
        // run's timing (tt_clear_ends) has it. One period per missed target, 2 ms after it was due.
        const long clears = ec.calls("tt_clear_servo_joint_buf");
        if (clears > clears_seen) {
          world.brake();
          clears_seen = clears;
        }
        world.sleep_until(world.now() + scenario.world.control_period_s);
        publish();
        last += std::chrono::milliseconds(20);
      } else if (Clock::now() - last > std::chrono::milliseconds(100)) {
        // Idle (start-up, before the first target): repeat the newest readings so the drivers
        // see live devices. Never while streaming (targets every 20 ms): a repeat landing
        // between a tick's read and its target would mix two windows in the next F/T mean.
        ft.publish(f.wrench_SS, 5);
        haptic.send_now(h.sample, world.now());
        last = Clock::now() - std::chrono::milliseconds(95);
      }
    }
  });

  // The parameters both runs use: the scenario's gains and the simulator's true load.
  // Generous staleness and watchdog limits: this test compares metrics, not fault detection
  // (the fault tests do that), and a thread starved for a moment must not end the run (the
  // development VM stalls a process for 50-95 ms at times, idle or not: a 3-period watchdog
  // ended a run twice in a row in one clean-clone suite).
  Parameters params = pure.params;
  const fs::path params_path = dir / "params.yaml";
  std::ofstream(params_path) << parameters_yaml(params);
  const fs::path config = dir / "deploy.yaml";
  std::ofstream(config) << "period_s: 0.02\nduration_s: " << kScanS << "\nlog: " << (dir / "log.csv").string()
                        << "\ncontroller: " << controller_yaml << "\nparams: [" << params_path.string() << "]\n"
                        << "robot:\n  address: 127.0.0.1\n  command_port: " << ec.command_port()
                        << "\n  monitor_port: " << ec.monitor_port() << "\n  urdf: " << ec66_urdf()
                        << "\n  lookahead_s: " << scenario.world.timing.lookahead_s << "\n  monitor_stale_s: 0.5\n"
                        << "ft:\n  address: 127.0.0.1\n  port: " << ft.port()
                        << "\n  local_address: 127.0.0.1\n  stale_s: 0.5\n  counts_per_force: 1e8\n"
                        << "  counts_per_torque: 1e9\n"
                        << "haptic:\n  bind_address: 127.0.0.1\n  port: " << haptic_port
                        << "\n  stale_s: 0.5\n  start_timeout_s: 5\n"
                        << "realtime:\n  watchdog_periods: 25\n";
  // The scenario's load, μ and gains come from params.yaml, tuned.yaml's validated
  // latency range with them: deploy checks it covers the lookahead, as for a user.
  DeployProcess deploy({"--config", config.string(), "--quiet"}, dir);
  ASSERT_TRUE(deploy.started());
  const int code = deploy.wait(kScanS + 30.0);
  stop = true;
  sim_thread.join();
  const std::string err = deploy.stderr_text();
  std::printf("world advance per target: mean %.2f ms, max %.2f ms over %zu targets, %ld over 15 ms\n",
              1e3 * sum_advance_s / std::max<double>(1.0, static_cast<double>(truth.size() - 1)), 1e3 * max_advance_s,
              truth.size() - 1, late_advances);
  ASSERT_EQ(code, 0) << err;
  EXPECT_TRUE(sim_error.empty()) << sim_error;

  // The deploy run's trace: the controller's side from its tick log, the truth from the world.
  const fs::path log = dir / "log.csv";
  const CsvTable tick_log = CsvTable::read(log);
  const std::size_t ticks = tick_log.rows();
  // A deadline the loaded machine missed is skipped, never bursted (tick_skipped counts it).
  double skipped = 0.0;
  for (std::size_t k = 0; k < ticks; ++k) skipped += tick_log.number(k, "tick_skipped");
  ASSERT_LE(skipped, 5.0) << err;
  ASSERT_EQ(ticks + static_cast<std::size_t>(skipped), static_cast<std::size_t>(std::lround(kScanS / 0.02))) << err;
  ASSERT_GE(truth.size(), ticks);
  const auto vec3 = [&](std::size_t k, const char* x, const char* y, const char* z) {
    return Vec3(tick_log.number(k, x), tick_log.number(k, y), tick_log.number(k, z));
  };
  experiments::RunTrace trace;
  out.stale_ticks = 0;
  double deadlines = 0.0;  // the tick's deadline number: rows, plus the deadlines skipped before them
  for (std::size_t k = 0; k < ticks; ++k) {
    deadlines += tick_log.number(k, "tick_skipped");
    trace.push(0.02 * (static_cast<double>(k) + deadlines), tick_log.number(k, "fez"), tick_log.number(k, "fd"),
               truth[k].normal_n, truth[k].contact, truth[k].angle_rad,
               tick_log.text(k, tick_log.index("safety")) == "ok");
    // A tick that read the previous step's monitor frame or a mix of two steps' F/T records.
    const bool pose_ok = (vec3(k, "px", "py", "pz") - truth[k].tcp_p).norm() < 1e-5;
    const bool ft_ok = (vec3(k, "fx", "fy", "fz") - truth[k].force).norm() < 1e-5;
    if (!pose_ok || !ft_ok) ++out.stale_ticks;
  }
  trace.wall_time_s = kScanS;
  out.summary = experiments::summarize(trace);
  out.late_advances = late_advances;
  std::printf("ticks fed stale readings: %ld of %zu\n", out.stale_ticks, ticks);
  if (const char* keep = std::getenv("HRCSCAN_KEEP_DEPLOY_LOG"))
    fs::copy_file(log, keep, fs::copy_options::overwrite_existing);
  fs::remove_all(dir);
}

void scan_matches_the_pure_simulator(double lookahead_s) {
  // The belly phantom and volunteer_a, as data/scenarios/belly_hrc.yaml, starting 4 mm above
  // the skin; the default controller and the tuned gains (the paper's gains creep towards
  // f_d for ~10 s after so short an approach, DESIGN.md) — at this lookahead the set of
  // their latency schedule for it. The controller mapping goes verbatim into deploy.yaml too.
  const std::string controller_yaml = std::string("{file: ") + HRCSCAN_DATA_DIR + "/config/controller.yaml}";
  experiments::Scenario scenario = experiments::parse_scenario(
      "name: deploy_vs_sim\nphantom: belly\noperator: volunteer_a\nmode: hybrid\nduration_s: 30\nseed: 1\n"
      "start: {height_m: 0.004}\ntiming: {lookahead_s: " +
          format_double(lookahead_s) + tt_model_timing() +
          "}\n"
          "controller: " +
          controller_yaml + "\nparams: " + HRCSCAN_DATA_DIR + "/params/tuned.yaml\nload: truth\n",
      "deploy_vs_sim.yaml", HRCSCAN_DATA_DIR);
  scenario.duration_s = kScanS;

  // The lock-step needs the world to advance a control period well within one: under
  // sanitizers (or on a saturated machine) it cannot, and the comparison would be of
  // stale readings, not of the drivers.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  GTEST_SKIP() << "sanitizer build: the simulator runs far slower than real time";
#endif
  {
    sim::World probe(scenario.world);
    const auto t0 = Clock::now();
    for (int k = 1; k <= 25; ++k) probe.sleep_until(k * scenario.world.control_period_s);
    const double per_tick_s = seconds_between(t0, Clock::now()) / 25.0;
    if (per_tick_s > 0.005) {
      GTEST_SKIP() << "the simulator needs " << per_tick_s * 1e3
                   << " ms per 20 ms tick here (> 5 ms): too slow to run behind real-time drivers";
    }
    std::printf("simulator: %.2f ms per 20 ms tick\n", per_tick_s * 1e3);
  }

  // The pure simulator run.
  const experiments::RunOutcome pure = experiments::run_scenario(scenario);
  ASSERT_EQ(pure.session.stop, SafetyReason::kOk) << pure.session.reason;

  // Up to three deploy runs: a world advance that finished after the controller's next
  // read (a starved thread, > 15 ms), or a monitor frame or F/T records that arrived
  // after the read, feed a tick stale readings, and from there the
  // stick-slip scan takes a different — equally valid — path whose angle statistics
  // differ by tens of percent. That compares the machine's scheduler, not the drivers:
  // the first run without a stale tick is compared (force figures are compared in any case).
  DeployAttempt attempt;
  for (int k = 0; k < 3; ++k) {
    run_deploy_once(scenario, pure, controller_yaml, attempt);
    if (::testing::Test::HasFatalFailure()) return;
    if (attempt.late_advances == 0 && attempt.stale_ticks == 0) break;
    std::printf("attempt %d: %ld late world advances, %ld stale ticks; again\n", k + 1, attempt.late_advances,
                attempt.stale_ticks);
  }
  const experiments::RunSummary& d = attempt.summary;
  const experiments::RunSummary& s = pure.summary;
  std::printf("deploy (emulators + simulator) vs pure simulator, %g s of belly_hrc at a %g s lookahead:\n", kScanS,
              lookahead_s);
  expect_close("first_contact_s", d.first_contact_s, s.first_contact_s, 0.04);
  expect_close("settling_time_s", d.settling_time_s, s.settling_time_s, 0.1);
  expect_close("steady_rms_error_n", d.steady_rms_error_n, s.steady_rms_error_n, 0.05);
  expect_close("within_1n_fraction", d.within_1n_fraction, s.within_1n_fraction, 0.02);
  expect_close("within_2n_fraction", d.within_2n_fraction, s.within_2n_fraction, 0.02);
  expect_close("peak_force_n", d.peak_force_n, s.peak_force_n, 0.1);
  // The tool-to-normal angle is path dependent: held to 10 % when no tick was fed stale
  // readings, reported otherwise.
  if (attempt.late_advances == 0 && attempt.stale_ticks == 0) {
    expect_close("mean_normal_angle_deg", d.mean_normal_angle_deg, s.mean_normal_angle_deg, 0.2);
    expect_close("p95_normal_angle_deg", d.p95_normal_angle_deg, s.p95_normal_angle_deg, 0.2);
  } else {
    std::printf("  angles not compared (stale ticks in every attempt): mean %.3f vs %.3f, p95 %.3f vs %.3f\n",
                d.mean_normal_angle_deg, s.mean_normal_angle_deg, d.p95_normal_angle_deg, s.p95_normal_angle_deg);
  }
  expect_close("contact_lost_fraction", d.contact_lost_fraction, s.contact_lost_fraction, 0.02);
  expect_close("mean_true_normal_force_n", d.mean_true_normal_force_n, s.mean_true_normal_force_n, 0.1);
  EXPECT_EQ(d.safety_stops, s.safety_stops);
}

// At the lookahead of tuned.yaml's first set, and at the shipped deploy file's (0.1 s), where
// the EC plays the TT buffer five ticks behind the targets.
TEST(DeployAgainstSimulator, TenSecondScanMatchesThePureSimulatorWithinTenPercent) {
  scan_matches_the_pure_simulator(0.02);
}

TEST(DeployAgainstSimulator, AtTheShippedDeployFilesLookaheadTooWithinTenPercent) {
  scan_matches_the_pure_simulator(0.1);
}

}  // namespace
}  // namespace hrcscan::emulator
