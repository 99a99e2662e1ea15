#include "core/config/parameters_file.hpp"

#include <nlohmann/json.hpp>
#include <sstream>

#include "core/config/yaml_reader.hpp"
#include "core/io/csv_table.hpp"

namespace hrcscan {
namespace {

Vec3 to_vec(const std::array<double, 3>& a) { return Vec3(a[0], a[1], a[2]); }

/// `validated.<key>: [min, max]`: finite, min <= max, within [lo, hi].
std::optional<ValidatedRange> read_range(const YamlReader& v, const std::string& key, double lo, double hi) {
  if (!v.has(key)) return std::nullopt;
  const std::vector<double> r = v.numbers(key, 2, 2);  // finite numbers, or it throws
  if (r[0] > r[1])
    v.fail(key, "expected [min, max] with min <= max, got [" + format_double(r[0]) + ", " + format_double(r[1]) + "]");
  if (r[0] < lo || r[1] > hi)
    v.fail(key, "expected a range within [" + format_double(lo) + ", " + format_double(hi) + "], got [" +
                    format_double(r[0]) + ", " + format_double(r[1]) + "]");
  return ValidatedRange{r[0], r[1]};
}

GainValidation read_validation(const YamlReader& g) {
  GainValidation out;
  if (!g.has("validated")) return out;
  const YamlReader v = g.child("validated");
  v.reject_unknown({"latency_s", "stiffness_n_per_m"});
  out.latency_s = read_range(v, "latency_s", 0.0, 10.0);
  out.stiffness_n_per_m = read_range(v, "stiffness_n_per_m", 0.0, 1e9);
  return out;
}

void merge(const YamlReader& doc, Parameters& p) {
  if (auto load = doc.optional_child("load")) {
    p.from_file.load = doc.file();
    p.load.gravity_n = load->number("gravity_n", 0.0, 1e4);
    p.load.com_SS = to_vec(load->vec3_or("com_m", {0, 0, 0}));
    p.load.force_bias_SS = to_vec(load->vec3_or("force_bias_n", {0, 0, 0}));
    p.load.torque_bias_SS = to_vec(load->vec3_or("torque_bias_nm", {0, 0, 0}));
    if (load->has("base_tilt_rad")) {
      const auto t = load->numbers("base_tilt_rad", 2, 2);
      p.load.base_tilt_rad = Eigen::Vector2d(t[0], t[1]);
    }
  }
  if (auto fr = doc.optional_child("friction")) {
    p.friction.mu_k = fr->number("mu_k", 0.0, 5.0);
    p.from_file.friction = doc.file();
  }
  if (auto g = doc.optional_child("gains")) {
    p.from_file.gains = doc.file();
    // What the gains were validated for belongs to this file's gains: a section without
    // `validated` leaves the merged gains validated for nothing.
    p.gains_validated = read_validation(*g);
    p.gains.kp = g->number_or("kp", p.gains.kp, -1e3, 1e3);
    p.gains.ki = g->number_or("ki", p.gains.ki, -1e3, 1e3);
    p.gains.kd = g->number_or("kd", p.gains.kd, -1e3, 1e3);
    p.gains.damping_ns_per_m = g->number_or("damping_ns_per_m", p.gains.damping_ns_per_m, 1e-6, 1e7);
    p.gains.reference_stiffness_n_per_m =
        g->number_or("reference_stiffness_n_per_m", 0.0, 0.0, 1e7);  // each gains section names its own schedule
    p.gains.reference_latency_s = g->number_or("reference_latency_s", 0.0, 0.0, 1.0);
  }
}

std::string range_yaml(const ValidatedRange& r) {
  return "[" + format_double(r.min) + ", " + format_double(r.max) + "]";
}

std::string validated_yaml(const GainValidation& v) {
  std::string s;
  if (v.latency_s) s += "latency_s: " + range_yaml(*v.latency_s);
  if (v.stiffness_n_per_m) s += (s.empty() ? "" : ", ") + std::string("stiffness_n_per_m: ") + range_yaml(*v.stiffness_n_per_m);
  return "{" + s + "}";
}

std::string seq(const Vec3& v) {
  return "[" + format_double(v.x()) + ", " + format_double(v.y()) + ", " + format_double(v.z()) + "]";
}

}  // namespace

Parameters parse_parameters(const std::string& text, const std::string& name) {
  Parameters p;
  merge(YamlReader::parse(text, name), p);
  return p;
}

Parameters load_parameters(const std::filesystem::path& path) {
  Parameters p;
  merge_parameters(path, p);
  return p;
}

void merge_parameters(const std::filesystem::path& path, Parameters& params) {
  merge(YamlReader::load(path), params);
}

std::string parameters_yaml(const Parameters& p, bool load, bool friction, bool gains) {
  std::ostringstream o;
  if (load) {
    o << "load:\n"
      << "  gravity_n: " << format_double(p.load.gravity_n) << "\n"
      << "  com_m: " << seq(p.load.com_SS) << "\n"
      << "  force_bias_n: " << seq(p.load.force_bias_SS) << "\n"
      << "  torque_bias_nm: " << seq(p.load.torque_bias_SS) << "\n";
    if (!p.load.base_tilt_rad.isZero())
      o << "  base_tilt_rad: [" << format_double(p.load.base_tilt_rad[0]) << ", "
        << format_double(p.load.base_tilt_rad[1]) << "]\n";
  }
  if (friction) o << "friction:\n  mu_k: " << format_double(p.friction.mu_k) << "\n";
  if (gains)
    o << "gains:\n"
      << "  kp: " << format_double(p.gains.kp) << "\n"
      << "  ki: " << format_double(p.gains.ki) << "\n"
      << "  kd: " << format_double(p.gains.kd) << "\n"
      << "  damping_ns_per_m: " << format_double(p.gains.damping_ns_per_m) << "\n";
  if (gains && p.gains.reference_stiffness_n_per_m > 0.0)
    o << "  reference_stiffness_n_per_m: " << format_double(p.gains.reference_stiffness_n_per_m) << "\n";
  if (gains && p.gains.reference_latency_s > 0.0)
    o << "  reference_latency_s: " << format_double(p.gains.reference_latency_s) << "\n";
  if (gains && (p.gains_validated.latency_s || p.gains_validated.stiffness_n_per_m))
    o << "  validated: " << validated_yaml(p.gains_validated) << "\n";
  return o.str();
}

nlohmann::json parameters_json(const Parameters& p, bool load, bool friction, bool gains) {
  nlohmann::json j = nlohmann::json::object();
  auto arr = [](const Vec3& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); };
  if (load) {
    j["load"] = {{"gravity_n", p.load.gravity_n},
                 {"com_m", arr(p.load.com_SS)},
                 {"force_bias_n", arr(p.load.force_bias_SS)},
                 {"torque_bias_nm", arr(p.load.torque_bias_SS)}};
    if (!p.load.base_tilt_rad.isZero())
      j["load"]["base_tilt_rad"] = {p.load.base_tilt_rad[0], p.load.base_tilt_rad[1]};
  }
  if (friction) j["friction"] = {{"mu_k", p.friction.mu_k}};
  if (gains) {
    j["gains"] = {{"kp", p.gains.kp},
                  {"ki", p.gains.ki},
                  {"kd", p.gains.kd},
                  {"damping_ns_per_m", p.gains.damping_ns_per_m}};
    if (p.gains.reference_stiffness_n_per_m > 0.0)
      j["gains"]["reference_stiffness_n_per_m"] = p.gains.reference_stiffness_n_per_m;
    if (p.gains.reference_latency_s > 0.0) j["gains"]["reference_latency_s"] = p.gains.reference_latency_s;
    const GainValidation& v = p.gains_validated;
    if (v.latency_s || v.stiffness_n_per_m) {
      nlohmann::json val = nlohmann::json::object();
      if (v.latency_s) val["latency_s"] = {v.latency_s->min, v.latency_s->max};
      if (v.stiffness_n_per_m) val["stiffness_n_per_m"] = {v.stiffness_n_per_m->min, v.stiffness_n_per_m->max};
      j["gains"]["validated"] = val;
    }
  }
  return j;
}

}  // namespace hrcscan
