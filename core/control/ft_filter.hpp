#pragma once
// The configurable F/T filter: none, first-order low-pass, or a moving mean.
// The paper filters the force before control (Sec. 3.2) without saying how.

#include <vector>

#include "core/control/controller_config.hpp"
#include "core/control/types.hpp"

namespace hrcscan {

class FtFilter {
 public:
  /// Allocates the moving-mean window here, never in step().
  explicit FtFilter(const FtFilterConfig& config);

  /// Filters one wrench sample taken `dt` seconds after the previous one.
  /// The first sample initialises the state (no start-up transient).
  Wrench step(const Wrench& sample, double dt) noexcept;
  void reset() noexcept;

 private:
  using Vec6 = Eigen::Matrix<double, 6, 1>;
  FtFilterConfig config_;
  bool primed_ = false;
  Vec6 state_ = Vec6::Zero();
  double alpha_dt_ = -1.0;  ///< the dt alpha_ was computed for
  double alpha_ = 0.0;
  std::vector<Vec6, Eigen::aligned_allocator<Vec6>> window_;
  Vec6 window_sum_ = Vec6::Zero();
  int window_count_ = 0;
  int window_next_ = 0;
};

}  // namespace hrcscan
