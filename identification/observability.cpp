#include "identification/observability.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <sstream>
#include <vector>

#include "core/io/csv_table.hpp"

namespace hrcscan::identification {
namespace {

template <int N>
using Sym = Eigen::Matrix<double, N, N>;

Mat3 skew(const Vec3& v) {
  Mat3 m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

std::string vec_text(const Vec3& v) {
  std::ostringstream o;
  o.precision(3);
  o << std::fixed << "[" << (std::abs(v.x()) < 5e-4 ? 0.0 : v.x()) << ", " << (std::abs(v.y()) < 5e-4 ? 0.0 : v.y())
    << ", " << (std::abs(v.z()) < 5e-4 ? 0.0 : v.z()) << "]";
  return o.str();
}

/// Unit-scaled null directions of a normal matrix: columns of the returned
/// matrix, in the original parameter units, whose singular-value ratio is below `threshold`.
template <int N>
struct Weak {
  double min_ratio = 0.0;
  std::vector<Eigen::Matrix<double, N, 1>> directions;
};

template <int N>
Weak<N> weak_directions(const Sym<N>& normal, double threshold) {
  Eigen::Matrix<double, N, 1> d;
  for (int i = 0; i < N; ++i) d[i] = normal(i, i) > 0.0 ? 1.0 / std::sqrt(normal(i, i)) : 1.0;
  const Sym<N> scaled = d.asDiagonal() * normal * d.asDiagonal();
  Eigen::SelfAdjointEigenSolver<Sym<N>> eig(scaled);
  const auto& lambda = eig.eigenvalues();  // ascending
  const double top = std::max(lambda[N - 1], 1e-300);
  Weak<N> out;
  out.min_ratio = std::sqrt(std::max(lambda[0], 0.0) / top);
  for (int i = 0; i < N; ++i) {
    if (std::sqrt(std::max(lambda[i], 0.0) / top) >= threshold) break;
    Eigen::Matrix<double, N, 1> v = d.asDiagonal() * eig.eigenvectors().col(i);
    out.directions.push_back(v.normalized());
  }
  return out;
}

std::size_t count_distinct(const CalibrationSamples& samples, double angle, std::size_t enough) {
  std::vector<Quat> reps;
  const double cos_half = std::cos(0.5 * angle);
  for (const auto& s : samples.samples) {
    bool seen = false;
    for (const auto& r : reps)
      if (std::abs(r.dot(s.q_RB_SS)) >= cos_half) {
        seen = true;
        break;
      }
    if (!seen) {
      reps.push_back(s.q_RB_SS);
      if (reps.size() >= enough) break;
    }
  }
  return reps.size();
}

struct Normals {
  // Normal matrices of the geometric regressors (unit gravity, no bias: the
  // bias shifts every force alike and drops out of the rank of Eq. 7).
  Sym<6> com = Sym<6>::Zero();   // rows [−[u]× | I], unknowns (x, y, z, k1, k2, k3)
  Sym<4> grav = Sym<4>::Zero();  // rows [u | I], unknowns (G, Fx0, Fy0, Fz0)
  Sym<6> tilt = Sym<6>::Zero();  // rows [Rᵀ | I], unknowns (G·g_RB, F0)
};

Normals normals(const std::vector<Quat>& qs, bool tilt) {
  Normals n;
  for (const auto& q : qs) {
    const Mat3 Rt = q.toRotationMatrix().transpose();
    const Vec3 u = Rt * Vec3(0, 0, -1);
    Eigen::Matrix<double, 3, 6> a;
    a << -skew(u), Mat3::Identity();
    n.com.noalias() += a.transpose() * a;
    Eigen::Matrix<double, 3, 4> b;
    b << u, Mat3::Identity();
    n.grav.noalias() += b.transpose() * b;
    if (tilt) {
      Eigen::Matrix<double, 3, 6> c;
      c << Rt, Mat3::Identity();
      n.tilt.noalias() += c.transpose() * c;
    }
  }
  return n;
}

}  // namespace

ObservabilityReport orientation_conditioning(const std::vector<Quat>& orientations_RB_SS, bool tilt) {
  const Normals n = normals(orientations_RB_SS, tilt);
  ObservabilityReport r;
  r.com_ratio = weak_directions<6>(n.com, 0.0).min_ratio;
  r.gravity_ratio = weak_directions<4>(n.grav, 0.0).min_ratio;
  if (tilt) r.tilt_ratio = weak_directions<6>(n.tilt, 0.0).min_ratio;
  return r;
}

ObservabilityReport check_calibration_observability(const CalibrationSamples& samples,
                                                    const ObservabilityOptions& options) {
  ObservabilityReport report;
  report.distinct_orientations = count_distinct(samples, options.distinct_angle_rad, options.min_distinct_orientations);
  if (report.distinct_orientations < options.min_distinct_orientations)
    throw ObservabilityError(
        samples.name, "only " + std::to_string(report.distinct_orientations) + " distinct orientation(s) among " +
                          std::to_string(samples.samples.size()) + " rows; need at least " +
                          std::to_string(options.min_distinct_orientations) + " (orientations closer than " +
                          format_double(options.distinct_angle_rad) + " rad count as one)");

  std::vector<Quat> qs;
  qs.reserve(samples.samples.size());
  for (const auto& smp : samples.samples) qs.push_back(smp.q_RB_SS);
  const Normals n = normals(qs, options.tilt);
  const Sym<6>& n_com = n.com;
  const Sym<4>& n_grav = n.grav;
  const Sym<6>& n_tilt = n.tilt;

  std::vector<std::string> problems;
  const auto com = weak_directions<6>(n_com, options.min_singular_ratio);
  report.com_ratio = com.min_ratio;
  for (const auto& v : com.directions)
    problems.push_back("the centre of gravity along SS direction " + vec_text(v.head<3>().normalized()) +
                       " (and with it the torque bias)");
  const auto grav = weak_directions<4>(n_grav, options.min_singular_ratio);
  report.gravity_ratio = grav.min_ratio;
  for (const auto& v : grav.directions)
    problems.push_back("the weight G apart from the force bias along SS direction " +
                       vec_text(v.tail<3>().normalized()) + " (gravity is seen along one SS direction only)");
  if (options.tilt) {
    const auto tilt = weak_directions<6>(n_tilt, options.min_singular_ratio);
    report.tilt_ratio = tilt.min_ratio;
    for (const auto& v : tilt.directions)
      problems.push_back("the base tilt: the gravity component along RB direction " +
                         vec_text(v.head<3>().normalized()) +
                         " is not told apart from the force bias (the orientations all turn about that axis)");
  }
  if (!problems.empty()) {
    std::string what = "orientations leave unobservable: ";
    for (std::size_t i = 0; i < problems.size(); ++i) what += (i ? "; " : "") + problems[i];
    what += " (smallest singular-value ratio " +
            format_double(std::min({report.com_ratio, report.gravity_ratio, options.tilt ? report.tilt_ratio : 1.0})) +
            " < " + format_double(options.min_singular_ratio) +
            "); add orientations that tilt the tool about other axes";
    throw ObservabilityError(samples.name, what);
  }
  return report;
}

}  // namespace hrcscan::identification
