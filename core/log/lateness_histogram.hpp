#pragma once
// Tick lateness percentiles in bounded memory: a fixed histogram (allocated once, in
// the constructor) instead of every sample kept, so an eight-hour run costs what a
// minute does. Bins of 1 µs up to 10 ms and of 100 µs up to 1 s, one bin above; the
// maximum is kept exactly. A percentile is the upper edge of the bin holding the
// sample of rank ceil(q·n) (never above the maximum): at most 1 µs high below 10 ms.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace hrcscan {

class LatenessHistogram {
 public:
  static constexpr double kFineBin_s = 1e-6;  ///< bin width below kFineEnd_s
  static constexpr double kFineEnd_s = 10e-3;
  static constexpr double kCoarseBin_s = 100e-6;  ///< bin width from kFineEnd_s to kCoarseEnd_s
  static constexpr double kCoarseEnd_s = 1.0;
  static constexpr std::size_t kFineBins = 10000;
  static constexpr std::size_t kCoarseBins = 9900;
  static constexpr std::size_t kBins = kFineBins + kCoarseBins + 1;  ///< the last: above kCoarseEnd_s

  LatenessHistogram() : counts_(kBins, 0) {}

  /// Adds one sample (s; below 0 counts as 0; NaN is ignored). No allocation.
  void add(double lateness_s) noexcept {
    if (std::isnan(lateness_s)) return;
    const double v = std::max(0.0, lateness_s);
    ++counts_[bin_of(v)];
    ++n_;
    max_ = n_ == 1 ? v : std::max(max_, v);
  }

  std::uint64_t count() const noexcept { return n_; }
  /// The largest sample (s); NaN without samples.
  double max() const noexcept { return n_ == 0 ? std::nan("") : max_; }

  /// The q-quantile (0 <= q <= 1; s), as said above; NaN without samples.
  double percentile(double q) const noexcept {
    if (n_ == 0) return std::nan("");
    const double rank_d = std::ceil(std::clamp(q, 0.0, 1.0) * static_cast<double>(n_));
    const std::uint64_t rank = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(rank_d));
    std::uint64_t seen = 0;
    for (std::size_t b = 0; b < kBins; ++b) {
      seen += counts_[b];
      if (seen >= rank) return std::min(upper_edge(b), max_);
    }
    return max_;
  }

 private:
  static std::size_t bin_of(double v) noexcept {
    if (v < kFineEnd_s) return std::min(kFineBins - 1, static_cast<std::size_t>(v / kFineBin_s));
    if (v < kCoarseEnd_s) {
      return kFineBins + std::min(kCoarseBins - 1, static_cast<std::size_t>((v - kFineEnd_s) / kCoarseBin_s));
    }
    return kBins - 1;
  }
  static double upper_edge(std::size_t b) noexcept {
    if (b < kFineBins) return static_cast<double>(b + 1) * kFineBin_s;
    if (b < kFineBins + kCoarseBins) return kFineEnd_s + static_cast<double>(b - kFineBins + 1) * kCoarseBin_s;
    return HUGE_VAL;  // above 1 s: the maximum bounds it
  }

  std::vector<std::uint64_t> counts_;
  std::uint64_t n_ = 0;
  double max_ = 0.0;
};

}  // namespace hrcscan
