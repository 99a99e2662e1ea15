#include "identification/friction_identification.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/io/csv_table.hpp"
#include "core/io/input_error.hpp"
#include "identification/calibration_result.hpp"
#include "identification/load_model.hpp"

namespace hrcscan::identification {
namespace {

struct Row {
  double normal;    ///< |F_N| (N)
  double friction;  ///< F_f (N)
};

std::vector<Row> sliding_rows(const FrictionSamples& samples, const LoadParameters& load,
                              const FrictionOptions& options, std::size_t min_rows) {
  std::vector<Row> rows;
  rows.reserve(samples.samples.size());
  for (const auto& s : samples.samples) {
    if (s.v_RE.norm() < options.static_speed_mps) continue;      // static: friction not kinetic
    const Wrench e = compensate_load(load, s.q_RB_SS, s.ft_SS);  // Eqs. (17)–(20)
    const double fn = std::abs(e.force.z());                     // Eq. (22)
    if (fn < options.min_normal_force_n) continue;
    rows.push_back({fn, std::hypot(e.force.x(), e.force.y())});  // Eq. (23)
  }
  if (rows.size() < min_rows)
    throw InputError(samples.name, std::to_string(rows.size()) +
                                       " row(s) slide in contact (|v| >= " + format_double(options.static_speed_mps) +
                                       " m/s and |F_N| >= " + format_double(options.min_normal_force_n) +
                                       " N); need at least " + std::to_string(min_rows));
  return rows;
}

double median(std::vector<double> v) {
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  double m = *mid;
  if (v.size() % 2 == 0) m = 0.5 * (m + *std::max_element(v.begin(), mid));
  return m;
}

}  // namespace

FrictionResult identify_friction_paper(const FrictionSamples& samples, const LoadParameters& load,
                                       const FrictionOptions& options) {
  const auto rows = sliding_rows(samples, load, options, 1);
  FrictionResult r;
  r.method = "paper";
  r.rows = samples.samples.size();
  r.sliding_rows = r.rows_used = rows.size();
  double sum = 0.0;
  for (const auto& row : rows) sum += std::abs(row.friction / row.normal);
  const double n = static_cast<double>(rows.size());
  r.mu_k = sum / n;  // Eq. (24)
  double var = 0.0;
  double sq = 0.0;
  for (const auto& row : rows) {
    var += std::pow(std::abs(row.friction / row.normal) - r.mu_k, 2);
    sq += std::pow(row.friction - r.mu_k * row.normal, 2);
  }
  r.mu_k_std = rows.size() > 1 ? std::sqrt(var / (n - 1.0) / n) : 0.0;
  r.residual_rms_n = std::sqrt(sq / n);
  return r;
}

FrictionResult identify_friction_robust(const FrictionSamples& samples, const LoadParameters& load,
                                        const FrictionOptions& options) {
  const auto rows = sliding_rows(samples, load, options, 3);
  const std::size_t n = rows.size();
  std::vector<double> ratios(n);
  for (std::size_t i = 0; i < n; ++i) ratios[i] = rows[i].friction / rows[i].normal;
  double mu = median(ratios);
  const double c = options.tukey_c;
  std::vector<double> res(n);
  double scale = 0.0;
  auto rescale = [&] {
    for (std::size_t i = 0; i < n; ++i) res[i] = rows[i].friction - mu * rows[i].normal;
    std::vector<double> tmp = res;
    scale = std::max(robust_sigma(tmp), 1e-12);
  };
  // Two scale estimates: from the median-ratio start, then from the first fit.
  for (int round = 0; round < 2; ++round) {
    rescale();
    for (int it = 0; it < options.max_iterations; ++it) {
      double num = 0.0;
      double den = 0.0;
      for (std::size_t i = 0; i < n; ++i) {
        const double u = (rows[i].friction - mu * rows[i].normal) / (c * scale);
        if (std::abs(u) >= 1.0) continue;
        const double w = (1.0 - u * u) * (1.0 - u * u);
        num += w * rows[i].friction * rows[i].normal;
        den += w * rows[i].normal * rows[i].normal;
      }
      if (den <= 0.0) break;
      const double next = num / den;  // weighted LS of F_f = μ·|F_N| (Eq. 21)
      const bool done = std::abs(next - mu) <= 1e-12 * std::max(1.0, std::abs(mu));
      mu = next;
      if (done) break;
    }
  }

  FrictionResult r;
  r.method = "robust";
  r.rows = samples.samples.size();
  r.sliding_rows = n;
  r.mu_k = mu;
  // Sandwich variance of an M-estimator: σ²·[Σψ²/(n−1)] / [Σψ'/n]² / Σx².
  double psi2 = 0.0;
  double dpsi = 0.0;
  double xx = 0.0;
  double sq = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double e = rows[i].friction - mu * rows[i].normal;
    const double z = e / scale;
    const double u = z / c;
    xx += rows[i].normal * rows[i].normal;
    if (std::abs(u) >= 1.0) continue;
    ++r.rows_used;
    sq += e * e;
    const double psi = z * (1.0 - u * u) * (1.0 - u * u);
    psi2 += psi * psi;
    dpsi += (1.0 - u * u) * (1.0 - 5.0 * u * u);
  }
  const double nd = static_cast<double>(n);
  if (dpsi > 0.0 && n > 1) r.mu_k_std = scale * std::sqrt(psi2 / (nd - 1.0)) / (dpsi / nd) / std::sqrt(xx);
  r.residual_rms_n = r.rows_used ? std::sqrt(sq / static_cast<double>(r.rows_used)) : 0.0;
  return r;
}

}  // namespace hrcscan::identification
