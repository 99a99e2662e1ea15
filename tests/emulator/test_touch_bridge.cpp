// The real Touch / Touch X bridge (core/drivers/touch_bridge.cpp), built against the
// fake HDAPI of fake_openhaptics/ as hrcscan_touch_bridge_fake and run as a process on
// 127.0.0.1, received by the toolkit's own HapticUdpDevice. The fake's stylus script
// (fake_openhaptics/HD/hd.h) is restated here: the test checks the bridge against the
// documented contract, not against the fake's code.
//
// Each received sample's script time is read back from its z (z = -30 t mm, so
// t = -z / 0.03 m); at that time x, y, the orientation and button 1 must equal the
// script exactly, and the time must lie shortly before the packet's arrival stamp.

#include <gtest/gtest.h>

#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <thread>
#include <vector>

#include "core/drivers/haptic_key_file.hpp"
#include "core/drivers/haptic_udp.hpp"
#include "core/drivers/posix_socket.hpp"
#include "tests/emulator/deploy_process.hpp"

extern char** environ;

namespace hrcscan::emulator {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// --- the fake's script, in the bridge's units (m) ---

Vec3 script_p(double t) { return Vec3(10.0 * std::sin(2.0 * std::numbers::pi * t), 20.0, -30.0 * t) * 1e-3; }
Quat script_q(double t) { return Quat(Eigen::AngleAxisd(0.7 * t, Vec3(1, 2, 2).normalized())); }
bool script_button(double t) { return static_cast<long>(std::floor(t / 0.1)) % 2 != 0; }
double script_time_of(const Vec3& p_TB) { return -p_TB.z() / 0.030; }

std::string bridge_binary() {
  const char* override_path = std::getenv("HRCSCAN_TOUCH_BRIDGE_BINARY");  // e.g. a deliberately broken build
  return (override_path != nullptr && *override_path != '\0') ? override_path : HRCSCAN_TOUCH_BRIDGE_FAKE;
}

/// The environment variable that puts the fake's script time on `epoch` (steady_clock).
std::string epoch_env(Clock::time_point epoch) {
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(epoch.time_since_epoch()).count();
  return "HRCSCAN_FAKE_HD_EPOCH_NS=" + std::to_string(ns);
}

/// A UDP port that was free a moment ago (for runs that send to nobody).
std::uint16_t free_udp_port() {
  drivers::Socket probe = drivers::udp_bind("127.0.0.1", 0);
  return drivers::local_port(probe);
}

/// hrcscan_touch_bridge_fake as a child process in its own directory; the test's
/// own HRCSCAN_FAKE_HD_* variables are dropped, `env` added.
class BridgeProcess {
 public:
  BridgeProcess(const std::vector<std::string>& args, const std::vector<std::string>& env, const std::string& name)
      : dir_(make_dir(name)), process_(argv_of(args), dir_, &environment(env)) {}
  ~BridgeProcess() {
    process_.signal(SIGKILL);
    process_.wait(5.0);
    std::error_code ignored;
    fs::remove_all(dir_, ignored);
  }
  bool started() const { return process_.started(); }
  bool running() { return process_.running(); }
  int wait(double timeout_s) { return process_.wait(timeout_s); }
  bool wait_for_stderr(const std::string& text, double timeout_s) { return process_.wait_for_stderr(text, timeout_s); }
  void signal(int sig) { process_.signal(sig); }
  std::string stderr_text() const { return process_.stderr_text(); }

 private:
  static fs::path make_dir(const std::string& name) {
    const fs::path dir = fs::temp_directory_path() / ("hrcscan_touch_bridge_" + std::to_string(getpid()) + "_" + name);
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
  }
  static std::vector<std::string> argv_of(const std::vector<std::string>& args) {
    std::vector<std::string> argv = {bridge_binary()};
    argv.insert(argv.end(), args.begin(), args.end());
    return argv;
  }
  const std::vector<std::string>& environment(const std::vector<std::string>& extra) {
    for (char** e = environ; *e != nullptr; ++e) {
      if (std::strncmp(*e, "HRCSCAN_FAKE_HD_", 16) != 0) env_.emplace_back(*e);
    }
    env_.insert(env_.end(), extra.begin(), extra.end());
    return env_;
  }

