#include "core/config/parameters_file.hpp"

#include <nlohmann/json.hpp>
#include <sstream>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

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
  v.reject_unknown({"latency_s", "stiffness_n_per_m", "command_channel"});
  out.latency_s = read_range(v, "latency_s", 0.0, 10.0);
  out.stiffness_n_per_m = read_range(v, "stiffness_n_per_m", 0.0, 1e9);
  if (v.has("command_channel")) out.command_channel = v.choice_or("command_channel", "tt", {"tt", "speed"});
  return out;
}

/// kp, ki, kd, b of a gains mapping and its own schedules: with a `fallback`, its gains where
/// absent and no schedule unless named (the top-level gains section); without, a complete
/// set that names its reference latency (an entry of by_latency).
GainSet read_gain_set(const YamlReader& g, const GainSet* fallback) {
  const auto gain = [&](const char* key, double GainSet::*field, double lo, double hi) {
    return fallback ? g.number_or(key, fallback->*field, lo, hi) : g.number(key, lo, hi);
  };
  GainSet s;
  s.kp = gain("kp", &GainSet::kp, -1e3, 1e3);
  s.ki = gain("ki", &GainSet::ki, -1e3, 1e3);
  s.kd = gain("kd", &GainSet::kd, -1e3, 1e3);
  s.damping_ns_per_m = gain("damping_ns_per_m", &GainSet::damping_ns_per_m, 1e-6, 1e7);
  s.reference_stiffness_n_per_m = g.number_or("reference_stiffness_n_per_m", 0.0, 0.0, 1e7);
  s.reference_latency_s =
      fallback ? g.number_or("reference_latency_s", 0.0, 0.0, 1.0) : g.number("reference_latency_s", 0.0, 1.0);
  return s;
}

/// `gains.by_latency`: a list of complete gain sets, each for a reference latency above the
/// one before it (the first above the gains' own, which must name one).
void read_latency_sets(const YamlReader& g, ForceGains& gains) {
  const YAML::Node list = g.node()["by_latency"];
  const std::string key = g.path("by_latency");
  if (!list.IsSequence() || list.size() == 0)
    g.fail("by_latency", "expected a list of gain sets, each with reference_latency_s, kp, ki, kd, damping_ns_per_m");
  if (list.size() > static_cast<std::size_t>(ForceGains::kMaxLatencySets))
    g.fail("by_latency", "expected at most " + std::to_string(ForceGains::kMaxLatencySets) + " gain sets, got " +
                             std::to_string(list.size()));
  if (!(gains.reference_latency_s > 0.0))
    g.fail("reference_latency_s", "required (> 0) with by_latency: the latency the first gain set is for");
  double previous = gains.reference_latency_s;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YamlReader set(list[i], g.file(), key + "[" + std::to_string(i) + "]");
    if (!list[i].IsMap())
      g.fail("by_latency[" + std::to_string(i) + "]",
             "expected a mapping of reference_latency_s, kp, ki, kd, damping_ns_per_m");
    set.reject_unknown({"reference_latency_s", "kp", "ki", "kd", "damping_ns_per_m", "reference_stiffness_n_per_m"});
    const GainSet s = read_gain_set(set, nullptr);
    if (!(s.reference_latency_s > previous))
      set.fail("reference_latency_s", "expected more than " + format_double(previous) +
                                          " s (each set for a longer latency than the one before), got " +
                                          format_double(s.reference_latency_s));
    previous = s.reference_latency_s;
    gains.by_latency[i] = s;
    gains.by_latency_count = static_cast<int>(i) + 1;
  }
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
    static_cast<GainSet&>(p.gains) = read_gain_set(*g, &p.gains);
    p.gains.by_latency_count = 0;  // each gains section names its own schedule
    if (g->has("by_latency")) read_latency_sets(*g, p.gains);
  }
}

std::string range_yaml(const ValidatedRange& r) {
  return "[" + format_double(r.min) + ", " + format_double(r.max) + "]";
}

