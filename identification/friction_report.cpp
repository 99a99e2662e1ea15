#include "identification/friction_report.hpp"

#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/config/parameters_file.hpp"
#include "core/io/csv_table.hpp"

namespace hrcscan::identification {

std::string friction_yaml(const FrictionResult& r) {
  Parameters p;
  p.friction.mu_k = r.mu_k;
  std::ostringstream o;
  o << parameters_yaml(p, false, true, false) << "friction_identification:\n"
    << "  method: " << r.method << "\n"
    << "  mu_k_std: " << format_double(r.mu_k_std) << "\n"
    << "  rows: " << r.rows << "\n"
    << "  sliding_rows: " << r.sliding_rows << "\n"
    << "  rows_used: " << r.rows_used << "\n"
    << "  residual_rms_n: " << format_double(r.residual_rms_n) << "\n";
  return o.str();
}

nlohmann::json friction_json(const FrictionResult& r) {
  Parameters p;
  p.friction.mu_k = r.mu_k;
  nlohmann::json j = parameters_json(p, false, true, false);
  j["friction_identification"] = {{"method", r.method},       {"mu_k_std", r.mu_k_std},
                                  {"rows", r.rows},           {"sliding_rows", r.sliding_rows},
                                  {"rows_used", r.rows_used}, {"residual_rms_n", r.residual_rms_n}};
  return j;
}

std::string friction_summary(const FrictionResult& r) {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "friction (%s): mu_k = %.4f ± %.4f from %zu of %zu sliding rows (%zu rows in all); "
                "residual RMS %.4f N\n",
                r.method.c_str(), r.mu_k, r.mu_k_std, r.rows_used, r.sliding_rows, r.rows, r.residual_rms_n);
  return buf;
}

}  // namespace hrcscan::identification
