#pragma once
// The figures of a deploy against the emulators from its surface's truth (DeployRig's
// surface_samples): when it touched, the true peak, the approach speed before the touch, and
// how well it held the force after settling. Shared by the TT and the speed channel's HIL tests.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <vector>

#include "tests/emulator/deploy_rig.hpp"

namespace hrcscan::emulator::testing {

struct HilFigures {
  double touch_s = -1.0;      ///< first contact, s after the first sample (< 0: never touched)
  double peak_n = 0.0;        ///< the largest true force
  double approach_m_s = 0.0;  ///< the fastest descent over 50 ms windows before the touch
  double rms_n = 0.0;         ///< RMS force error from `settle_s` after the touch
  double within_share = 0.0;  ///< share of those samples within ±1 N of the desired force
  long held_samples = 0;      ///< how many samples those are
};

/// `desired_n` is the pressing force (positive: the surface's reading).
inline HilFigures hil_figures(const std::vector<SurfaceSample>& truth, double desired_n = 5.0, double settle_s = 2.0) {
  HilFigures f;
  if (truth.empty()) return f;
  const auto seconds = [&](const SurfaceSample& s) {
    return std::chrono::duration<double>(s.t - truth.front().t).count();
  };
  std::size_t back = 0;
  for (const SurfaceSample& s : truth) {
    f.peak_n = std::max(f.peak_n, s.force_n);
    if (f.touch_s < 0.0 && s.force_n > 0.0) f.touch_s = seconds(s);
    if (f.touch_s >= 0.0) continue;
    while (seconds(truth[back]) < seconds(s) - 0.05) ++back;
    const double dt = seconds(s) - seconds(truth[back]);
    if (dt > 0.04) f.approach_m_s = std::max(f.approach_m_s, (truth[back].tcp_z_m - s.tcp_z_m) / dt);
  }
  if (f.touch_s < 0.0) return f;
  double sum_sq = 0.0;
  long within = 0;
  for (const SurfaceSample& s : truth) {
    if (seconds(s) < f.touch_s + settle_s) continue;
    const double e = s.force_n - desired_n;
    sum_sq += e * e;
    within += std::fabs(e) <= 1.0 ? 1 : 0;
    ++f.held_samples;
  }
  if (f.held_samples > 0) {
    f.rms_n = std::sqrt(sum_sq / static_cast<double>(f.held_samples));
    f.within_share = static_cast<double>(within) / static_cast<double>(f.held_samples);
  }
  return f;
}

}  // namespace hrcscan::emulator::testing
