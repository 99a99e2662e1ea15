#pragma once
// The live view's options of `hrcscan run` and `hrcscan deploy` (--live [ADDR:PORT],
// --live-token FILE) and the server they start (experiments/live/live_server.hpp).

#include <CLI/CLI.hpp>
#include <memory>
#include <string>

#include "experiments/live/live_server.hpp"

namespace hrcscan::cli {

class LiveOptions {
 public:
  /// Adds --live and --live-token to `app`.
  void add(CLI::App& app);
  bool enabled() const { return live_ && live_->count() > 0; }
  /// Checks the address and token (InputError: a bad address, a non-loopback address
  /// without a token, a missing token file), loads the page, binds (InputError naming
  /// ADDR:PORT) and starts serving; prints the URL on stderr as "hrcscan VERB: live view ...".
  std::unique_ptr<live::LiveServer> start(const std::string& verb, const std::string& title,
                                          double tick_period_s) const;

 private:
  CLI::Option* live_ = nullptr;
  std::string endpoint_;
  std::string token_file_;
};

/// Checks and starts a server with `options` (endpoint, token file, page) as LiveOptions::start
/// does; with `log_json` (live::frame_json of a log) it serves that log (`hrcscan view`).
std::unique_ptr<live::LiveServer> start_live_server(const std::string& verb, const std::string& endpoint,
                                                    const std::string& token_file, live::LiveServerOptions options,
                                                    std::string log_json = {});

}  // namespace hrcscan::cli
