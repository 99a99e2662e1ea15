#pragma once
// The live tests' server options: loopback, any free port, the page from the build tree.

#include <filesystem>

#include "experiments/live/live_server.hpp"

namespace hrcscan::live {

inline LiveServerOptions live_test_options() {
  LiveServerOptions o;
  o.endpoint.host = "127.0.0.1";
  o.endpoint.port = 0;
  o.page_dir = std::filesystem::path(HRCSCAN_BINARY_DIR) / "share" / "hrcscan" / "live";
  return o;
}

}  // namespace hrcscan::live
