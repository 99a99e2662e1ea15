#include "experiments/run/run_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

namespace hrcscan::experiments {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;
constexpr double kTimeEps = 1e-9;
constexpr std::size_t kApproachWindowTicks = 10;

/// Nearest-rank percentile (q in (0, 1]) of `v` (sorted in place); NaN if empty.
double percentile(std::vector<double>& v, double q) {
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size())));
  return v[std::clamp<std::size_t>(rank, 1, v.size()) - 1];
}

/// Index of the settling tick at or after `from`, or n if none.
std::size_t settling_index(const RunTrace& tr, std::size_t from) {
  const std::size_t n = tr.size();
  // next_bad[i]: the first tick j >= i outside the band (n if none).
  std::vector<std::size_t> next_bad(n + 1, n);
  for (std::size_t i = n; i-- > from;)
    next_bad[i] = std::abs(tr.f_ez_n[i] - tr.f_d_n[i]) <= kSettleBand ? next_bad[i + 1] : i;
  const double t_end = tr.t_s[n - 1];
  for (std::size_t k = from; k < n; ++k) {
    const double until = tr.t_s[k] + kSettleHold;
    if (until > t_end + kTimeEps) break;  // the hold would run past the end of the run
    const std::size_t bad = next_bad[k];
    if (bad == n || tr.t_s[bad] > until + kTimeEps) return k;
  }
  return n;
}

}  // namespace

RunSummary summarize(const RunTrace& tr) {
  const std::size_t n = tr.size();
  if (tr.f_ez_n.size() != n || tr.f_d_n.size() != n || tr.true_normal_n.size() != n || tr.contact.size() != n ||
      tr.angle_rad.size() != n || tr.safety_ok.size() != n)
    throw std::invalid_argument("RunTrace: columns of different lengths");
  RunSummary s;
  s.ticks = static_cast<long>(n);
  s.wall_time_s = tr.wall_time_s;
  if (n == 0) {
    s.settling_time_s = s.first_contact_s = kNaN;
    return s;
  }
  const double dt = n > 1 ? (tr.t_s[n - 1] - tr.t_s[0]) / static_cast<double>(n - 1) : 0.0;
  s.sim_time_s = tr.t_s[n - 1] - tr.t_s[0] + dt;
  s.real_time_factor = tr.wall_time_s > 0.0 ? s.sim_time_s / tr.wall_time_s : kNaN;

  bool ok_before = true;
  for (std::size_t i = 0; i < n; ++i) {
    s.peak_force_n = std::max(s.peak_force_n, std::abs(tr.f_ez_n[i]));
    const bool ok = tr.safety_ok[i] != 0;
    if (ok_before && !ok) ++s.safety_stops;
    ok_before = ok;
  }

  std::size_t first = 0;
  while (first < n && !(tr.contact[first] > 0.0)) ++first;
  if (first == n) {
    s.first_contact_s = s.settling_time_s = kNaN;
    s.steady_rms_error_n = s.mean_normal_angle_deg = s.p95_normal_angle_deg = kNaN;
    s.scan_force_mean_n = s.scan_force_std_n = s.mean_true_normal_force_n = kNaN;
    s.contact_lost_fraction = 1.0;
    return s;
  }
  s.first_contact_s = tr.t_s[first];
  for (std::size_t i = first; i < n && tr.t_s[i] < s.first_contact_s + kFirstContactWindow - kTimeEps; ++i)
    s.first_contact_peak_n = std::max(s.first_contact_peak_n, std::abs(tr.f_ez_n[i]));
  if (tr.z_m.size() == n) {
    // The probe starts above the skin, tool Z down: its approach is its descent in RB z
    // (the gap to the skin also changes as the operator strokes over the dome).
    // Over kApproachWindowTicks: the measured pose comes in monitor frames that do not
    // divide the tick, so a one-tick difference reads up to a frame's worth too fast.
    for (std::size_t i = kApproachWindowTicks; i <= first; ++i)
      s.approach_speed_m_s = std::max(s.approach_speed_m_s, (tr.z_m[i - kApproachWindowTicks] - tr.z_m[i]) /
                                                                (tr.t_s[i] - tr.t_s[i - kApproachWindowTicks]));
  } else {
    s.approach_speed_m_s = kNaN;
  }

  const std::size_t settle = settling_index(tr, first);
  s.settling_time_s = settle < n ? tr.t_s[settle] - tr.t_s[first] : kNaN;

  // Steady window.
  const std::size_t steady_from = settle < n ? settle : first;
  double sq = 0.0, fn = 0.0;
  long in1 = 0, in2 = 0;
  for (std::size_t i = steady_from; i < n; ++i) {
    const double e = tr.f_ez_n[i] - tr.f_d_n[i];
    sq += e * e;
    in1 += std::abs(e) <= 1.0 ? 1 : 0;
    in2 += std::abs(e) <= 2.0 ? 1 : 0;
    fn += tr.true_normal_n[i];
  }
  const double m = static_cast<double>(n - steady_from);
  s.steady_rms_error_n = std::sqrt(sq / m);
  s.within_1n_fraction = static_cast<double>(in1) / m;
  s.within_2n_fraction = static_cast<double>(in2) / m;
  s.mean_true_normal_force_n = fn / m;

  // After first contact: angles in contact, contact lost.
  std::vector<double> angles;
  angles.reserve(n - first);
  long lost = 0;
  double angle_sum = 0.0;
  for (std::size_t i = first; i < n; ++i) {
    if (tr.contact[i] > 0.0) {
      const double a = tr.angle_rad[i] * kRadToDeg;
      angles.push_back(a);
      angle_sum += a;
    } else {
      ++lost;
    }
  }
  s.contact_lost_fraction = static_cast<double>(lost) / static_cast<double>(n - first);
  s.mean_normal_angle_deg = angles.empty() ? kNaN : angle_sum / static_cast<double>(angles.size());
  s.p95_normal_angle_deg = percentile(angles, 0.95);

  // Scan window: mean and (population) standard deviation of f_ez over the
  // ticks from first contact + kScanWindowDelay that precede the first stop
  // (a stopped robot holds still: its flat force is not scanning). If that
  // leaves less than kSettleHold of ticks, every tick from first contact to the
  // stop is used.
  std::size_t stop = first;
  while (stop < n && tr.safety_ok[stop] != 0) ++stop;
  const double scan_from = s.first_contact_s + kScanWindowDelay;
  std::size_t from = first;
  while (from < stop && tr.t_s[from] + kTimeEps < scan_from) ++from;
  if (dt > 0.0 && static_cast<double>(stop - from) * dt < kSettleHold - kTimeEps) from = first;
  if (stop == from) {
    s.scan_force_mean_n = s.scan_force_std_n = kNaN;
  } else {
    double sum = 0.0;
    for (std::size_t i = from; i < stop; ++i) sum += tr.f_ez_n[i];
    const double count = static_cast<double>(stop - from);
    s.scan_force_mean_n = sum / count;
    double sum2 = 0.0;
    for (std::size_t i = from; i < stop; ++i)
      sum2 += (tr.f_ez_n[i] - s.scan_force_mean_n) * (tr.f_ez_n[i] - s.scan_force_mean_n);
    s.scan_force_std_n = std::sqrt(sum2 / count);
  }
  return s;
}

