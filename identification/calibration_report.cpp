#include "identification/calibration_report.hpp"

#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/config/parameters_file.hpp"
#include "core/io/csv_table.hpp"

namespace hrcscan::identification {
namespace {

std::string seq(const double* v, int n) {
  std::string s = "[";
  for (int i = 0; i < n; ++i) s += (i ? ", " : "") + format_double(v[i]);
  return s + "]";
}

nlohmann::json arr(const Vec3& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); }

}  // namespace

std::string calibration_yaml(const CalibrationResult& r) {
  Parameters p;
  p.load = r.load;
  std::ostringstream o;
  o << parameters_yaml(p, true, false, false);
  o << "calibration:\n"
    << "  method: " << r.method << "\n"
    << "  samples: " << r.samples << "\n"
    << "  inliers: " << r.inliers << "\n"
    << "  tilt_estimated: " << (r.tilt_estimated ? "true" : "false") << "\n"
    << "  residual_rms_force_n: " << format_double(r.rms_force_n) << "\n"
    << "  residual_rms_torque_nm: " << format_double(r.rms_torque_nm) << "\n"
    << "  inlier_rms_force_n: " << format_double(r.inlier_rms_force_n) << "\n"
    << "  inlier_rms_torque_nm: " << format_double(r.inlier_rms_torque_nm) << "\n"
    << "  noise_sigma_force_n: " << format_double(r.sigma_force_n) << "\n"
    << "  noise_sigma_torque_nm: " << format_double(r.sigma_torque_nm) << "\n"
    << "  iterations: " << r.iterations << "\n";
  if (r.has_std) {
    o << "  std:\n"
      << "    gravity_n: " << format_double(r.std.gravity_n) << "\n"
      << "    com_m: " << seq(r.std.com_SS.data(), 3) << "\n"
      << "    force_bias_n: " << seq(r.std.force_bias_SS.data(), 3) << "\n"
      << "    torque_bias_nm: " << seq(r.std.torque_bias_SS.data(), 3) << "\n";
    if (r.tilt_estimated) o << "    base_tilt_rad: " << seq(r.std.base_tilt_rad.data(), 2) << "\n";
  }
  return o.str();
}

nlohmann::json calibration_json(const CalibrationResult& r) {
  Parameters p;
  p.load = r.load;
  nlohmann::json j = parameters_json(p, true, false, false);
  nlohmann::json c = {{"method", r.method},
                      {"samples", r.samples},
                      {"inliers", r.inliers},
                      {"tilt_estimated", r.tilt_estimated},
                      {"residual_rms_force_n", r.rms_force_n},
                      {"residual_rms_torque_nm", r.rms_torque_nm},
                      {"inlier_rms_force_n", r.inlier_rms_force_n},
                      {"inlier_rms_torque_nm", r.inlier_rms_torque_nm},
                      {"noise_sigma_force_n", r.sigma_force_n},
                      {"noise_sigma_torque_nm", r.sigma_torque_nm},
                      {"iterations", r.iterations}};
  if (r.has_std) {
    c["std"] = {{"gravity_n", r.std.gravity_n},
                {"com_m", arr(r.std.com_SS)},
                {"force_bias_n", arr(r.std.force_bias_SS)},
                {"torque_bias_nm", arr(r.std.torque_bias_SS)}};
    if (r.tilt_estimated) c["std"]["base_tilt_rad"] = {r.std.base_tilt_rad[0], r.std.base_tilt_rad[1]};
  }
  j["calibration"] = c;
  return j;
}

std::string calibration_summary(const CalibrationResult& r) {
  char buf[1024];
  std::string s;
  auto line = [&](const char* fmt, auto... args) {
    std::snprintf(buf, sizeof buf, fmt, args...);
    s += buf;
  };
  const auto& L = r.load;
  const auto& D = r.std;
  line("calibration (%s): %zu rows, %zu inliers\n", r.method.c_str(), r.samples, r.inliers);
  if (r.has_std) {
    line("  G            %9.4f N     ± %.4f\n", L.gravity_n, D.gravity_n);
    line("  CoG          [%8.5f %8.5f %8.5f] m   ± [%.5f %.5f %.5f]\n", L.com_SS.x(), L.com_SS.y(), L.com_SS.z(),
         D.com_SS.x(), D.com_SS.y(), D.com_SS.z());
    line("  force bias   [%8.4f %8.4f %8.4f] N   ± [%.4f %.4f %.4f]\n", L.force_bias_SS.x(), L.force_bias_SS.y(),
         L.force_bias_SS.z(), D.force_bias_SS.x(), D.force_bias_SS.y(), D.force_bias_SS.z());
    line("  torque bias  [%8.5f %8.5f %8.5f] N·m ± [%.5f %.5f %.5f]\n", L.torque_bias_SS.x(), L.torque_bias_SS.y(),
         L.torque_bias_SS.z(), D.torque_bias_SS.x(), D.torque_bias_SS.y(), D.torque_bias_SS.z());
    if (r.tilt_estimated)
      line("  base tilt    [%9.6f %9.6f] rad ± [%.6f %.6f]\n", L.base_tilt_rad.x(), L.base_tilt_rad.y(),
           D.base_tilt_rad.x(), D.base_tilt_rad.y());
  } else {
    line("  G            %9.4f N\n", L.gravity_n);
    line("  CoG          [%8.5f %8.5f %8.5f] m\n", L.com_SS.x(), L.com_SS.y(), L.com_SS.z());
    line("  force bias   [%8.4f %8.4f %8.4f] N\n", L.force_bias_SS.x(), L.force_bias_SS.y(), L.force_bias_SS.z());
    line("  torque bias  [%8.5f %8.5f %8.5f] N·m\n", L.torque_bias_SS.x(), L.torque_bias_SS.y(), L.torque_bias_SS.z());
  }
  line("  residual RMS %.4f N, %.5f N·m over all rows; %.4f N, %.5f N·m over the inliers\n", r.rms_force_n,
       r.rms_torque_nm, r.inlier_rms_force_n, r.inlier_rms_torque_nm);
  line("  robust noise σ %.4f N, %.5f N·m\n", r.sigma_force_n, r.sigma_torque_nm);
  return s;
}

}  // namespace hrcscan::identification