  std::vector<std::string> env_;  // declared before process_: built first
  fs::path dir_;
  testing::ChildProcess process_;
};

drivers::HapticUdpOptions receiver_options(Clock::time_point epoch) {
  drivers::HapticUdpOptions o;
  o.bind_address = "127.0.0.1";
  o.port = 0;
  o.sender_address = "127.0.0.1";
  o.stale_s = 2.0;  // a behaviour check, not a latency one: a loaded machine may stall
  o.start_timeout_s = 30.0;
  o.epoch = epoch;
  return o;
}

std::vector<std::string> stream_args(std::uint16_t port) {
  return {"--address", "127.0.0.1", "--port", std::to_string(port), "--rate", "1000"};
}

long count_lines(const std::string& text) { return std::count(text.begin(), text.end(), '\n'); }

TEST(TouchBridge, StreamsTheScriptedStylusInMetresAtAboutOneKilohertz) {
  const Clock::time_point epoch = Clock::now();
  drivers::HapticUdpDevice rx(receiver_options(epoch));
  BridgeProcess bridge(stream_args(rx.port()), {epoch_env(epoch)}, "stream");
  ASSERT_TRUE(bridge.started());
  ASSERT_NO_THROW(rx.wait_for_first()) << bridge.stderr_text();
  ASSERT_TRUE(bridge.wait_for_stderr("streaming to 127.0.0.1:" + std::to_string(rx.port()) + " at 1000 Hz", 30.0))
      << bridge.stderr_text();

  // The rate, over about a second.
  const drivers::HapticUdpStats s0 = rx.stats();
  const Clock::time_point t0 = Clock::now();
  std::this_thread::sleep_for(std::chrono::seconds(1));
  const drivers::HapticUdpStats s1 = rx.stats();
  const double elapsed_s = std::chrono::duration<double>(Clock::now() - t0).count();
  const double rate = static_cast<double>(s1.packets - s0.packets) / elapsed_s;

  // The newest sample, every few ms, for about a second (and at least 100 distinct ones).
  int checked = 0, pressed = 0, released = 0, button_mismatches = 0;
  double max_p_error = 0.0, max_q_error = 0.0, min_lag = 1e9, max_lag = -1e9, last_t = -1e9;
  std::string first_problem;
  const Clock::time_point until = Clock::now() + std::chrono::seconds(1);
  const Clock::time_point give_up = Clock::now() + std::chrono::seconds(20);
  while ((Clock::now() < until || checked < 100) && Clock::now() < give_up) {
    HapticReading r;
    ASSERT_TRUE(rx.read(r)) << rx.last_error() << "\n" << bridge.stderr_text();
    const double ts = script_time_of(r.sample.p_TB);
    if (ts == last_t) {  // the same packet again
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
      continue;
    }
    if (ts < last_t && first_problem.empty()) first_problem = "sample time went backwards at t = " + std::to_string(ts);
    last_t = ts;
    ++checked;
    min_lag = std::min(min_lag, r.stamp_s - ts);
    max_lag = std::max(max_lag, r.stamp_s - ts);
    max_p_error = std::max(max_p_error, (r.sample.p_TB - script_p(ts)).norm());
    // A transposed (row-major) read gives the rotation by -0.7 t: off by 1.4 t rad, and t > 0.1 s here.
    max_q_error = std::max(max_q_error, r.sample.q_TB_TT.angularDistance(script_q(ts)));
    const double window = ts / 0.1;
    if (std::abs(window - std::round(window)) > 1e-6) {  // not on a window edge (rounding)
      if (r.sample.button != script_button(ts)) ++button_mismatches;
      (r.sample.button ? pressed : released) += 1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(3));
  }
  const drivers::HapticUdpStats stats = rx.stats();
  std::printf(
      "touch bridge: %.0f packets/s; %d samples checked (%d pressed); position error %.2g m, "
      "orientation error %.2g rad; sample-to-arrival %.3f..%.3f ms; %ld packets, %ld lost\n",
      rate, checked, pressed, max_p_error, max_q_error, min_lag * 1e3, max_lag * 1e3, stats.packets, stats.lost);

  EXPECT_GE(rate, 500.0);
  EXPECT_GE(checked, 100);
  EXPECT_TRUE(first_problem.empty()) << first_problem;
  EXPECT_LT(max_p_error, 1e-9) << "p_TB is not the script's mm * 1e-3 at the sample's time";
  EXPECT_LT(max_q_error, 1e-9) << "q_TB_TT is not the script's rotation (column-major read?)";
  EXPECT_GT(min_lag, -1e-6) << "a sample's script time is after its arrival: not the same clock, or z is wrong";
  EXPECT_LT(max_lag, 1.0) << "a sample arrived long after its time";
  EXPECT_EQ(button_mismatches, 0);
  EXPECT_GT(pressed, 10);
  EXPECT_GT(released, 10);
  EXPECT_GT(last_t, 0.1);
  // Sequence numbers only increase (none repeated, none backwards, no restart).
  EXPECT_EQ(stats.out_of_order, 0);
  EXPECT_EQ(stats.restarts, 0);
  EXPECT_EQ(stats.malformed, 0) << stats.last_malformed;
  EXPECT_LT(stats.lost, stats.packets / 2) << "most sequence numbers skipped";

  bridge.signal(SIGINT);
  EXPECT_EQ(bridge.wait(15.0), 0) << bridge.stderr_text();
}

TEST(TouchBridge, SigintStopsTheStreamWithExitZero) {
  const Clock::time_point epoch = Clock::now();
  drivers::HapticUdpDevice rx(receiver_options(epoch));
  BridgeProcess bridge(stream_args(rx.port()), {epoch_env(epoch)}, "sigint");
  ASSERT_TRUE(bridge.started());
  ASSERT_TRUE(bridge.wait_for_stderr("(Ctrl-C stops)", 30.0)) << bridge.stderr_text();  // the handler is set
  ASSERT_NO_THROW(rx.wait_for_first()) << bridge.stderr_text();
  bridge.signal(SIGINT);
  EXPECT_EQ(bridge.wait(15.0), 0) << bridge.stderr_text();
  const long after_exit = rx.stats().packets;
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_EQ(rx.stats().packets, after_exit) << "packets after the bridge exited";
  EXPECT_EQ(bridge.stderr_text().find("reported an error"), std::string::npos) << bridge.stderr_text();
}

TEST(TouchBridge, BadUsageExitsTwoWithTheUsageLine) {
  const std::string port = std::to_string(free_udp_port());
  const std::vector<std::vector<std::string>> cases = {
      {"--address", "127.0.0.1", "--port", "0"},
      {"--address", "127.0.0.1", "--port", "70000"},
      {"--address", "127.0.0.1", "--port", port + "abc"},
      {"--address", "127.0.0.1", "--port", port, "--rate", "1000Hz"},
      {"--address", "127.0.0.1", "--port", port, "--bogus"},
      {"--address", "127.0.0.1", "--port", port, "--rate", "50"},
      {"--address", "127.0.0.1", "--port"},
  };
  int k = 0;
  for (const auto& args : cases) {
    std::string line;
    for (const auto& a : args) line += " " + a;
    SCOPED_TRACE("hrcscan_touch_bridge" + line);
    BridgeProcess bridge(args, {}, "usage" + std::to_string(k++));
    ASSERT_TRUE(bridge.started());
    EXPECT_EQ(bridge.wait(15.0), 2) << bridge.stderr_text();
    const std::string err = bridge.stderr_text();
    EXPECT_EQ(err.rfind("usage: hrcscan_touch_bridge --address", 0), 0u) << err;
    EXPECT_EQ(err.find("streaming"), std::string::npos) << err;
  }
}

TEST(TouchBridge, DeviceThatFailsToInitialiseExitsOneNamingTheError) {
  const std::string port = std::to_string(free_udp_port());
  {
    BridgeProcess bridge(stream_args(free_udp_port()), {"HRCSCAN_FAKE_HD_FAIL_INIT=1"}, "failinit");
    ASSERT_TRUE(bridge.started());
    EXPECT_EQ(bridge.wait(15.0), 1) << bridge.stderr_text();
    const std::string err = bridge.stderr_text();
    EXPECT_EQ(count_lines(err), 1) << err;
    EXPECT_NE(err.find("cannot open the haptic device 'default': Device fault (HD error 0x300)"), std::string::npos)
        << err;  // HD_DEVICE_FAULT
  }
  {
    BridgeProcess bridge({"--address", "127.0.0.1", "--port", port, "--device", "Left Touch"}, {}, "nodevice");
    ASSERT_TRUE(bridge.started());
    EXPECT_EQ(bridge.wait(15.0), 1) << bridge.stderr_text();
    const std::string err = bridge.stderr_text();
    EXPECT_EQ(count_lines(err), 1) << err;
    EXPECT_NE(err.find("cannot open the haptic device 'Left Touch': Device fault (HD error 0x300)"), std::string::npos)
        << err;
  }
}

TEST(TouchBridge, DeviceErrorWhileStreamingExitsOne) {
  const Clock::time_point epoch = Clock::now();
  drivers::HapticUdpDevice rx(receiver_options(epoch));
  constexpr long kCleanFrames = 300;
  BridgeProcess bridge(stream_args(rx.port()),
                       {epoch_env(epoch), "HRCSCAN_FAKE_HD_ERROR_AFTER=" + std::to_string(kCleanFrames)}, "deverror");
  ASSERT_TRUE(bridge.started());
  EXPECT_EQ(bridge.wait(30.0), 1) << bridge.stderr_text();
  const std::string err = bridge.stderr_text();
  EXPECT_NE(err.find("hrcscan_touch_bridge: the haptic device reported an error"), std::string::npos) << err;
  // Only the clean frames were sent (the receiver may have missed some of them).
  const drivers::HapticUdpStats stats = rx.stats();
  EXPECT_GT(stats.packets, 0);
  EXPECT_LE(stats.packets + stats.lost, kCleanFrames);
}

TEST(TouchBridge, BadAddressExitsOne) {
  BridgeProcess bridge({"--address", "localhost", "--port", std::to_string(free_udp_port())}, {}, "badaddress");
  ASSERT_TRUE(bridge.started());
  EXPECT_EQ(bridge.wait(15.0), 1) << bridge.stderr_text();
  const std::string err = bridge.stderr_text();
  EXPECT_EQ(count_lines(err), 1) << err;
  EXPECT_NE(err.find("'localhost' is not a numeric IPv4 address"), std::string::npos) << err;
}

TEST(TouchBridge, SignsWithAKeyFileAndTheKeyedReceiverAcceptsOneSession) {
  const Clock::time_point epoch = Clock::now();
  const fs::path dir = fs::temp_directory_path() / ("hrcscan_touch_bridge_key_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const drivers::HapticKey key = drivers::random_haptic_key();
  drivers::write_haptic_key_file(dir / "haptic.key", key, false);
  drivers::HapticUdpOptions o = receiver_options(epoch);
  o.key = key;
  drivers::HapticUdpDevice rx(o);
  std::vector<std::string> args = stream_args(rx.port());
  args.insert(args.end(), {"--key-file", (dir / "haptic.key").string()});
  BridgeProcess bridge(args, {epoch_env(epoch)}, "signed");
  ASSERT_TRUE(bridge.started());
  ASSERT_NO_THROW(rx.wait_for_first()) << bridge.stderr_text();
  ASSERT_TRUE(bridge.wait_for_stderr("version 2, signed", 30.0)) << bridge.stderr_text();
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  HapticReading r;
  ASSERT_TRUE(rx.read(r)) << rx.last_error();
  EXPECT_LT((r.sample.p_TB - script_p(script_time_of(r.sample.p_TB))).norm(), 1e-9);
  const drivers::HapticUdpStats stats = rx.stats();
  EXPECT_GT(stats.packets, 100);
  // The script's clutch may be held when the bridge starts: the receiver adopts the session at
  // the first released packet and drops the held ones before it (and only those).
  EXPECT_EQ(stats.rejected(), stats.session_refused) << stats.last_rejected;
  EXPECT_LE(stats.session_refused, 110) << "more than one 100-ms held window refused";
  EXPECT_EQ(stats.malformed, 0) << stats.last_malformed;
  EXPECT_EQ(stats.restarts, 0);
  bridge.signal(SIGINT);
  EXPECT_EQ(bridge.wait(15.0), 0) << bridge.stderr_text();
  fs::remove_all(dir);
}

TEST(TouchBridge, KeyProblemsAndAnUnsignedRemoteReceiverExitTwo) {
  const fs::path dir = fs::temp_directory_path() / ("hrcscan_touch_bridge_badkey_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "open.key") << std::string(64, 'a') << "\n";
  ::chmod((dir / "open.key").c_str(), 0644);
  const std::string port = std::to_string(free_udp_port());
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--address", "127.0.0.1", "--port", port, "--key-file", (dir / "open.key").string()}, "mode 0644"},
      {{"--address", "127.0.0.1", "--port", port, "--key-file", (dir / "none.key").string()},
       "none.key: cannot read the haptic key file"},
      {{"--address", "192.168.77.1", "--port", port}, "is not a loopback address: pass --key-file"},
  };
  int k = 0;
  for (const auto& [args, expect] : cases) {
    SCOPED_TRACE(expect);
    BridgeProcess bridge(args, {}, "badkey" + std::to_string(k++));
    ASSERT_TRUE(bridge.started());
    EXPECT_EQ(bridge.wait(15.0), 2) << bridge.stderr_text();
    const std::string err = bridge.stderr_text();
    EXPECT_EQ(count_lines(err), 1) << err;
    EXPECT_NE(err.find(expect), std::string::npos) << err;
  }
  fs::remove_all(dir);
}

TEST(TouchBridge, AnUncalibratedDeviceSendsNothingAndExitsOneNamingIt) {
  const std::vector<std::pair<std::string, std::string>> cases = {{"update", "HD_CALIBRATION_NEEDS_UPDATE"},
                                                                  {"manual", "HD_CALIBRATION_NEEDS_MANUAL_INPUT"}};
  for (const auto& [mode, name] : cases) {
    SCOPED_TRACE(mode);
    const Clock::time_point epoch = Clock::now();
    drivers::HapticUdpDevice rx(receiver_options(epoch));
    BridgeProcess bridge(stream_args(rx.port()), {epoch_env(epoch), "HRCSCAN_FAKE_HD_CALIBRATION=" + mode},
                         "uncalibrated_" + mode);
    ASSERT_TRUE(bridge.started());
    EXPECT_EQ(bridge.wait(30.0), 1) << bridge.stderr_text();
    const std::string err = bridge.stderr_text();
    EXPECT_NE(err.find("the haptic device is not calibrated"), std::string::npos) << err;
    EXPECT_NE(err.find(name), std::string::npos) << err;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    EXPECT_EQ(rx.stats().packets, 0) << "an uncalibrated device's pose was sent";
  }
}

}  // namespace
}  // namespace hrcscan::emulator
