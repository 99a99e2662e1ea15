#pragma once
// Where the live view's page and uPlot's files are: copied into the build tree at
// configure time (experiments/live/CMakeLists.txt) and installed beside the data.

#include <filesystem>

namespace hrcscan::live {

/// $HRCSCAN_LIVE_PAGE_DIR if set, else <folder of the running executable>/../share/hrcscan/live
/// (build/bin/hrcscan -> build/share/hrcscan/live; PREFIX/bin/hrcscan -> PREFIX/share/hrcscan/live).
/// Throws std::runtime_error naming the folder if index.html is not in it.
std::filesystem::path live_page_dir();

}  // namespace hrcscan::live
