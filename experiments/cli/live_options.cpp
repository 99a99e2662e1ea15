#include "experiments/cli/live_options.hpp"

#include <iostream>

#include "core/io/input_error.hpp"
#include "experiments/live/live_page_dir.hpp"
#include "experiments/live/live_token.hpp"

namespace hrcscan::cli {

void LiveOptions::add(CLI::App& app) {
  live_ = app.add_option("--live", endpoint_,
                         std::string("serve a read-only live view (force, tilt, contact, clutch, TCP, safety) on "
                                     "ADDR:PORT (default ") +
                             live::kDefaultLiveEndpoint +
                             "; a non-loopback address needs --live-token; port 0: any free port)")
              ->expected(0, 1);
  app.add_option("--live-token", token_file_,
                 "a file holding the token every live-view request must carry (?token= or Authorization: "
                 "Bearer); required for a non-loopback --live address")
      ->needs(live_);
}

std::unique_ptr<live::LiveServer> LiveOptions::start(const std::string& verb, const std::string& title,
                                                     double tick_period_s) const {
  live::LiveServerOptions options;
  options.title = title;
  options.tick_period_s = tick_period_s;
  return start_live_server(verb, endpoint_, token_file_, std::move(options));
}

std::unique_ptr<live::LiveServer> start_live_server(const std::string& verb, const std::string& endpoint,
                                                    const std::string& token_file, live::LiveServerOptions options,
                                                    std::string log_json) {
  options.endpoint = live::parse_live_endpoint(endpoint.empty() ? live::kDefaultLiveEndpoint : endpoint);
  if (!token_file.empty()) options.token = live::read_token_file(token_file);
  if (!options.token && !live::is_loopback(options.endpoint.host))
    throw InputError("--live " + options.endpoint.text(),
                     "a non-loopback address needs --live-token FILE (anyone on the network could watch)");
  options.page_dir = live::live_page_dir();
  auto server = std::make_unique<live::LiveServer>(std::move(options));
  if (!log_json.empty()) server->set_log(std::move(log_json));
  server->start();
  const bool token = !token_file.empty();
  std::string url = server->url();
  if (token) url = url.substr(0, url.find('?')) + "?token=<the token of " + token_file + ">";
  std::cerr << "hrcscan " << verb << ": live view on " << url << " (read-only)\n";
  // Never silently at the control thread's priority: say what the server's threads got.
  if (!server->thread_priority().idle)
    std::cerr << "hrcscan " << verb << ": live view: its threads could not take SCHED_IDLE, running at "
              << server->thread_priority().how << "\n";
  return server;
}

}  // namespace hrcscan::cli
