#include "experiments/live/live_log.hpp"

#include <cmath>

#include "core/io/csv_table.hpp"
#include "core/io/input_error.hpp"

namespace hrcscan::live {

std::vector<LiveSample> read_log_samples(const std::filesystem::path& log_csv) {
  const CsvTable table = CsvTable::read(log_csv);
  table.require({"t", "px", "py", "qw", "qx", "qy", "qz", "cmd_px", "cmd_py", "cmd_qw", "cmd_qx", "cmd_qy", "cmd_qz",
                 "fez", "fd", "safety", "button"});
  const auto col = [&](const char* name) { return table.index(name); };
  const std::size_t t = col("t"), px = col("px"), py = col("py"), qw = col("qw"), qx = col("qx"), qy = col("qy"),
                    qz = col("qz"), cpx = col("cmd_px"), cpy = col("cmd_py"), cqw = col("cmd_qw"), cqx = col("cmd_qx"),
                    cqy = col("cmd_qy"), cqz = col("cmd_qz"), fez = col("fez"), fd = col("fd"), safety = col("safety"),
                    button = col("button");
  const bool has_value = table.has("safety_value"), has_angle = table.has("normal_angle_deg"),
             has_contact = table.has("true_contact"), has_late = table.has("tick_late_s");
  std::vector<LiveSample> out;
  out.reserve(table.rows());
  for (std::size_t r = 0; r < table.rows(); ++r) {
    LiveSample s;
    s.index = r;
    s.t = table.number(r, t);
    s.f_ez = table.number(r, fez);
    s.f_d = table.number(r, fd);
    Pose tcp, cmd;
    tcp.p = Vec3(table.number(r, px), table.number(r, py), 0.0);
    tcp.q = Quat(table.number(r, qw), table.number(r, qx), table.number(r, qy), table.number(r, qz));
    cmd.p = Vec3(table.number(r, cpx), table.number(r, cpy), 0.0);
    cmd.q = Quat(table.number(r, cqw), table.number(r, cqx), table.number(r, cqy), table.number(r, cqz));
    s.x = tcp.p.x();
    s.y = tcp.p.y();
    s.cmd_x = cmd.p.x();
    s.cmd_y = cmd.p.y();
    if (has_angle) {
      s.angle_deg = table.number(r, "normal_angle_deg");
      s.angle_is_truth = true;
    } else {
      s.angle_deg = commanded_turn_rad(tcp, cmd) * 180.0 / 3.14159265358979323846;
    }
    if (has_contact) s.contact = table.number(r, "true_contact") >= 0.5 ? 1 : 0;
    const std::string& b = table.text(r, button);
    if (b != "0" && b != "1")
      throw InputError(table.name() + ":" + std::to_string(table.line(r)),
                       "column 'button': expected 0 or 1, got '" + b + "'");
    s.clutch = b == "1";
    s.safety = table.text(r, safety);
    SafetyReason reason;
    if (!parse_safety_reason(s.safety.c_str(), reason))
      throw InputError(table.name() + ":" + std::to_string(table.line(r)),
                       "column 'safety': unknown reason '" + s.safety + "'");
    s.safety_unit = safety_value_unit(reason);
    if (has_value) s.safety_value = table.number(r, "safety_value");
    if (has_late) s.lateness_s = table.number(r, "tick_late_s");
    out.push_back(std::move(s));
  }
  return out;
}

LiveCounters log_counters(const std::vector<LiveSample>& samples) {
  LiveCounters c;
  c.ticks = static_cast<long>(samples.size());
  LatenessWindow all(samples.empty() ? 1 : samples.size());
  bool any = false;
  for (const auto& s : samples)
    if (std::isfinite(s.lateness_s)) {
      all.push(s.lateness_s);
      any = true;
    }
  if (any) c.lateness_p99_s = all.p99();
  return c;
}

}  // namespace hrcscan::live
