#include "experiments/live/live_sample.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace hrcscan::live {
namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

void append_number(std::string& out, const char* key, double v) {
  char buf[64];
  const int n = std::isfinite(v) ? std::snprintf(buf, sizeof buf, "\"%s\":%.9g", key, v)
                                 : std::snprintf(buf, sizeof buf, "\"%s\":null", key);
  out.append(buf, static_cast<std::size_t>(n));
}

void append_string(std::string& out, const char* key, const std::string& v) {
  out += '"';
  out += key;
  out += "\":\"";
  for (char c : v) {  // reason names and units are plain ASCII; escape anyway
    if (c == '"' || c == '\\') out += '\\';
    if (static_cast<unsigned char>(c) >= 0x20) out += c;
  }
  out += '"';
}

}  // namespace

double commanded_turn_rad(const Pose& tcp_RB, const Pose& cmd_RB) {
  const Vec3 z = tcp_RB.q.normalized() * Vec3::UnitZ();
  const Vec3 z_cmd = cmd_RB.q.normalized() * Vec3::UnitZ();
  if (!z.allFinite() || !z_cmd.allFinite()) return std::numeric_limits<double>::quiet_NaN();
  return std::atan2(z.cross(z_cmd).norm(), std::clamp(z.dot(z_cmd), -1.0, 1.0));
}

LiveSample sample_from_record(const TickRecord& r) {
  LiveSample s;
  s.index = r.index;
  s.t = r.in.t;
  s.f_ez = r.out.external_SS.force.z();
  s.f_d = r.out.desired_force_n;
  s.angle_is_truth = std::isfinite(r.normal_angle_rad);
  s.angle_deg = (s.angle_is_truth ? r.normal_angle_rad : commanded_turn_rad(r.in.tcp_RB, r.out.cmd_RB)) * kRadToDeg;
  s.contact = r.out.in_contact ? 1 : 0;
  s.clutch = r.in.haptic.button;
  s.x = r.in.tcp_RB.p.x();
  s.y = r.in.tcp_RB.p.y();
  s.cmd_x = r.out.cmd_RB.p.x();
  s.cmd_y = r.out.cmd_RB.p.y();
  s.safety = safety_reason_name(r.out.safety);
  s.safety_value = r.out.safety_value;
  s.safety_unit = safety_value_unit(r.out.safety);
  s.lateness_s = r.timing.lateness_s;
  return s;
}

void append_sample_json(const LiveSample& s, std::string& out) {
  char buf[48];
  out.append(buf, static_cast<std::size_t>(
                      std::snprintf(buf, sizeof buf, "{\"i\":%llu,", static_cast<unsigned long long>(s.index))));
  append_number(out, "t", s.t);
  out += ',';
  append_number(out, "f_ez", s.f_ez);
  out += ',';
  append_number(out, "f_d", s.f_d);
  out += ',';
  append_number(out, "angle_deg", s.angle_deg);
  out += s.angle_is_truth ? ",\"angle_src\":\"truth\"," : ",\"angle_src\":\"commanded\",";
  out += s.contact < 0 ? "\"contact\":null," : (s.contact ? "\"contact\":1," : "\"contact\":0,");
  out += s.clutch ? "\"clutch\":1," : "\"clutch\":0,";
  append_number(out, "x", s.x);
  out += ',';
  append_number(out, "y", s.y);
  out += ',';
  append_number(out, "cmd_x", s.cmd_x);
  out += ',';
  append_number(out, "cmd_y", s.cmd_y);
  out += ',';
  append_string(out, "safety", s.safety);
  out += ',';
  append_number(out, "safety_value", s.safety_value);
  out += ',';
  append_string(out, "safety_unit", s.safety_unit);
  out += ',';
  append_number(out, "late_s", s.lateness_s);
  out += '}';
}

}  // namespace hrcscan::live
