// The Session's real-time loop on a wall clock, over test doubles: a missed
// deadline is skipped, never run back to back; N consecutive overruns stop;
// input ages are judged against the actual tick time; a sink that can no longer
// record stops; the watchdog holds the robot from its own thread while the
// control thread is stuck. The fake clock is exact, so these assert behaviour,
// never the machine's timing (the watchdog test uses real time with wide margins).

#include <gtest/gtest.h>

#include <fcntl.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <fstream>
#include <sstream>
#include <thread>

#include "controller_fixture.hpp"
#include "core/log/tick_log.hpp"
#include "core/log/tick_log_thread.hpp"
#include "core/robot/session.hpp"

namespace hrcscan {
namespace {

constexpr double kPeriod = 0.02;

/// A robot that tracks perfectly in free space, on a wall clock the test controls:
/// each tick's work takes `work_s(tick)` of clock time (read_state advances it), and a
/// sleep may wake `oversleep_s(tick)` late.
class TimedWorld final : public RobotInterface, public ForceTorqueSensor, public HapticDevice, public Clock {
 public:
  double now() override { return t_; }
  void sleep_until(double t) override {
    if (t > t_) t_ = t;
    if (oversleep_s) t_ += oversleep_s(reads_);
    last_deadline_ = t;
  }
  bool wall_time() const override { return true; }
  bool read_state(RobotState& s) override {
    if (work_s) t_ += work_s(reads_);
    ++reads_;
    s.stamp_s = t_;
    s.tcp_RB = pose_;
    return true;
  }
  bool send_target(const Pose& p) override {
    pose_ = p;
    send_times_.push_back(t_);
    return true;
  }
  void hold() override { ++holds_; }
  bool read(FtSample& f) override {
    f.stamp_s = ft_stamps_nominal ? last_deadline_ : t_;  // a sensor whose data is as of the deadline
    return true;
  }
  bool read(HapticReading& h) override {
    h.stamp_s = t_;
    return true;
  }
  const std::string& last_error() const override { return error_; }