std::string validated_yaml(const GainValidation& v) {
  std::string s;
  if (v.latency_s) s += "latency_s: " + range_yaml(*v.latency_s);
  if (v.stiffness_n_per_m)
    s += (s.empty() ? "" : ", ") + std::string("stiffness_n_per_m: ") + range_yaml(*v.stiffness_n_per_m);
  if (!v.command_channel.empty()) s += (s.empty() ? "" : ", ") + std::string("command_channel: ") + v.command_channel;
  return "{" + s + "}";
}

/// A gain set's keys, each as indent + "key: value" + separator (the last without it when
/// `inline_map`); the schedules only when set.
std::string gain_set_yaml(const GainSet& g, const std::string& indent, const std::string& separator,
                          bool inline_map = false) {
  std::vector<std::pair<const char*, double>> keys;
  if (inline_map) keys.emplace_back("reference_latency_s", g.reference_latency_s);
  keys.insert(keys.end(), {{"kp", g.kp}, {"ki", g.ki}, {"kd", g.kd}, {"damping_ns_per_m", g.damping_ns_per_m}});
  if (g.reference_stiffness_n_per_m > 0.0)
    keys.emplace_back("reference_stiffness_n_per_m", g.reference_stiffness_n_per_m);
  if (!inline_map && g.reference_latency_s > 0.0) keys.emplace_back("reference_latency_s", g.reference_latency_s);
  std::string s;
  for (std::size_t i = 0; i < keys.size(); ++i)
    s += indent + keys[i].first + ": " + format_double(keys[i].second) +
         (inline_map && i + 1 == keys.size() ? "" : separator);
  return s;
}

nlohmann::json gain_set_json(const GainSet& g) {
  nlohmann::json j = {{"kp", g.kp}, {"ki", g.ki}, {"kd", g.kd}, {"damping_ns_per_m", g.damping_ns_per_m}};
  if (g.reference_stiffness_n_per_m > 0.0) j["reference_stiffness_n_per_m"] = g.reference_stiffness_n_per_m;
  if (g.reference_latency_s > 0.0) j["reference_latency_s"] = g.reference_latency_s;
  return j;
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

void merge_parameters(const std::filesystem::path& path, Parameters& params) { merge(YamlReader::load(path), params); }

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
  if (gains) {
    o << "gains:\n" << gain_set_yaml(p.gains, "  ", "\n");
    if (p.gains.by_latency_count > 0) {
      o << "  by_latency:\n";
      for (int i = 0; i < p.gains.by_latency_count; ++i)
        o << "    - {" << gain_set_yaml(p.gains.by_latency[static_cast<std::size_t>(i)], "", ", ", true) << "}\n";
    }
    if (p.gains_validated.latency_s || p.gains_validated.stiffness_n_per_m ||
        !p.gains_validated.command_channel.empty())
      o << "  validated: " << validated_yaml(p.gains_validated) << "\n";
  }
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
    if (!p.load.base_tilt_rad.isZero()) j["load"]["base_tilt_rad"] = {p.load.base_tilt_rad[0], p.load.base_tilt_rad[1]};
  }
  if (friction) j["friction"] = {{"mu_k", p.friction.mu_k}};
  if (gains) {
    j["gains"] = gain_set_json(p.gains);
    for (int i = 0; i < p.gains.by_latency_count; ++i)
      j["gains"]["by_latency"].push_back(gain_set_json(p.gains.by_latency[static_cast<std::size_t>(i)]));
    const GainValidation& v = p.gains_validated;
    if (v.latency_s || v.stiffness_n_per_m || !v.command_channel.empty()) {
      nlohmann::json val = nlohmann::json::object();
      if (v.latency_s) val["latency_s"] = {v.latency_s->min, v.latency_s->max};
      if (v.stiffness_n_per_m) val["stiffness_n_per_m"] = {v.stiffness_n_per_m->min, v.stiffness_n_per_m->max};
      if (!v.command_channel.empty()) val["command_channel"] = v.command_channel;
      j["gains"]["validated"] = val;
    }
  }
  return j;
}

}  // namespace hrcscan
