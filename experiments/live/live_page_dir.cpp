#include "experiments/live/live_page_dir.hpp"

#include <cstdlib>
#include <stdexcept>

namespace hrcscan::live {

std::filesystem::path live_page_dir() {
  std::filesystem::path dir;
  if (const char* env = std::getenv("HRCSCAN_LIVE_PAGE_DIR"); env && *env) {
    dir = env;
  } else {
    std::error_code ec;
    const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (ec) throw std::runtime_error("live view: cannot find the running executable (/proc/self/exe)");
    dir = exe.parent_path().parent_path() / "share" / "hrcscan" / "live";
  }
  std::error_code ec;
  if (!std::filesystem::is_regular_file(dir / "index.html", ec))
    throw std::runtime_error("live view: no page in " + dir.string() +
                             " (index.html missing: rebuild, or set HRCSCAN_LIVE_PAGE_DIR)");
  return dir;
}

}  // namespace hrcscan::live
