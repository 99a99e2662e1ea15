// build/bin/hrcscan_tick_lateness_bench: `hrcscan deploy` (the process) against the
// three emulators (hosted by this process), for HRCSCAN_LATENCY_BENCH_S seconds
// (default 60), without and with --realtime, with the live view (--live) unwatched and
// watched by headless Chromium on the same machine; reports the tick start lateness p50,
// p99 and max (ms) from the tick log's tick_late_s column, and the overruns and
// skipped ticks. A figure, not a test: it depends on the machine and its load.
//
//   build/bin/hrcscan_tick_lateness_bench                       # 60 s each
//   HRCSCAN_LATENCY_BENCH_S=10 build/bin/hrcscan_tick_lateness_bench

#include <benchmark/benchmark.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "tests/emulator/deploy_rig.hpp"

namespace hrcscan::emulator::testing {
namespace {

double bench_seconds() {
  const char* s = std::getenv("HRCSCAN_LATENCY_BENCH_S");
  return s ? std::atof(s) : 60.0;
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const auto k = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

/// A free loopback port (bound, read, released).
int free_port() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  ::inet_pton(AF_INET, "127.0.0.1", &a.sin_addr);
  ::bind(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a);
  socklen_t n = sizeof a;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &n);
  ::close(fd);
  return ntohs(a.sin_port);
}

/// Headless Chromium on `url` until the destructor (its own process group, ended by pid).
class Browser {
 public:
  explicit Browser(const std::string& url, const std::filesystem::path& profile) {
    pid_ = ::fork();
    if (pid_ == 0) {
      ::setpgid(0, 0);
      const std::string dir = "--user-data-dir=" + profile.string();
      ::execlp("chromium", "chromium", "--headless=new", "--no-sandbox", "--disable-gpu", "--no-first-run", dir.c_str(),
               url.c_str(), static_cast<char*>(nullptr));
      ::_exit(127);
    }
  }
  ~Browser() {
    if (pid_ > 0) {
      ::kill(-pid_, SIGTERM);
      ::waitpid(pid_, nullptr, 0);
    }
  }

 private:
  pid_t pid_ = -1;
};

void BM_DeployTickLateness(benchmark::State& state) {
  const bool realtime = (state.range(0) & 1) != 0;
  const bool live = (state.range(0) & 2) != 0;
  const bool watched = (state.range(0) & 4) != 0;
  for (auto _ : state) {
    DeployRig rig(realtime ? "bench_rt" : "bench");
    // The emulators share this machine with the deploy: their staleness limits are widened
    // so that a loaded machine measures lateness instead of stopping on a late frame.
    // So are the loop's own stops (the watchdog, consecutive overruns): this measures, it does not stop.
    const auto config =
        rig.write_config(0.5, "", "", "realtime: {watchdog_periods: 100, max_consecutive_overruns: 1000}\n");
    {
      std::ifstream in(config);
      std::stringstream text;
      text << in.rdbuf();
      std::string yaml = text.str();
      for (const auto& [from, to] :
           {std::pair<std::string, std::string>{"monitor_stale_s: 0.04", "monitor_stale_s: 0.2"},
            {"stale_s: 0.02", "stale_s: 0.2"}}) {
        if (const auto at = yaml.find(from); at != std::string::npos) yaml.replace(at, from.size(), to);
      }
      std::ofstream(config) << yaml;
    }
    std::vector<std::string> args = {"--config", config.string(), "--duration", std::to_string(bench_seconds()),
                                     "--quiet",  kUnvalidated};
    if (realtime) args.push_back("--realtime");
    const int port = live ? free_port() : 0;
    if (live) {
      args.push_back("--live");
      args.push_back("127.0.0.1:" + std::to_string(port));
    }
    DeployProcess deploy(args, rig.dir());
    std::unique_ptr<Browser> browser;
    if (watched) {
      // The page is served from the start (before the devices connect): open it once it accepts.
      for (int i = 0; i < 200; ++i) {
        const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
        sockaddr_in a{};
        a.sin_family = AF_INET;
        a.sin_port = htons(static_cast<std::uint16_t>(port));
        ::inet_pton(AF_INET, "127.0.0.1", &a.sin_addr);
        const bool up = ::connect(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) == 0;
        ::close(fd);
        if (up) break;
        std::this_thread::sleep_for(std::chrono::milliseconds(25));
      }
      browser = std::make_unique<Browser>("http://127.0.0.1:" + std::to_string(port) + "/", rig.dir() / "chromium");
    }
    const int code = deploy.wait(bench_seconds() + 60.0);
    browser.reset();
    // A run the deploy stopped early (on a loaded machine the emulators' own threads fall
    // behind: a stale frame) still measured every tick it ran: reported, with its end.
    const std::string err = deploy.stderr_text();
    const auto end = err.rfind("hrcscan deploy: ");
    state.SetLabel(code == 0 ? "ran to the end" : "exit " + std::to_string(code) + ": " + err.substr(end + 16, 90));
    if (!std::filesystem::exists(rig.dir() / "log.csv")) {
      state.SkipWithError(("deploy exit " + std::to_string(code) + ": " + err).c_str());
      return;
    }
    const auto late = log_column(rig.dir() / "log.csv", "tick_late_s");
    const auto skipped = log_column(rig.dir() / "log.csv", "tick_skipped");
    const auto dur = log_column(rig.dir() / "log.csv", "tick_dur_s");
    state.counters["ticks"] = static_cast<double>(late.size());
    state.counters["late_p50_ms"] = 1e3 * quantile(late, 0.50);
    state.counters["late_p99_ms"] = 1e3 * quantile(late, 0.99);
    state.counters["late_max_ms"] = 1e3 * *std::max_element(late.begin(), late.end());
    state.counters["dur_p99_ms"] = 1e3 * quantile(dur, 0.99);
    state.counters["dur_max_ms"] = 1e3 * *std::max_element(dur.begin(), dur.end());
    double s = 0;
    for (double x : skipped) s += x;
    state.counters["skipped"] = s;
  }
}
// Bits: 1 --realtime, 2 --live, 4 headless Chromium on the live page (with --live).
BENCHMARK(BM_DeployTickLateness)->Arg(0)->Arg(1)->Arg(2)->Arg(6)->Arg(7)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace
}  // namespace hrcscan::emulator::testing
