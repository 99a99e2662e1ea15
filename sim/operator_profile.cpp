#include "sim/operator_profile.hpp"

#include "core/config/yaml_reader.hpp"
#include "core/io/input_error.hpp"
#include "sim/phantom_file.hpp"

namespace hrcscan::sim {
namespace {
constexpr double kDeg = 3.14159265358979323846 / 180.0;

OperatorProfile read(const YamlReader& doc) {
  OperatorProfile p;
  doc.reject_unknown({"name", "strokes", "tremor", "reaction", "sight"});
  p.name = doc.string("name");
  const YamlReader s = doc.child("strokes");
  s.reject_unknown({"amplitude_m", "period_s", "speed_variation", "progress_speed_m_s", "progress_span_m", "travel_m"});
  p.stroke_amplitude_m = s.number("amplitude_m", 0.0, 0.08);
  p.stroke_period_s = s.number("period_s", 0.5, 60.0);
  p.speed_variation = s.number_or("speed_variation", p.speed_variation, 0.0, 0.6);
  p.progress_speed_m_s = s.number_or("progress_speed_m_s", p.progress_speed_m_s, 0.0, 0.02);
  p.progress_span_m = s.number_or("progress_span_m", p.progress_span_m, 0.002, 0.08);
  p.travel_m = s.number_or("travel_m", p.travel_m, 0.002, 0.2);
  const YamlReader t = doc.child("tremor");
  t.reject_unknown({"rms_m", "frequency_hz"});
  p.tremor_rms_m = t.number("rms_m", 0.0, 0.001);
  p.tremor_frequency_hz = t.number("frequency_hz", 8.0, 12.0);
  const YamlReader r = doc.child("reaction");
  r.reject_unknown({"reaction_time_s", "recentre_time_s"});
  p.reaction_time_s = r.number("reaction_time_s", 0.0, 1.0);
  p.recentre_time_s = r.number_or("recentre_time_s", p.recentre_time_s, 0.05, 5.0);
  if (auto v = doc.optional_child("sight")) {
    v->reject_unknown({"height_noise_m", "angle_noise_deg", "height_gain_per_s", "tilt_gain_per_s",
                       "target_indentation_m", "max_speed_m_s"});
    p.sight_height_noise_m = v->number_or("height_noise_m", p.sight_height_noise_m, 0.0, 0.02);
    p.sight_angle_noise_rad = v->number_or("angle_noise_deg", p.sight_angle_noise_rad / kDeg, 0.0, 30.0) * kDeg;
    p.height_gain_per_s = v->number_or("height_gain_per_s", p.height_gain_per_s, 0.0, 20.0);
    p.tilt_gain_per_s = v->number_or("tilt_gain_per_s", p.tilt_gain_per_s, 0.0, 20.0);
    p.target_indentation_m = v->number_or("target_indentation_m", p.target_indentation_m, 0.0, 0.05);
    p.max_speed_m_s = v->number_or("max_speed_m_s", p.max_speed_m_s, 0.001, 0.5);
  }
  return p;
}
}  // namespace

OperatorProfile load_operator_profile(const std::filesystem::path& path) { return read(YamlReader::load(path)); }

OperatorProfile parse_operator_profile(const std::string& text, const std::string& name) {
  return read(YamlReader::parse(text, name));
}

OperatorProfile load_shipped_operator(const std::string& name) {
  const auto path = shipped_data_dir() / "operators" / (name + ".yaml");
  if (!std::filesystem::exists(path)) throw InputError(path.string(), "no such operator profile '" + name + "'");
  return load_operator_profile(path);
}

}  // namespace hrcscan::sim
