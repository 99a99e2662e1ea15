// hrcscan view DIR: the live view's page for a finished run — DIR/log.csv (of
// `hrcscan run` or `hrcscan deploy`) loaded whole and shown statically, served on
// loopback (or with a token) until Ctrl-C.

#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>
#include <thread>

#include "core/io/input_error.hpp"
#include "experiments/cli/interrupt_guard.hpp"
#include "experiments/cli/live_options.hpp"
#include "experiments/cli/verb.hpp"
#include "experiments/live/live_frame.hpp"
#include "experiments/live/live_log.hpp"

namespace hrcscan::cli {

class ViewVerb final : public Verb {
 public:
  void setup(CLI::App& app) override {
    app.add_option("dir", dir_, "a run's folder (holding log.csv), or a tick log CSV itself")->required();
    app.add_option("--live", endpoint_,
                   std::string("serve on ADDR:PORT (default ") + live::kDefaultLiveEndpoint +
                       "; a non-loopback address needs --live-token; port 0: any free port)");
    app.add_option("--live-token", token_file_, "a file holding the token every request must carry");
    app.add_option("--duration", duration_s_, "stop serving after this long (s; default: until Ctrl-C)")
        ->check(CLI::NonNegativeNumber);
  }
  int run() override {
    std::filesystem::path log = dir_;
    std::error_code ec;
    if (std::filesystem::is_directory(log, ec)) log /= "log.csv";
    if (!std::filesystem::is_regular_file(log, ec))
      throw InputError(log.string(), "no tick log here (expected a run folder with log.csv)");
    const std::vector<live::LiveSample> samples = live::read_log_samples(log);
    live::LiveServerOptions options;
    options.title = log.string();
    InterruptGuard guard;
    auto server = start_live_server("view", endpoint_, token_file_, std::move(options),
                                    live::frame_json(samples, live::log_counters(samples)));
    std::cerr << "hrcscan view: " << samples.size() << " ticks of " << log.string() << "; Ctrl-C stops\n";
    const auto start = std::chrono::steady_clock::now();
    while (!guard.flag().load()) {
      if (duration_s_ > 0.0 &&
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >= duration_s_)
        break;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    server->stop();
    return 0;
  }

 private:
  std::string dir_, endpoint_, token_file_;
  double duration_s_ = 0.0;
};

HRCSCAN_REGISTER_VERB(ViewVerb, "view", "Show a finished run's log.csv in the live view's page")

}  // namespace hrcscan::cli
