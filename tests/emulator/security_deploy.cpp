// Issue 23 through `hrcscan deploy` (teleoperation, emulated arm, a signed master),
// labels `emulator` and `security`:
// - session takeover: a second sender holding the key (a recording re-signed, a second
//   bridge) streams a session of its own, first with the clutch released as a restart
//   would, then held and far away, while the operator has the clutch released — the
//   commanded pose never follows it; then, the positive control, the operator's own
//   stroke does move the arm;
// - a keyless flood of v2-shaped datagrams during the run: the run ends cleanly, the
//   flood is counted, the arm is not moved; the tick lateness it leaves is printed (the
//   figure of the target, measured, not asserted);
// - signals: every thread of a running deploy blocks SIGINT, SIGTERM and SIGHUP (one
//   thread of the guard's takes them), Ctrl-C still stops safely; a second Ctrl-C while
//   the first is handled exits at once (128 + SIGINT).

#include <cctype>
#include <gtest/gtest.h>

#include <signal.h>

#include <atomic>
#include <cmath>
#include <cstring>
#include <fstream>
#include <thread>

#include "core/drivers/haptic_udp.hpp"
#include "tests/emulator/deploy_rig.hpp"
#include "tests/emulator/haptic_auth_support.hpp"

namespace hrcscan::emulator {
namespace {

using namespace testing;
namespace fs = std::filesystem;
using Datagram = std::array<std::uint8_t, drivers::haptic_packet::kV2Bytes>;
using SteadyClock = std::chrono::steady_clock;

long long steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(SteadyClock::now().time_since_epoch()).count();
}

/// A rig in teleoperation mode whose operator rests with the clutch released until
/// `*operate` (steady ns) has passed, then strokes 2 cm/s in x with the clutch held.
DeployRig& teleop_rig(DeployRig& rig, std::shared_ptr<std::atomic<long long>> operate) {
  write_key(rig.dir() / "haptic.key", drivers::random_haptic_key());
  rig.haptic_key_file = rig.dir() / "haptic.key";
  rig.controller_line =
      std::string("controller:\n  file: ") + HRCSCAN_DATA_DIR + "/config/controller.yaml\n  mode: teleoperation\n";
  rig.haptic_sample = [operate](double) {
    const long long t0 = operate->load();
    const long long now = steady_ns();
    HapticSample s;
    if (t0 >= 0 && now > t0) {
      s.button = true;
      s.p_TB = Vec3(0.02 * 1e-9 * static_cast<double>(now - t0), 0, 0);
    }
    return s;
  };
  return rig;
}

double max_joint_change_deg(const std::vector<std::vector<double>>& targets, std::size_t from, std::size_t to) {
  double m = 0.0;
  for (std::size_t k = from; k < to && k < targets.size(); ++k) {
    for (std::size_t j = 0; j < targets[k].size(); ++j) m = std::max(m, std::fabs(targets[k][j] - targets[from][j]));
  }
  return m;
}

/// "haptic N packets, ..., N new session refused), ..." — the count before `what`.
long count_before(const std::string& err, const std::string& what) {
  const std::string key = " " + what;
  for (std::size_t at = err.find(key); at != std::string::npos; at = err.find(key, at + 1)) {
    std::size_t digits = at;
    while (digits > 0 && std::isdigit(static_cast<unsigned char>(err[digits - 1])) != 0) --digits;
    if (digits < at) return std::stol(err.substr(digits, at - digits));
  }
  return -1;
}

TEST(DeploySessionTakeover, ASecondSessionWithTheKeyIsNeverFollowed) {
  DeployRig rig("takeover");
  auto operate = std::make_shared<std::atomic<long long>>(-1);
  teleop_rig(rig, operate);
  const fs::path config = rig.write_config(0.05);
  DeployProcess deploy({"--config", config.string(), kUnvalidated, "--duration", "4"}, rig.dir());
  ASSERT_TRUE(deploy.started());
  ASSERT_TRUE(rig.wait_streaming(deploy, 10)) << deploy.stderr_text();

  // The intruder: the real key, a fresh clock, a session of its own, sent at ~1 kHz beside the
  // operator's stream. Released for 0.3 s (what a restarted sender looks like), then held,
  // moving 5 cm/s away.
  const drivers::HapticKey key = drivers::load_haptic_key_file(rig.haptic_key_file);
  drivers::HapticUdpSender intruder("127.0.0.1", rig.haptic_port(), key);
  const std::size_t first = rig.ec().tt_targets_deg().size();
  const auto start = SteadyClock::now();
  std::string error;
  long sent = 0;
  for (;;) {
    const double t = std::chrono::duration<double>(SteadyClock::now() - start).count();
    if (t > 1.5) break;
    HapticSample s;
    s.button = t > 0.3;
    s.p_TB = Vec3(s.button ? 0.05 * (t - 0.3) : 0.0, 0.01, 0.0);
    if (intruder.send(s, t, 0, error)) ++sent;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  const std::size_t during = rig.ec().tt_targets_deg().size();
  operate->store(steady_ns());  // the positive control: the operator's stroke
  const int code = deploy.wait(20.0);
  const std::string err = deploy.stderr_text();
  ASSERT_EQ(code, 0) << err;
  const auto targets = rig.ec().tt_targets_deg();
  ASSERT_GE(during - first, 40u) << err;
  const double intruder_dev = max_joint_change_deg(targets, first, during);
  const double control_dev = max_joint_change_deg(targets, first, targets.size());
  std::printf(
      "takeover: %ld intruder packets over %zu targets: max joint change %.3g deg; after the operator's "
      "stroke %.3g deg; %ld new sessions refused, %ld restarts\n",
      sent, during - first, intruder_dev, control_dev, count_before(err, "new session refused"),
      count_before(err, "restarts"));
  EXPECT_LT(intruder_dev, 1e-9) << "the arm followed the second session\n" << err;
  EXPECT_GT(control_dev, 0.1) << "the operator's stroke did not move the arm: the check above proves nothing\n" << err;
  EXPECT_GT(count_before(err, "new session refused"), sent / 2) << err;
  EXPECT_EQ(count_before(err, "restarts"), 0) << err;
}

/// The deploy's "tick lateness p50 …, p99 …, max …" figures ("" if absent).
std::string lateness_line(const std::string& err) {
  const std::size_t at = err.find("tick lateness");
  return at == std::string::npos ? "" : err.substr(at, err.find(';', at) - at);
}

struct FloodRun {
  int code = -1;
  std::string err;
  long sent = 0;
  double max_change_deg = 0.0;
};

/// A 5 s teleoperation deploy at rest; with `flood`, 3 s of v2-shaped datagrams without the
/// key (random MACs), as fast as one thread sends them, from the first target on; with
/// `realtime`, deploy --realtime (best effort: where the OS refuses SCHED_FIFO it warns and runs).
FloodRun deploy_under_flood(const std::string& name, bool flood, bool realtime = false) {
  FloodRun run;
  DeployRig rig(name);
  auto operate = std::make_shared<std::atomic<long long>>(-1);
  teleop_rig(rig, operate);
  const fs::path config = rig.write_config(0.05, "", "", realtime ? "realtime:\n  best_effort: true\n" : "");
  std::vector<std::string> args = {"--config", config.string(), kUnvalidated, "--duration", "5"};
  if (realtime) args.push_back("--realtime");
  DeployProcess deploy(args, rig.dir());
  if (!deploy.started() || !rig.wait_streaming(deploy, 10)) {
    run.err = deploy.stderr_text();
    return run;
  }
  const std::size_t first = rig.ec().tt_targets_deg().size();
  drivers::Socket s(::socket(AF_INET, SOCK_DGRAM, 0));
  const sockaddr_in to = drivers::ipv4_endpoint("127.0.0.1", rig.haptic_port());
  HapticSample evil;
  evil.button = true;
  evil.p_TB = Vec3(0.3, 0, 0);
  Datagram d = signed_packet(drivers::random_haptic_key(), 99, 0, evil);
  const auto end = SteadyClock::now() + std::chrono::seconds(3);
  for (std::uint64_t k = 0; SteadyClock::now() < end; ++k) {
    if (!flood) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
      continue;
    }
    std::memcpy(d.data() + 16, &k, sizeof k);
    std::memcpy(d.data() + 96, &k, sizeof k);
    if (::sendto(s.fd(), d.data(), d.size(), 0, reinterpret_cast<const sockaddr*>(&to), sizeof to) > 0) ++run.sent;
  }
  const std::size_t during = rig.ec().tt_targets_deg().size();
  run.code = deploy.wait(20.0);
  run.err = deploy.stderr_text();
  run.max_change_deg = max_joint_change_deg(rig.ec().tt_targets_deg(), first, during);
  return run;
}

TEST(DeployKeylessFlood, AFloodIsCountedAndMovesNothing) {
  // The same deploy without the flood first: the machine's own lateness, to read the figure against.
  const FloodRun quiet = deploy_under_flood("flood_baseline", false);
  ASSERT_EQ(quiet.code, 0) << quiet.err;
  const FloodRun run = deploy_under_flood("flood", true);
  ASSERT_EQ(run.code, 0) << run.err;
  // And as a robot deploy runs: the control thread SCHED_FIFO (best effort).
  const FloodRun rt = deploy_under_flood("flood_rt", true, true);
  ASSERT_EQ(rt.code, 0) << rt.err;
  std::printf(
      "keyless flood: without it %s; with %ld datagrams in 3 s (%ld counted as bad MAC) %s; "
      "--realtime with %ld datagrams (%ld bad MAC) %s\n",
      lateness_line(quiet.err).c_str(), run.sent, count_before(run.err, "bad MAC"), lateness_line(run.err).c_str(),
      rt.sent, count_before(rt.err, "bad MAC"), lateness_line(rt.err).c_str());
  EXPECT_LT(rt.max_change_deg, 1e-9) << rt.err;
  EXPECT_LT(run.max_change_deg, 1e-9) << run.err;
  EXPECT_GT(count_before(run.err, "bad MAC"), 1000) << run.err;
  EXPECT_EQ(count_before(run.err, "restarts"), 0) << run.err;
  EXPECT_EQ(count_before(quiet.err, "bad MAC"), 0) << quiet.err;
}

/// The blocked-signal mask (SigBlk) of every thread of `pid`.
std::vector<std::pair<std::string, unsigned long long>> thread_masks(pid_t pid) {
  std::vector<std::pair<std::string, unsigned long long>> masks;
  for (const auto& task : fs::directory_iterator("/proc/" + std::to_string(pid) + "/task")) {
    std::ifstream in(task.path() / "status");
    std::string line, name;
    unsigned long long blocked = 0;
    while (std::getline(in, line)) {
      if (line.rfind("Name:", 0) == 0) name = line.substr(5);
      if (line.rfind("SigBlk:", 0) == 0) blocked = std::stoull(line.substr(7), nullptr, 16);
    }
    masks.emplace_back(task.path().filename().string() + name, blocked);
  }
  return masks;
}

TEST(DeploySignals, EveryThreadBlocksTheStopSignalsAndCtrlCStillStops) {
  DeployRig rig("signal_masks");
  const fs::path config = rig.write_config(0.05);
  DeployProcess deploy({"--config", config.string(), kUnvalidated, "--duration", "20"}, rig.dir());
  ASSERT_TRUE(deploy.started());
  ASSERT_TRUE(rig.wait_streaming(deploy, 10)) << deploy.stderr_text();
  const unsigned long long stop_signals = (1ull << (SIGINT - 1)) | (1ull << (SIGTERM - 1)) | (1ull << (SIGHUP - 1));
  const auto masks = thread_masks(deploy.pid());
  EXPECT_GE(masks.size(), 5u) << "the control thread, the guard's, the drivers' receivers, the log writer";
  // The guard's own thread waits for them in sigtimedwait, which unblocks them while it waits.
  long takers = 0;
  for (const auto& [thread, blocked] : masks) {
    if (thread.find("hrcscan-signals") != std::string::npos) {
      ++takers;
      continue;
    }
    EXPECT_EQ(blocked & stop_signals, stop_signals) << thread;
  }
  EXPECT_EQ(takers, 1);
  deploy.interrupt();
  EXPECT_EQ(deploy.wait(20.0), 0) << deploy.stderr_text();
  EXPECT_NE(deploy.stderr_text().find("interrupted (Ctrl-C): stopped safely"), std::string::npos)
      << deploy.stderr_text();
}

TEST(DeploySignals, ASecondCtrlCExitsAtOnce) {
  DeployRig rig("second_interrupt");
  const fs::path config = rig.write_config(0.05);
  rig.haptic().go_silent();  // deploy waits for the master (up to start_timeout_s, 5 s): a long stop
  DeployProcess deploy({"--config", config.string(), kUnvalidated}, rig.dir());
  ASSERT_TRUE(deploy.wait_for_stderr("waiting for haptic packets", 15.0)) << deploy.stderr_text();
  deploy.interrupt();  // the first: the run is to end at its first tick
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ASSERT_TRUE(deploy.running()) << deploy.stderr_text();
  deploy.interrupt();                  // the second: now
  const int code = deploy.wait(15.0);  // not exit 1: start_timeout_s ending the wait
  const std::string err = deploy.stderr_text();
  EXPECT_EQ(code, 128 + SIGINT) << err;
  EXPECT_NE(err.find("second SIGINT: stopping the robot and exiting now"), std::string::npos) << err;
}

}  // namespace
}  // namespace hrcscan::emulator
