#include "experiments/study/batch_spec.hpp"

#include <yaml-cpp/yaml.h>

#include <set>

#include "core/config/parameters_file.hpp"
#include "core/config/yaml_reader.hpp"
#include "core/io/input_error.hpp"
#include "sim/operator_profile.hpp"
#include "sim/phantom_file.hpp"

namespace hrcscan::experiments {
namespace {

std::vector<std::string> string_list(const YamlReader& doc, const std::string& key, bool required,
                                     std::vector<std::string> fallback = {}) {
  if (!doc.has(key)) {
    if (required) doc.fail(key, "missing (expected a list of names)");
    return fallback;
  }
  const YAML::Node n = doc.node()[key];
  if (!n.IsSequence() || n.size() == 0) doc.fail(key, "expected a non-empty list of names");
  std::vector<std::string> out;
  std::set<std::string> seen;
  for (const auto& item : n) {
    if (!item.IsScalar() || item.Scalar().empty()) doc.fail(key, "expected names");
    if (!seen.insert(item.Scalar()).second) doc.fail(key, "'" + item.Scalar() + "' is listed twice");
    out.push_back(item.Scalar());
  }
  return out;
}

bool valid_id_part(const std::string& s) {
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.')) return false;
  return !s.empty();
}

}  // namespace

BatchSpec load_batch_spec(const std::filesystem::path& path) {
  const YamlReader doc = YamlReader::load(path);
  doc.reject_unknown(
      {"name", "template", "duration_s", "phantoms", "operators", "modes", "gains", "seeds", "write_logs"});
  const auto base = path.parent_path();
  auto resolve = [&](const std::string& p) {
    const std::filesystem::path q(p);
    return q.is_absolute() ? q : base / q;
  };
  BatchSpec spec;
  spec.source = path;
  spec.name = doc.string_or("name", path.stem().string());
  spec.write_logs = doc.boolean_or("write_logs", false);

  const auto template_path = resolve(doc.string("template"));
  if (!std::filesystem::exists(template_path))
    doc.fail("template", "file '" + template_path.string() + "' does not exist");
  const Scenario tmpl = load_scenario(template_path);
  const double duration = doc.number_or("duration_s", tmpl.duration_s, kMinScenarioDuration, 3600.0);

  const auto phantoms = string_list(doc, "phantoms", true);
  const auto operators = string_list(doc, "operators", true);
  const auto modes = string_list(doc, "modes", false, {"hybrid"});
  for (const auto& m : modes)
    if (m != "hybrid" && m != "teleoperation") doc.fail("modes", "'" + m + "': expected hybrid or teleoperation");

  std::vector<sim::PhantomSpec> phantom_specs;
  for (const auto& p : phantoms) {
    if (!valid_id_part(p)) doc.fail("phantoms", "'" + p + "': use a shipped phantom name (letters, digits, _ - .)");
    try {
      phantom_specs.push_back(sim::load_shipped_phantom(p));
    } catch (const InputError& e) {
      doc.fail("phantoms", e.what());
    }
  }
  std::vector<sim::OperatorProfile> operator_profiles;
  for (const auto& o : operators) {
    if (!valid_id_part(o)) doc.fail("operators", "'" + o + "': use a shipped operator name");
    try {
      operator_profiles.push_back(sim::load_shipped_operator(o));
    } catch (const InputError& e) {
      doc.fail("operators", e.what());
    }
  }

  // Gain sets, in file order.
  std::vector<std::pair<std::string, ForceGains>> gain_sets;
  {
    if (!doc.has("gains") || !doc.node()["gains"].IsMap() || doc.node()["gains"].size() == 0)
      doc.fail("gains", "expected a mapping of named gain sets (a parameters file or inline gains)");
    for (const auto& kv : doc.node()["gains"]) {
      const std::string name = kv.first.as<std::string>();
      if (!valid_id_part(name)) doc.fail("gains." + name, "a gain set name may use letters, digits, _ - .");
      if (kv.second.IsScalar()) {
        const auto p = resolve(kv.second.Scalar());
        if (!std::filesystem::exists(p)) doc.fail("gains." + name, "file '" + p.string() + "' does not exist");
        gain_sets.emplace_back(name, load_parameters(p).gains);
      } else if (kv.second.IsMap()) {
        YAML::Node wrapped;
        wrapped["gains"] = kv.second;
        YAML::Emitter em;
        em << wrapped;
        gain_sets.emplace_back(name, parse_parameters(em.c_str(), path.string() + ": key gains." + name).gains);
      } else {
        doc.fail("gains." + name, "expected a parameters file path or a mapping kp, ki, kd, damping_ns_per_m");
      }
    }
  }

  // Seeds.
  std::vector<std::uint64_t> seeds;
  if (!doc.has("seeds")) doc.fail("seeds", "missing (a list, or {first: 1, count: N})");
  const YAML::Node sn = doc.node()["seeds"];
  if (sn.IsSequence()) {
    std::set<long> seen;
    for (std::size_t i = 0; i < sn.size(); ++i) {
      long v = -1;
      try {
        v = sn[i].as<long>();
      } catch (const YAML::Exception&) {
        doc.fail("seeds", "expected non-negative integers");
      }
      if (v < 0 || !seen.insert(v).second) doc.fail("seeds", "expected distinct non-negative integers");
      seeds.push_back(static_cast<std::uint64_t>(v));
    }
  } else if (sn.IsMap()) {
    const YamlReader s = doc.child("seeds");
    s.reject_unknown({"first", "count"});
    const long first = s.integer("first", 0, 2147483647L);
    const long count = s.integer("count", 1, 100000);
    for (long i = 0; i < count; ++i) seeds.push_back(static_cast<std::uint64_t>(first + i));
  } else {
    doc.fail("seeds", "expected a list, or {first: 1, count: N}");
  }
  if (seeds.empty()) doc.fail("seeds", "expected at least one seed");

  for (std::size_t p = 0; p < phantoms.size(); ++p)
    for (std::size_t o = 0; o < operators.size(); ++o)
      for (const auto& mode : modes)
        for (const auto& [gname, gains] : gain_sets)
          for (const auto seed : seeds) {
            BatchRun run;
            run.phantom = phantoms[p];
            run.operator_name = operators[o];
            run.mode = mode;
            run.gains_name = gname;
            run.seed = seed;
            run.id = run.phantom + "__" + run.operator_name + "__" + mode + "__" + gname + "__s" + std::to_string(seed);
            Scenario& s = run.scenario;
            s = tmpl;
            s.name = run.id;
            s.phantom = phantoms[p];
            s.world.phantom = phantom_specs[p];
            s.operator_name = operators[o];
            s.world.operator_profile = operator_profiles[o];
            s.world.mode = mode == "hybrid" ? sim::ScanMode::kHybrid : sim::ScanMode::kTeleoperation;
            s.controller.mode = mode == "hybrid" ? ControlMode::kHybrid : ControlMode::kTeleoperation;
            s.world.seed = seed;
            s.duration_s = duration;
            s.params.gains = gains;
            spec.runs.push_back(std::move(run));
          }
  return spec;
}

std::vector<const BatchRun*> shard_runs(const BatchSpec& spec, int k, int m) {
  std::vector<const BatchRun*> out;
  for (std::size_t i = static_cast<std::size_t>(k - 1); i < spec.runs.size(); i += static_cast<std::size_t>(m))
    out.push_back(&spec.runs[i]);
  return out;
}

}  // namespace hrcscan::experiments
