#include "core/config/yaml_reader.hpp"

#include <charconv>
#include <cmath>

#include "core/io/input_error.hpp"
#include "core/io/input_file.hpp"

namespace hrcscan {
namespace {
std::string range_text(double lo, double hi) {
  auto f = [](double v) {
    if (std::isinf(v)) return std::string(v < 0 ? "-inf" : "inf");
    std::string s = std::to_string(v);
    while (s.size() > 1 && s.back() == '0') s.pop_back();
    if (!s.empty() && s.back() == '.') s.pop_back();
    return s;
  };
  return "[" + f(lo) + ", " + f(hi) + "]";
}
std::string scalar_text(const YAML::Node& n) {
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a mapping";
  return "nothing";
}
}  // namespace

YamlReader YamlReader::load(const std::filesystem::path& path) {
  // Read here, not by YAML::LoadFile: a directory opened as a stream throws
  // std::ios_base::failure from inside yaml-cpp (found by fuzz_deploy_config).
  return parse(read_input_file(path, "YAML file"), path.string());
}

YamlReader YamlReader::parse(const std::string& text, const std::string& name) {
  try {
    return YamlReader(YAML::Load(text), name, "");
  } catch (const YAML::Exception& e) {
    throw InputError(name + ":" + std::to_string(e.mark.line + 1), "YAML syntax error: " + e.msg);
  }
}

YamlReader::YamlReader(YAML::Node node, std::string file, std::string key_path)
    : node_(std::move(node)), file_(std::move(file)), key_path_(std::move(key_path)) {
  if (key_path_.empty() && !node_.IsMap() && !node_.IsNull())
    throw InputError(file_, "expected a YAML mapping at the top level");
}

void YamlReader::fail(const std::string& key, const std::string& what) const {
  throw InputError(file_, "key " + path(key) + ": " + what);
}

bool YamlReader::has(const std::string& key) const { return node_.IsMap() && node_[key] && !node_[key].IsNull(); }

YamlReader YamlReader::child(const std::string& key) const {
  if (!has(key)) fail(key, "missing (expected a mapping)");
  YAML::Node n = node_[key];
  if (!n.IsMap()) fail(key, "expected a mapping, got " + scalar_text(n));
  return YamlReader(n, file_, path(key));
}

std::optional<YamlReader> YamlReader::optional_child(const std::string& key) const {
  if (!has(key)) return std::nullopt;
  return child(key);
}

double YamlReader::to_number(const YAML::Node& n, const std::string& key) const {
  if (!n.IsScalar()) fail(key, "expected a number, got " + scalar_text(n));
  const std::string& s = n.Scalar();
  double v = 0;
  const char* b = s.data();
  const char* e = s.data() + s.size();
  if (b != e && *b == '+') ++b;
  auto [ptr, ec] = std::from_chars(b, e, v);
  if (s.empty() || ec != std::errc() || ptr != e || !std::isfinite(v))
    fail(key, "expected a finite number, got '" + s + "'");
  return v;
}

double YamlReader::number(const std::string& key, double lo, double hi) const {
  if (!has(key)) fail(key, "missing (expected a number in " + range_text(lo, hi) + ")");
  const double v = to_number(node_[key], key);
  if (v < lo || v > hi) fail(key, "expected a number in " + range_text(lo, hi) + ", got " + node_[key].Scalar());
  return v;
}

double YamlReader::number_or(const std::string& key, double fallback, double lo, double hi) const {
  return has(key) ? number(key, lo, hi) : fallback;
}

long YamlReader::integer(const std::string& key, long lo, long hi) const {
  const double v = number(key, static_cast<double>(lo), static_cast<double>(hi));
  if (v != std::floor(v)) fail(key, "expected an integer, got " + node_[key].Scalar());
  return static_cast<long>(v);
}

long YamlReader::integer_or(const std::string& key, long fallback, long lo, long hi) const {
  return has(key) ? integer(key, lo, hi) : fallback;
}

bool YamlReader::boolean_or(const std::string& key, bool fallback) const {
  if (!has(key)) return fallback;
  const YAML::Node n = node_[key];
  if (n.IsScalar()) {
    const std::string& s = n.Scalar();
    if (s == "true" || s == "True" || s == "yes" || s == "on") return true;
    if (s == "false" || s == "False" || s == "no" || s == "off") return false;
  }
  fail(key, "expected true or false, got " + scalar_text(n));
}

std::string YamlReader::string(const std::string& key) const {
  if (!has(key)) fail(key, "missing (expected a string)");
  const YAML::Node n = node_[key];
  if (!n.IsScalar()) fail(key, "expected a string, got " + scalar_text(n));
  return n.Scalar();
}

std::string YamlReader::string_or(const std::string& key, const std::string& fallback) const {
  return has(key) ? string(key) : fallback;
}

std::string YamlReader::choice_or(const std::string& key, const std::string& fallback,
                                  std::initializer_list<const char*> choices) const {
  const std::string v = string_or(key, fallback);
  std::string list;
  for (const char* c : choices) {
    if (v == c) return v;
    list += (list.empty() ? "" : ", ") + std::string(c);
  }
  fail(key, "expected one of " + list + ", got '" + v + "'");
}

std::vector<double> YamlReader::numbers(const std::string& key, std::size_t min_size, std::size_t max_size) const {
  if (!has(key)) fail(key, "missing (expected a list of numbers)");
  const YAML::Node n = node_[key];
  if (!n.IsSequence()) fail(key, "expected a list of numbers, got " + scalar_text(n));
  if (n.size() < min_size || n.size() > max_size) {
    const std::string want =
        min_size == max_size ? std::to_string(min_size) : std::to_string(min_size) + " to " + std::to_string(max_size);
    fail(key, "expected " + want + " numbers, got " + std::to_string(n.size()));
  }
  std::vector<double> out;
  for (std::size_t i = 0; i < n.size(); ++i) out.push_back(to_number(n[i], key + "[" + std::to_string(i) + "]"));
  return out;
}

std::array<double, 3> YamlReader::vec3(const std::string& key) const {
  const auto v = numbers(key, 3, 3);
  return {v[0], v[1], v[2]};
}

std::array<double, 3> YamlReader::vec3_or(const std::string& key, std::array<double, 3> fallback) const {
  return has(key) ? vec3(key) : fallback;
}

std::array<std::array<double, 3>, 3> YamlReader::mat3_or(const std::string& key,
                                                         std::array<std::array<double, 3>, 3> fallback) const {
  if (!has(key)) return fallback;
  const YAML::Node n = node_[key];
  if (!n.IsSequence() || n.size() != 3) fail(key, "expected a 3x3 matrix as three rows of three numbers");
  std::array<std::array<double, 3>, 3> m{};
  for (std::size_t r = 0; r < 3; ++r) {
    if (!n[r].IsSequence() || n[r].size() != 3) fail(key, "expected a 3x3 matrix as three rows of three numbers");
    for (std::size_t c = 0; c < 3; ++c)
      m[r][c] = to_number(n[r][c], key + "[" + std::to_string(r) + "][" + std::to_string(c) + "]");
  }
  return m;
}

void YamlReader::reject_unknown(std::initializer_list<const char*> known) const {
  if (!node_.IsMap()) return;
  for (const auto& kv : node_) {
    // A key that is a list or a mapping (`[a]: 1`, `? {a: 1}`) is no key name; as<string>
    // would throw YAML::BadConversion past the CLI's InputError (found by fuzz_parameters).
    if (!kv.first.IsScalar() && !kv.first.IsNull()) fail("?", "expected a key name, got " + scalar_text(kv.first));
    const std::string k = kv.first.as<std::string>();
    bool ok = false;
    for (const char* name : known) ok = ok || k == name;
    if (!ok) {
      std::string list;
      for (const char* name : known) list += (list.empty() ? "" : ", ") + std::string(name);
      fail(k, "unknown key (expected one of: " + list + ")");
    }
  }
}

YAML::Node yaml_overlay(const YAML::Node& base, const YAML::Node& over) {
  if (!base.IsMap() || !over.IsMap()) return YAML::Clone(over);
  YAML::Node out = YAML::Clone(base);
  for (const auto& kv : over) {
    if (!kv.first.IsScalar() && !kv.first.IsNull()) {  // no key name: kept for reject_unknown to name
      out[YAML::Clone(kv.first)] = YAML::Clone(kv.second);
      continue;
    }
    const std::string key = kv.first.as<std::string>();
    out[key] = out[key] ? yaml_overlay(out[key], kv.second) : YAML::Clone(kv.second);
  }
  return out;
}

}  // namespace hrcscan
