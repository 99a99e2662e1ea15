#include "sim/phantom_file.hpp"

#include "core/config/yaml_reader.hpp"
#include "core/io/input_error.hpp"

namespace hrcscan::sim {
namespace {
constexpr double kDeg = 3.14159265358979323846 / 180.0;

Vec3 to_vec(const std::array<double, 3>& a) { return Vec3(a[0], a[1], a[2]); }

PhantomSpec read(const YamlReader& doc) {
  PhantomSpec s;
  doc.reject_unknown({"name", "pose", "skin", "contact", "uncertainty"});
  s.name = doc.string("name");

  const YamlReader pose = doc.child("pose");
  pose.reject_unknown({"position_m", "yaw_deg"});
  s.position_RB = to_vec(pose.vec3("position_m"));
  s.yaw_rad = pose.number_or("yaw_deg", 0.0, -360.0, 360.0) * kDeg;

  const YamlReader skin = doc.child("skin");
  skin.reject_unknown({"half_length_u_m", "half_length_v_m", "radius_u_m", "radius_v_m", "bumps", "ribs"});
  s.half_length_u_m = skin.number("half_length_u_m", 0.01, 2.0);
  s.half_length_v_m = skin.number("half_length_v_m", 0.01, 2.0);
  s.radius_u_m = skin.number_or("radius_u_m", 0.0, 0.0, 1e3);
  s.radius_v_m = skin.number_or("radius_v_m", 0.0, 0.0, 1e3);
  if ((s.radius_u_m > 0.0 && s.radius_u_m < 0.05) || (s.radius_v_m > 0.0 && s.radius_v_m < 0.05))
    skin.fail("radius_u_m", "curvature radii must be 0 (flat) or at least 0.05 m");
  if (skin.has("bumps")) {
    const YAML::Node list = skin.node()["bumps"];
    if (!list.IsSequence()) skin.fail("bumps", "expected a list of {u_m, v_m, amplitude_m, sigma_m}");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const YamlReader b(list[i], skin.file(), skin.path("bumps[" + std::to_string(i) + "]"));
      if (!list[i].IsMap()) skin.fail("bumps[" + std::to_string(i) + "]", "expected a mapping");
      b.reject_unknown({"u_m", "v_m", "amplitude_m", "sigma_m"});
      GaussianBump g;
      g.u_m = b.number("u_m", -2.0, 2.0);
      g.v_m = b.number("v_m", -2.0, 2.0);
      g.amplitude_m = b.number("amplitude_m", -0.05, 0.05);
      g.sigma_m = b.number("sigma_m", 0.005, 1.0);
      s.bumps.push_back(g);
    }
  }
  if (auto ribs = skin.optional_child("ribs")) {
    ribs->reject_unknown({"amplitude_m", "spacing_m", "width_m", "phase_m"});
    s.ribs.amplitude_m = ribs->number("amplitude_m", 0.0, 0.02);
    s.ribs.spacing_m = ribs->number("spacing_m", 0.005, 0.5);
    s.ribs.width_m = ribs->number("width_m", 0.002, 0.5);
    s.ribs.phase_m = ribs->number_or("phase_m", 0.0, -1.0, 1.0);
    if (s.ribs.width_m > s.ribs.spacing_m) ribs->fail("width_m", "must not exceed spacing_m");
  }

  const YamlReader contact = doc.child("contact");
  contact.reject_unknown({"contact_law", "stiffness_n_per_m", "elastic_modulus_pa", "stiffness_variation",
                          "stiffness_wavelength_m", "damping_ns_per_m", "friction_mu"});
  const std::string law = contact.string_or("contact_law", "linear");
  if (law == "linear") {
    s.contact_law = ContactLaw::kLinear;
    if (contact.has("elastic_modulus_pa")) contact.fail("elastic_modulus_pa", "only with contact_law: hertz");
    s.stiffness_n_per_m = contact.number("stiffness_n_per_m", 10.0, 1e6);
  } else if (law == "hertz") {
    s.contact_law = ContactLaw::kHertz;
    if (contact.has("stiffness_n_per_m"))
      contact.fail("stiffness_n_per_m",
                   "not with contact_law: hertz (its stiffness grows with depth: give elastic_modulus_pa)");
    s.elastic_modulus_pa = contact.number("elastic_modulus_pa", 100.0, 1e9);
  } else {
    contact.fail("contact_law", "expected linear or hertz, got '" + law + "'");
  }
  s.stiffness_variation = contact.number_or("stiffness_variation", 0.0, 0.0, 0.9);
  s.stiffness_wavelength_m = contact.number_or("stiffness_wavelength_m", 0.1, 0.01, 10.0);
  s.damping_ns_per_m = contact.number("damping_ns_per_m", 0.0, 1e5);
  s.friction_mu = contact.number("friction_mu", 0.0, 5.0);

  if (auto unc = doc.optional_child("uncertainty")) {
    unc->reject_unknown({"position_sigma_m", "tilt_sigma_deg", "yaw_sigma_deg"});
    s.position_sigma_m = to_vec(unc->vec3_or("position_sigma_m", {0, 0, 0}));
    if ((s.position_sigma_m.array() < 0.0).any() || (s.position_sigma_m.array() > 0.1).any())
      unc->fail("position_sigma_m", "each sigma must be in [0, 0.1] m");
    s.tilt_sigma_rad = unc->number_or("tilt_sigma_deg", 0.0, 0.0, 20.0) * kDeg;
    s.yaw_sigma_rad = unc->number_or("yaw_sigma_deg", 0.0, 0.0, 45.0) * kDeg;
  }
  return s;
}
}  // namespace

PhantomSpec load_phantom_spec(const std::filesystem::path& path) { return read(YamlReader::load(path)); }

PhantomSpec parse_phantom_spec(const std::string& text, const std::string& name) {
  return read(YamlReader::parse(text, name));
}

std::filesystem::path shipped_data_dir() { return std::filesystem::path(HRCSCAN_DATA_DIR); }

PhantomSpec load_shipped_phantom(const std::string& name) {
  const auto path = shipped_data_dir() / "phantoms" / (name + ".yaml");
  if (!std::filesystem::exists(path)) throw InputError(path.string(), "no such phantom '" + name + "'");
  return load_phantom_spec(path);
}

}  // namespace hrcscan::sim
