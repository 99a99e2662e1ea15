#include "core/config/controller_config_file.hpp"

#include <cmath>

#include "core/config/yaml_reader.hpp"

namespace hrcscan {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

Vec3 to_vec(const std::array<double, 3>& a) { return Vec3(a[0], a[1], a[2]); }
std::array<double, 3> to_arr(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

Mat3 read_rotation(const YamlReader& r, const std::string& key, const Mat3& fallback) {
  std::array<std::array<double, 3>, 3> fb{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) fb[i][j] = fallback(i, j);
  const auto a = r.mat3_or(key, fb);
  Mat3 m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m(i, j) = a[i][j];
  if ((m.transpose() * m - Mat3::Identity()).norm() > 1e-6 || m.determinant() < 0)
    r.fail(key, "expected a rotation matrix (orthonormal, determinant +1)");
  return m;
}

FtFilterConfig read_ft_filter(const YamlReader& f, FtFilterConfig c) {
  f.reject_unknown({"type", "cutoff_hz", "window"});
  const std::string type = f.choice_or("type", "lowpass", {"none", "lowpass", "moving_mean"});
  c.type = type == "none"      ? FtFilterType::kNone
           : type == "lowpass" ? FtFilterType::kLowPass
                               : FtFilterType::kMovingMean;
  c.cutoff_hz = f.number_or("cutoff_hz", c.cutoff_hz, 1e-3, 1e4);
  c.window = static_cast<int>(f.integer_or("window", c.window, 1, 10000));
  return c;
}

}  // namespace

ControllerConfig read_controller_config(const YamlReader& doc) {
  ControllerConfig c;
  doc.reject_unknown({"mode", "period_s", "target_base", "teleoperation", "ft_filter", "force", "xy_admittance",
                      "friction_compensation", "orientation", "inertia_compensation", "safety"});
  c.mode = doc.choice_or("mode", "hybrid", {"hybrid", "teleoperation"}) == "hybrid" ? ControlMode::kHybrid
                                                                                    : ControlMode::kTeleoperation;
  c.period_s = doc.number_or("period_s", c.period_s, 1e-4, 1.0);
  c.target_base =
      doc.choice_or("target_base", "previous_target", {"previous_target", "current_pose"}) == "previous_target"
          ? TargetBase::kPreviousTarget
          : TargetBase::kCurrentPose;
  if (auto t = doc.optional_child("teleoperation")) {
    t->reject_unknown({"scale", "R_RE_TB", "R_RB_TB"});
    c.teleoperation.scale = to_vec(t->vec3_or("scale", to_arr(c.teleoperation.scale)));
    for (int i = 0; i < 3; ++i)
      if (!(c.teleoperation.scale[i] > 0)) t->fail("scale", "expected three positive scale factors");
    c.teleoperation.R_RE_TB = read_rotation(*t, "R_RE_TB", c.teleoperation.R_RE_TB);
    c.teleoperation.R_RB_TB = read_rotation(*t, "R_RB_TB", c.teleoperation.R_RB_TB);
  }
  if (auto f = doc.optional_child("ft_filter")) c.ft_filter = read_ft_filter(*f, c.ft_filter);
  if (auto f = doc.optional_child("force")) {
    f->reject_unknown({"desired_force_n", "integral_limit_ns", "max_approach_speed_m_s", "max_retract_speed_m_s",
                       "max_press_rate_n_per_s", "contact_on_n", "contact_off_n", "stiffness_estimation",
                       "compensate_latency_beyond_s", "reseed_filter_at_touch", "touch_force_limit_n",
                       "touch_stiffness_n_per_m", "touch_peak_n"});
    c.force.desired_force_n = f->number_or("desired_force_n", c.force.desired_force_n, -100.0, 100.0);
    c.force.integral_limit_ns = f->number_or("integral_limit_ns", c.force.integral_limit_ns, 0.0, 1e6);
    c.force.max_approach_speed_m_s = f->number_or("max_approach_speed_m_s", c.force.max_approach_speed_m_s, 0.0, 1.0);
    c.force.max_retract_speed_m_s = f->number_or("max_retract_speed_m_s", c.force.max_retract_speed_m_s, 0.0, 1.0);
    c.force.max_press_rate_n_per_s = f->number_or("max_press_rate_n_per_s", c.force.max_press_rate_n_per_s, 0.0, 1e5);
    c.force.contact_on_n = f->number_or("contact_on_n", c.force.contact_on_n, 0.0, 100.0);
    c.force.contact_off_n = f->number_or("contact_off_n", c.force.contact_off_n, 0.0, c.force.contact_on_n);
    c.force.reseed_filter_at_touch = f->boolean_or("reseed_filter_at_touch", c.force.reseed_filter_at_touch);
    c.force.touch_force_limit_n = f->number_or("touch_force_limit_n", c.force.touch_force_limit_n, 0.0, 1e3);
    if (c.force.touch_force_limit_n > 0.0 && c.force.touch_force_limit_n <= c.force.contact_on_n)
      f->fail("touch_force_limit_n", "must exceed contact_on_n (or be 0: off)");
    c.force.touch_stiffness_n_per_m =
        f->number_or("touch_stiffness_n_per_m", c.force.touch_stiffness_n_per_m, 0.0, 1e7);
    c.force.touch_peak_n = f->number_or("touch_peak_n", c.force.touch_peak_n, 0.0, 1e3);
    if ((c.force.touch_stiffness_n_per_m > 0.0) != (c.force.touch_peak_n > 0.0))
      f->fail(c.force.touch_peak_n > 0.0 ? "touch_peak_n" : "touch_stiffness_n_per_m",
              "the touch's bound takes both touch_stiffness_n_per_m and touch_peak_n (or neither)");
    if (c.force.touch_stiffness_n_per_m > 0.0 && !(c.force.touch_force_limit_n > 0.0))
      f->fail("touch_stiffness_n_per_m",
              "bounds the early touch of touch_force_limit_n, which is off (set it, or this 0)");
    if (c.force.touch_peak_n > 0.0 && c.force.touch_peak_n < c.force.touch_force_limit_n)
      f->fail("touch_peak_n", "must be at least touch_force_limit_n");
    c.force.compensate_latency_beyond_s =
        f->number_or("compensate_latency_beyond_s", c.force.compensate_latency_beyond_s, 0.0, 1.0);
    if (auto e = f->optional_child("stiffness_estimation")) {
      auto& k = c.force.stiffness_estimation;
      e->reject_unknown(
          {"forgetting", "fit_from_n", "touch_tick_from_n", "initial_n_per_m", "min_n_per_m", "max_n_per_m"});
      k.forgetting = e->number_or("forgetting", k.forgetting, 0.5, 1.0);
      k.fit_from_n = e->number_or("fit_from_n", k.fit_from_n, 0.0, c.force.contact_on_n);
      k.touch_tick_from_n = e->number_or("touch_tick_from_n", k.touch_tick_from_n, 0.0, 100.0);
      k.min_n_per_m = e->number_or("min_n_per_m", k.min_n_per_m, 1.0, 1e7);
      k.max_n_per_m = e->number_or("max_n_per_m", k.max_n_per_m, k.min_n_per_m, 1e7);
      k.initial_n_per_m = e->number_or("initial_n_per_m", k.initial_n_per_m, k.min_n_per_m, k.max_n_per_m);
    }
  }
  if (auto a = doc.optional_child("xy_admittance")) {
    a->reject_unknown({"mass_kg", "damping_ns_per_m", "stiffness_n_per_m", "max_offset_m"});
    c.xy_admittance.mass_kg = a->number_or("mass_kg", c.xy_admittance.mass_kg, 0.0, 1e4);
    c.xy_admittance.damping_ns_per_m = a->number_or("damping_ns_per_m", c.xy_admittance.damping_ns_per_m, 1e-3, 1e7);
    c.xy_admittance.stiffness_n_per_m = a->number_or("stiffness_n_per_m", c.xy_admittance.stiffness_n_per_m, 0.0, 1e7);
    c.xy_admittance.max_offset_m = a->number_or("max_offset_m", c.xy_admittance.max_offset_m, 0.0, 1.0);
  }
  if (auto f = doc.optional_child("friction_compensation")) {
    f->reject_unknown({"enabled", "static_speed_m_per_s"});
    c.friction.enabled = f->boolean_or("enabled", c.friction.enabled);
    c.friction.static_speed_m_per_s = f->number_or("static_speed_m_per_s", c.friction.static_speed_m_per_s, 0.0, 1.0);
  }
  if (auto o = doc.optional_child("orientation")) {
    o->reject_unknown({"enabled", "max_step_deg", "contact_on_n", "contact_off_n", "deadband_deg", "gain",
                       "reference_latency_s", "filter"});
    c.orientation.enabled = o->boolean_or("enabled", c.orientation.enabled);
    c.orientation.max_step_rad = o->number_or("max_step_deg", c.orientation.max_step_rad / kDeg, 0.0, 90.0) * kDeg;
    c.orientation.contact_on_n = o->number_or("contact_on_n", c.orientation.contact_on_n, 0.0, 1e3);
    c.orientation.contact_off_n = o->number_or("contact_off_n", c.orientation.contact_off_n, 0.0, 1e3);
    if (c.orientation.contact_off_n > c.orientation.contact_on_n)
      o->fail("contact_off_n", "must not exceed contact_on_n (hysteresis)");
    c.orientation.deadband_rad = o->number_or("deadband_deg", c.orientation.deadband_rad / kDeg, 0.0, 90.0) * kDeg;
    c.orientation.gain = o->number_or("gain", c.orientation.gain, 1e-3, 1.0);
    c.orientation.reference_latency_s =
        o->number_or("reference_latency_s", c.orientation.reference_latency_s, 0.0, 1.0);
    if (auto f = o->optional_child("filter")) {
      c.orientation.own_filter = true;
      c.orientation.filter = read_ft_filter(*f, c.orientation.filter);
    }
  }
  if (auto i = doc.optional_child("inertia_compensation")) {
    i->reject_unknown({"enabled", "delay_ticks", "tcp_in_SS_m", "gravity_m_s2"});
    c.inertia.enabled = i->boolean_or("enabled", c.inertia.enabled);
    c.inertia.delay_ticks = static_cast<int>(i->integer_or("delay_ticks", c.inertia.delay_ticks, 1, 5));
    c.inertia.tcp_in_SS_m = to_vec(i->vec3_or("tcp_in_SS_m", to_arr(c.inertia.tcp_in_SS_m)));
    c.inertia.gravity_m_s2 = i->number_or("gravity_m_s2", c.inertia.gravity_m_s2, 1.0, 20.0);
  }
  if (auto s = doc.optional_child("safety")) {
    s->reject_unknown({"max_force_n", "max_tilt_deg", "max_translation_per_tick_m", "max_rotation_per_tick_deg",
                       "workspace_min_m", "workspace_max_m", "max_input_age_s", "max_raw_force_n", "on_stop_in_contact",
                       "retract_speed_m_per_s", "retract_max_m", "retract_release_force_n", "retract_settle_s"});
    auto& y = c.safety;
    y.max_force_n = s->number_or("max_force_n", y.max_force_n, 0.0, 1e4);
    y.max_tilt_rad = s->number_or("max_tilt_deg", y.max_tilt_rad / kDeg, 0.0, 180.0) * kDeg;
    y.max_translation_per_tick_m = s->number_or("max_translation_per_tick_m", y.max_translation_per_tick_m, 0.0, 1.0);
    y.max_rotation_per_tick_rad =
        s->number_or("max_rotation_per_tick_deg", y.max_rotation_per_tick_rad / kDeg, 0.0, 180.0) * kDeg;
    y.workspace_min_RB = to_vec(s->vec3_or("workspace_min_m", to_arr(y.workspace_min_RB)));
    y.workspace_max_RB = to_vec(s->vec3_or("workspace_max_m", to_arr(y.workspace_max_RB)));
    for (int i = 0; i < 3; ++i)
      if (y.workspace_min_RB[i] >= y.workspace_max_RB[i])
        s->fail("workspace_max_m", "each component must exceed workspace_min_m's");
    y.max_input_age_s = s->number_or("max_input_age_s", y.max_input_age_s, 0.0, 60.0);
    y.max_raw_force_n = s->number_or("max_raw_force_n", y.max_raw_force_n, 0.0, 1e5);
    y.on_stop_in_contact = s->choice_or("on_stop_in_contact", "retract", {"retract", "hold"}) == "retract"
                               ? StopInContact::kRetract
                               : StopInContact::kHold;
    // Speed: a retract slower than 1 mm/s relieves nothing in time; faster than 0.25 m/s jerks
    // the arm away from a person. Distance: up to 50 mm, a real retract, not a new approach.
    y.retract_speed_m_per_s = s->number_or("retract_speed_m_per_s", y.retract_speed_m_per_s, 0.001, 0.25);
    y.retract_max_m = s->number_or("retract_max_m", y.retract_max_m, 0.0, 0.05);
    y.retract_release_force_n = s->number_or("retract_release_force_n", y.retract_release_force_n, 0.0, 1e3);
    if (y.retract_release_force_n >= y.max_force_n) s->fail("retract_release_force_n", "must be below max_force_n");
    y.retract_settle_s = s->number_or("retract_settle_s", y.retract_settle_s, 0.0, 10.0);
    if (y.retract_speed_m_per_s * c.period_s > y.max_translation_per_tick_m)
      s->fail("retract_speed_m_per_s",
              "one tick's retract (speed × period_s) must not exceed max_translation_per_tick_m");
  }
  return c;
}

ControllerConfig load_controller_config(const std::filesystem::path& path) {
  return read_controller_config(YamlReader::load(path));
}

ControllerConfig parse_controller_config(const std::string& text, const std::string& name) {
  return read_controller_config(YamlReader::parse(text, name));
}

}  // namespace hrcscan
