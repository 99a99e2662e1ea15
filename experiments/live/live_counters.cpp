#include "experiments/live/live_counters.hpp"

#include <algorithm>
#include <cmath>

namespace hrcscan::live {

double LatenessWindow::p99() const {
  const std::size_t n = std::min(next_, values_.size());
  if (n == 0) return std::numeric_limits<double>::quiet_NaN();
  std::vector<double> v(values_.begin(), values_.begin() + static_cast<std::ptrdiff_t>(n));
  // Nearest rank: the ceil(0.99 n)-th smallest.
  const std::size_t k = static_cast<std::size_t>(std::ceil(0.99 * static_cast<double>(n))) - 1;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

}  // namespace hrcscan::live
