#include "core/control/dead_time_compensation.hpp"

#include <algorithm>

namespace hrcscan {

DeadTimeCompensator::DeadTimeCompensator(int reference_ticks, int extra_ticks, const FtFilterConfig& filter)
    : reference_ticks_(std::max(1, reference_ticks)),
      extra_ticks_(std::max(0, extra_ticks)),
      history_(static_cast<std::size_t>(reference_ticks_ + extra_ticks_), 0.0),
      filter_(filter) {
  restart(0.0);
}

void DeadTimeCompensator::restart(double x_c) noexcept {
  std::fill(history_.begin(), history_.end(), x_c);
  head_ = 0;
  filter_.reset();
  filter_.step(Wrench{}, 0.0);  // primed at rest: nothing in flight, as the reading's own filter has been
}

double DeadTimeCompensator::step(double x_c, double stiffness_n_per_m, double dt) noexcept {
  if (!enabled()) return 0.0;
  const int n = static_cast<int>(history_.size());  // D
  head_ = (head_ + 1) % n;
  history_[static_cast<std::size_t>(head_)] = x_c;  // x_c(k − 1)
  // j ticks further back than x_c(k − 1): x_c(k − 1 − j).
  auto back = [&](int j) { return history_[static_cast<std::size_t>((head_ - j + n) % n)]; };
  Wrench in_flight;
  in_flight.force.z() = back(reference_ticks_ - 1) - back(n - 1);  // x_c(k − D_ref) − x_c(k − D)
  return -stiffness_n_per_m * filter_.step(in_flight, dt).force.z();
}

}  // namespace hrcscan