const std::vector<const char*>& summary_keys() {
  static const std::vector<const char*> keys = {"settling_time_s",
                                                "steady_rms_error_n",
                                                "within_1n_fraction",
                                                "within_2n_fraction",
                                                "peak_force_n",
                                                "mean_normal_angle_deg",
                                                "p95_normal_angle_deg",
                                                "contact_lost_fraction",
                                                "safety_stops",
                                                "sim_time_s",
                                                "wall_time_s",
                                                "real_time_factor",
                                                "first_contact_s",
                                                "scan_force_mean_n",
                                                "scan_force_std_n",
                                                "mean_true_normal_force_n",
                                                "first_contact_peak_n",
                                                "approach_speed_m_s",
                                                "ticks"};
  return keys;
}

double summary_value(const RunSummary& s, const std::string& key) {
  if (key == "settling_time_s") return s.settling_time_s;
  if (key == "steady_rms_error_n") return s.steady_rms_error_n;
  if (key == "within_1n_fraction") return s.within_1n_fraction;
  if (key == "within_2n_fraction") return s.within_2n_fraction;
  if (key == "peak_force_n") return s.peak_force_n;
  if (key == "mean_normal_angle_deg") return s.mean_normal_angle_deg;
  if (key == "p95_normal_angle_deg") return s.p95_normal_angle_deg;
  if (key == "contact_lost_fraction") return s.contact_lost_fraction;
  if (key == "safety_stops") return static_cast<double>(s.safety_stops);
  if (key == "sim_time_s") return s.sim_time_s;
  if (key == "wall_time_s") return s.wall_time_s;
  if (key == "real_time_factor") return s.real_time_factor;
  if (key == "first_contact_s") return s.first_contact_s;
  if (key == "scan_force_mean_n") return s.scan_force_mean_n;
  if (key == "scan_force_std_n") return s.scan_force_std_n;
  if (key == "mean_true_normal_force_n") return s.mean_true_normal_force_n;
  if (key == "first_contact_peak_n") return s.first_contact_peak_n;
  if (key == "approach_speed_m_s") return s.approach_speed_m_s;
  if (key == "ticks") return static_cast<double>(s.ticks);
  return kNaN;
}

nlohmann::ordered_json summary_json(const RunSummary& s) {
  nlohmann::ordered_json ordered;
  for (const char* key : summary_keys()) {
    const double v = summary_value(s, key);
    const std::string k = key;
    if (k == "safety_stops" || k == "ticks")
      ordered[k] = static_cast<long>(v);
    else if (std::isfinite(v))
      ordered[k] = v;
    else
      ordered[k] = nullptr;
  }
  return ordered;
}

}  // namespace hrcscan::experiments