  std::function<double(int)> work_s, oversleep_s;
  bool ft_stamps_nominal = false;
  double t_ = 0.0, last_deadline_ = 0.0;
  int reads_ = 0, holds_ = 0;
  Pose pose_ = test::start_pose();
  std::vector<double> send_times_;
  std::string error_;
};

ControllerConfig free_space_teleop() {
  ControllerConfig cfg;
  cfg.mode = ControlMode::kTeleoperation;  // the probe rests: no approach
  cfg.orientation.enabled = false;
  return cfg;
}

struct Row {
  double t, late, dur;
  long skipped;
  std::string safety;
};

std::vector<Row> rows_of(std::stringstream& log) {
  std::string line;
  std::getline(log, line);
  std::vector<std::string> names;
  std::stringstream hs(line);
  for (std::string c; std::getline(hs, c, ',');) names.push_back(c);
  const auto col = [&](const char* n) {
    return static_cast<std::size_t>(std::find(names.begin(), names.end(), n) - names.begin());
  };
  const std::size_t it = col("t"), il = col("tick_late_s"), id = col("tick_dur_s"), is = col("tick_skipped"),
                    isafe = col("safety");
  std::vector<Row> rows;
  while (std::getline(log, line)) {
    std::vector<std::string> c;
    std::stringstream ls(line);
    for (std::string x; std::getline(ls, x, ',');) c.push_back(x);
    rows.push_back({std::stod(c.at(it)), std::stod(c.at(il)), std::stod(c.at(id)), std::stol(c.at(is)), c.at(isafe)});
  }
  return rows;
}

TEST(SessionRealtime, AMissedDeadlineIsSkippedNeverBursted) {
  TimedWorld world;
  world.work_s = [](int tick) { return tick == 30 ? 3.5 * kPeriod : 0.001; };  // one tick stalls 70 ms
  HybridController controller(free_space_teleop(), Parameters{});
  SessionOptions opt;
  opt.duration_s = 2.0;
  Session session(world, world, world, world, controller, opt);
  std::stringstream log;
  TickLogWriter writer(log);
  session.set_sink(&writer);
  const SessionResult r = session.run();
  EXPECT_EQ(r.stop, SafetyReason::kOk) << r.reason;
  // The stalled tick (started at 0.60 s, ended at 0.67 s) missed the deadlines at 0.62, 0.64
  // and 0.66 s: they are skipped, the next tick runs at 0.68 s.
  EXPECT_EQ(r.overrun_ticks, 1);
  EXPECT_EQ(r.skipped_ticks, 3);
  EXPECT_EQ(r.ticks + r.skipped_ticks, 100);
  // At most one target per control period: no burst of late ticks run back to back.
  ASSERT_EQ(static_cast<long>(world.send_times_.size()), r.ticks);
  for (std::size_t i = 1; i < world.send_times_.size(); ++i) {
    EXPECT_NE(std::floor(world.send_times_[i] / kPeriod + 1e-9), std::floor(world.send_times_[i - 1] / kPeriod + 1e-9))
        << "targets " << i - 1 << " and " << i << " in one period";
  }
  // The log names it: the stalled tick's duration, then the skip on the next row.
  const std::vector<Row> rows = rows_of(log);
  ASSERT_EQ(static_cast<long>(rows.size()), r.ticks);
  EXPECT_NEAR(rows[30].dur, 3.5 * kPeriod, 1e-9);
  EXPECT_EQ(rows[31].skipped, 3);
  EXPECT_NEAR(rows[31].t, 0.68, 1e-9);
  EXPECT_NEAR(rows[31].late, 0.0, 1e-9);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (i != 31) {
      EXPECT_EQ(rows[i].skipped, 0) << i;
    }
  }
}

TEST(SessionRealtime, ConsecutiveOverrunsStopWithTheNamedReason) {
  TimedWorld world;
  world.work_s = [](int tick) { return tick >= 20 ? 1.5 * kPeriod : 0.001; };  // every tick from 20 overruns
  HybridController controller(free_space_teleop(), Parameters{});
  SessionOptions opt;
  opt.duration_s = 5.0;
  opt.max_consecutive_overruns = 5;
  Session session(world, world, world, world, controller, opt);
  std::stringstream log;
  TickLogWriter writer(log);
  session.set_sink(&writer);
  const SessionResult r = session.run();
  EXPECT_EQ(r.stop, SafetyReason::kTickOverrun);
  EXPECT_NE(r.reason.find("tick overrun: 5 consecutive ticks"), std::string::npos) << r.reason;
  EXPECT_EQ(r.ticks, 20 + 5 + 1);  // five overruns, then the tick that holds
  EXPECT_GE(world.holds_, 1);
  const std::vector<Row> rows = rows_of(log);
  ASSERT_FALSE(rows.empty());
  EXPECT_EQ(rows.back().safety, "tick_overrun");
  EXPECT_EQ(rows[rows.size() - 2].safety, "ok");
}

TEST(SessionRealtime, OverrunsOnlyCountedWhenNotConfiguredToStop) {
  TimedWorld world;
  world.work_s = [](int tick) { return tick % 2 == 0 ? 1.5 * kPeriod : 0.001; };  // every other tick overruns
  HybridController controller(free_space_teleop(), Parameters{});
  SessionOptions opt;
  opt.duration_s = 1.0;
  opt.max_consecutive_overruns = 2;  // never two in a row here
  Session session(world, world, world, world, controller, opt);
  const SessionResult r = session.run();
  EXPECT_EQ(r.stop, SafetyReason::kOk) << r.reason;
  EXPECT_GT(r.overrun_ticks, 10);
  EXPECT_EQ(r.ticks + r.skipped_ticks, 50);
}

TEST(SessionRealtime, InputAgesAreJudgedAgainstTheActualTickTime) {
  // The F/T data is stamped at each deadline; one wake-up comes 0.15 s late. Against the
  // nominal tick time the data would look fresh; against the actual time it is stale.
  TimedWorld world;
  world.ft_stamps_nominal = true;
  world.oversleep_s = [](int tick) { return tick == 40 ? 0.15 : 0.0; };
  ControllerConfig cfg = free_space_teleop();
  HybridController controller(cfg, Parameters{});
  ASSERT_LT(cfg.safety.max_input_age_s, 0.15);
  SessionOptions opt;
  opt.duration_s = 2.0;
  Session session(world, world, world, world, controller, opt);
  std::stringstream log;
  TickLogWriter writer(log);
  session.set_sink(&writer);
  const SessionResult r = session.run();
  EXPECT_EQ(r.stop, SafetyReason::kFtStale) << r.reason;
  EXPECT_NEAR(r.stop_value, 0.15, 1e-9);
  const std::vector<Row> rows = rows_of(log);
  ASSERT_EQ(rows.size(), 41u);
  EXPECT_NEAR(rows.back().late, 0.15, 1e-9);
  EXPECT_NEAR(rows.back().t, 0.95, 1e-9);
}

/// A sink that fails after `fail_after` rows.
class FailingSink final : public TickSink {
 public:
  void write(const ControllerInput&, const ControllerOutput&) override { ++rows; }
  const char* failure() const override { return rows > 10 ? "cannot write log.csv: No space left on device" : nullptr; }
  int rows = 0;
};

TEST(SessionRealtime, ASinkThatCannotRecordStopsWithItsReason) {
  TimedWorld world;
  HybridController controller(free_space_teleop(), Parameters{});
  SessionOptions opt;
  opt.duration_s = 2.0;
  Session session(world, world, world, world, controller, opt);
  FailingSink sink;
  session.set_sink(&sink);
  const SessionResult r = session.run();
  EXPECT_EQ(r.stop, SafetyReason::kLogFailure);
  EXPECT_NE(r.reason.find("tick log: cannot write log.csv: No space left on device"), std::string::npos) << r.reason;
  EXPECT_EQ(r.ticks, 12);  // the 11th row failed; the next tick holds
  EXPECT_GE(world.holds_, 1);
}

TEST(SessionRealtime, AFullLogRingStopsAndAWriteErrorIsNamed) {
  // The log goes into a pipe nobody reads: the pipe fills, the writer thread blocks, its
  // ring of 16 records fills, and the Session stops naming the full ring. Closing the read
  // end then makes the writer's write fail (EPIPE), which finish() reports too.
  std::signal(SIGPIPE, SIG_IGN);
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  TimedWorld world;
  HybridController controller(free_space_teleop(), Parameters{});
  SessionOptions opt;
  opt.duration_s = 600.0;
  Session session(world, world, world, world, controller, opt);
  TickLogThread log(fds[1], "pipe", 16);
  session.set_sink(&log);
  const SessionResult r = session.run();
  EXPECT_EQ(r.stop, SafetyReason::kLogFailure);
  EXPECT_NE(r.reason.find("its ring of 16 preallocated ticks is full"), std::string::npos) << r.reason;
  EXPECT_GE(world.holds_, 1);
  ::close(fds[0]);
  const TickLogStats& stats = log.finish();
  EXPECT_NE(stats.error.find("full"), std::string::npos) << stats.error;
  EXPECT_GT(stats.rows_dropped, 0);
  EXPECT_LT(stats.rows_written, r.ticks);
}

TEST(SessionRealtime, TheLogThreadWritesTheSameBytesAsTheWriter) {
  char path[] = "/tmp/hrcscan_tick_log_thread_XXXXXX";
  const int fd = ::mkstemp(path);
  ASSERT_GE(fd, 0);
  TimedWorld a, b;
  a.work_s = b.work_s = [](int tick) { return tick == 7 ? 0.05 : 0.002; };
  HybridController ca(free_space_teleop(), Parameters{}), cb(free_space_teleop(), Parameters{});
  SessionOptions opt;
  opt.duration_s = 1.0;
  Session sa(a, a, a, a, ca, opt), sb(b, b, b, b, cb, opt);
  std::stringstream expected;
  TickLogWriter writer(expected);
  sa.set_sink(&writer);
  sa.run();
  {
    TickLogThread log(fd, path, 1024);
    sb.set_sink(&log);
    sb.run();
    const TickLogStats& stats = log.finish();
    EXPECT_TRUE(stats.error.empty()) << stats.error;
    EXPECT_EQ(stats.rows_dropped, 0);
    EXPECT_EQ(stats.rows_written, sb.result().ticks);
    EXPECT_NEAR(stats.lateness_max_s, 0.0, 1e-9);
  }
  std::ifstream in(path);
  std::stringstream got;
  got << in.rdbuf();
  ::unlink(path);
  EXPECT_EQ(got.str(), expected.str());
}

TEST(TickRing, ALossyReaderNeverHoldsTheProducerBack) {
  TickRing ring(4);
  ControllerInput in;
  ControllerOutput out;
  TickRecord r;
  EXPECT_FALSE(ring.read_latest(r));
  for (int i = 0; i < 4; ++i) {
    in.t = i;
    EXPECT_TRUE(ring.try_push(in, out, TickTiming{}));
  }
  EXPECT_FALSE(ring.try_push(in, out, TickTiming{}));  // the primary consumer is 4 behind: full
  ASSERT_TRUE(ring.read_latest(r));
  EXPECT_EQ(r.index, 3u);
  EXPECT_EQ(r.in.t, 3.0);
  ASSERT_TRUE(ring.try_pop(r));
  EXPECT_EQ(r.index, 0u);
  in.t = 4;
  EXPECT_TRUE(ring.try_push(in, out, TickTiming{}));  // overwrites record 0's slot
  EXPECT_FALSE(ring.read(0, r));                      // the lossy reader is told it was lapped
  ASSERT_TRUE(ring.read(4, r));
  EXPECT_EQ(r.in.t, 4.0);
  EXPECT_FALSE(ring.read(5, r));  // not written yet
}

/// A robot on real time whose read_state stalls once (the control thread stuck); hold()
/// records the thread it came from.
class StallingWorld final : public RobotInterface, public ForceTorqueSensor, public HapticDevice, public Clock {
 public:
  double now() override { return std::chrono::duration<double>(std::chrono::steady_clock::now() - epoch_).count(); }
  void sleep_until(double t) override {
    std::this_thread::sleep_until(
        epoch_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(t)));
  }
  bool wall_time() const override { return true; }
  bool read_state(RobotState& s) override {
    if (++reads_ == 10) {
      stalling_ = true;
      std::this_thread::sleep_for(std::chrono::seconds(1));
      stalling_ = false;
    }
    s.stamp_s = now();
    s.tcp_RB = pose_;
    return true;
  }
  bool send_target(const Pose& p) override {
    pose_ = p;
    if (held_) ++sent_after_hold_;
    return true;
  }
  void hold() override {
    if (!held_.exchange(true)) {
      hold_thread_ = std::this_thread::get_id();
      held_during_stall_ = stalling_.load();
    }
  }
  bool read(FtSample& f) override {
    f.stamp_s = now();
    return true;
  }
  bool read(HapticReading& h) override {
    h.stamp_s = now();
    return true;
  }
  const std::string& last_error() const override { return error_; }

