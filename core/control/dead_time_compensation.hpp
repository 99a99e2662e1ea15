#pragma once
// Dead-time compensation of the contact force (a Smith predictor; not in the paper).
// The robot plays each target after its command latency L, so the F/T reading of tick
// k shows the targets sent up to k − D only, D = round(L/T) + 1 ticks (the lookahead,
// and the tick the reading is a mean over). Every target since then is already on its
// way: the force loop of Eq. (37), acting on the reading alone, commands again what it
// has commanded, and behind 60–120 ms it rings on a stiff surface at gains that settle
// it at 20 ms. With the surface stiffness k̂_e measured at the touch, the force the
// targets in flight beyond a reference latency L_ref will add is known:
//     f̂(k) = f_e(k) − k̂_e · F[x_c(k − D_ref) − x_c(k − D)],   D_ref = round(L_ref/T) + 1
// (x_c along tool Z, + into the surface; pressing reads negative; F the controller's own
// F/T filter, so the prediction lags as the reading does). The loop acts on f̂, and sees
// the latency it was tuned behind, L_ref, whatever the robot's: gains validated at 20 ms
// keep their loop at 120 ms. What the latency still costs is the surface's own
// disturbance (a rib, the dome under a stroke), which no feedback sees earlier than L.
//
// A wrong k̂_e scales only the compensated part (a loop between the delayed and the
// reference one); a brake or a change of contact state restarts it (nothing in flight).
// Real-time safe: the history is allocated in the constructor.

#include <vector>

#include "core/control/controller_config.hpp"
#include "core/control/ft_filter.hpp"

namespace hrcscan {

class DeadTimeCompensator {
 public:
  /// `reference_ticks` D_ref, `extra_ticks` D − D_ref (0: off); `filter`: the F/T filter
  /// the measured force goes through.
  DeadTimeCompensator(int reference_ticks, int extra_ticks, const FtFilterConfig& filter);

  /// Nothing commanded so far is in flight (a brake discarded it, or contact began or ended):
  /// `x_c` is the displacement commanded so far (m).
  void restart(double x_c) noexcept;
  /// The tick's correction to add to the measured force (N along tool Z):
  /// −k̂·F[x_c(k − D_ref) − x_c(k − D)], `x_c` = x_c(k − 1), the displacement commanded up
  /// to the last tick (before this tick's command).
  double step(double x_c, double stiffness_n_per_m, double dt) noexcept;
  bool enabled() const noexcept { return extra_ticks_ > 0; }

 private:
  int reference_ticks_;
  int extra_ticks_;
  std::vector<double> history_;  ///< x_c(k − 1) … x_c(k − D), a ring; head_ the newest
  int head_ = 0;
  FtFilter filter_;
};

}  // namespace hrcscan