  std::chrono::steady_clock::time_point epoch_ = std::chrono::steady_clock::now();
  int reads_ = 0;
  std::atomic<bool> stalling_{false}, held_{false}, held_during_stall_{false};
  std::thread::id hold_thread_;
  int sent_after_hold_ = 0;
  Pose pose_ = test::start_pose();
  std::string error_;
};

TEST(SessionRealtime, TheWatchdogHoldsTheRobotWhileTheControlThreadIsStuck) {
  StallingWorld world;
  HybridController controller(free_space_teleop(), Parameters{});
  SessionOptions opt;
  opt.duration_s = 3.0;
  opt.watchdog_periods = 3;
  opt.max_consecutive_overruns = 0;  // the stall alone: not the overrun stop
  Session session(world, world, world, world, controller, opt);
  const SessionResult r = session.run();
  EXPECT_TRUE(world.held_);
  EXPECT_TRUE(world.held_during_stall_) << "hold came after the stall, not from the watchdog";
  EXPECT_NE(world.hold_thread_, std::this_thread::get_id());
  EXPECT_EQ(world.sent_after_hold_, 0);
  EXPECT_TRUE(r.watchdog_fired);
  EXPECT_EQ(r.stop, SafetyReason::kWatchdog);
  EXPECT_NE(r.reason.find("watchdog: no control tick started for"), std::string::npos) << r.reason;
  EXPECT_LE(r.ticks, 12);  // the stuck tick, then the one that latches the stop
}

TEST(SessionRealtime, NoWatchdogOnASimulatedClock) {
  // The simulator's clock stands still while a tick computes: nothing is measured.
  TimedWorld world;
  HybridController controller(free_space_teleop(), Parameters{});
  SessionOptions opt;
  opt.duration_s = 1.0;
  struct SimClock final : Clock {
    explicit SimClock(TimedWorld& w) : world(w) {}
    TimedWorld& world;
    double now() override { return world.t_; }
    void sleep_until(double s) override { world.t_ = s; }
  } clock(world);
  Session session(world, world, world, clock, controller, opt);
  std::stringstream log;
  TickLogWriter writer(log);
  session.set_sink(&writer);
  const SessionResult r = session.run();
  EXPECT_EQ(r.ticks, 50);
  EXPECT_EQ(r.skipped_ticks, 0);
  for (const Row& row : rows_of(log)) {
    EXPECT_EQ(row.late, 0.0);
    EXPECT_EQ(row.dur, 0.0);
    EXPECT_EQ(row.skipped, 0);
  }
}

}  // namespace
}  // namespace hrcscan
