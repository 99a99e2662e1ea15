#include "core/config/robot_timing_file.hpp"

#include <cmath>
#include <sstream>

#include "core/io/csv_table.hpp"

namespace hrcscan {

RobotTiming read_robot_timing(const YamlReader& y, RobotTiming t) {
  y.reject_unknown({"lookahead_s", "monitor_period_s", "monitor_age_s", "ft_period_s", "jitter_s", "tt_clear_ends",
                    "tt_reinit_s", "tt_state_after_init", "tt_underflow_ends", "command_channel", "speed_delay_s",
                    "speed_acc_m_s2", "speed_arot_rad_s2", "speed_t_s"});
  t.lookahead_s = y.number_or("lookahead_s", t.lookahead_s, kMinLookaheadS, kMaxLookaheadS);
  t.monitor_period_s = y.number_or("monitor_period_s", t.monitor_period_s, 1e-4, 1.0);
  t.monitor_age_s = y.number_or("monitor_age_s", t.monitor_age_s, 0.0, 1.0);
  t.ft_period_s = y.number_or("ft_period_s", t.ft_period_s, 1e-4, 0.1);
  t.jitter_s = y.number_or("jitter_s", t.jitter_s, 0.0, 0.5);
  t.tt_clear_ends = y.boolean_or("tt_clear_ends", t.tt_clear_ends);
  t.tt_reinit_s = y.number_or("tt_reinit_s", t.tt_reinit_s, 0.0, 5.0);
  t.tt_state_after_init = static_cast<int>(y.integer_or("tt_state_after_init", t.tt_state_after_init, 0, 3));
  if (t.tt_state_after_init != 0 && t.tt_state_after_init != 3)
    y.fail("tt_state_after_init", "expected 0 or 3, got " + std::to_string(t.tt_state_after_init));
  t.tt_underflow_ends = y.boolean_or("tt_underflow_ends", t.tt_underflow_ends);
  t.command_channel =
      y.choice_or("command_channel", command_channel_name(t.command_channel), {"tt", "speed"}) == "speed"
          ? CommandChannel::kSpeed
          : CommandChannel::kTt;
  t.speed_delay_s = y.number_or("speed_delay_s", t.speed_delay_s, 0.0, 1.0);
  t.speed_acc_m_s2 = y.number_or("speed_acc_m_s2", t.speed_acc_m_s2, 1e-3, 100.0);
  t.speed_arot_rad_s2 = y.number_or("speed_arot_rad_s2", t.speed_arot_rad_s2, 1e-3, 1000.0);
  t.speed_t_s = y.number_or("speed_t_s", t.speed_t_s, 1e-3, 10.0);
  return t;
}

RobotTiming load_robot_timing(const std::filesystem::path& path) {
  const YamlReader doc = YamlReader::load(path);
  return read_robot_timing(doc.child("timing"));
}

RobotTiming read_deploy_timing(const YamlReader& doc, const std::filesystem::path& base_dir) {
  RobotTiming t;
  if (auto robot = doc.optional_child("robot")) {
    t.lookahead_s = robot->number_or("lookahead_s", t.lookahead_s, kMinLookaheadS, kMaxLookaheadS);
    // The channel deploy streams on, and its commands' t (robot.speed_t_s), under the timing's own.
    if (robot->choice_or("command_channel", "tt", {"tt", "speed"}) == "speed")
      t.command_channel = CommandChannel::kSpeed;
    t.speed_t_s = robot->number_or("speed_t_s", t.speed_t_s, 1e-3, 10.0);
    // The driver's speed-channel model (its delay, the commanded acc/arot: the arm reaches a
    // twist no faster), under the timing's own, which an identified timing may lower to the arm's.
    t.speed_delay_s = robot->number_or("speed_delay_s", t.speed_delay_s, 0.0, 1.0);
    t.speed_acc_m_s2 = robot->number_or("speed_acc_m_s2", t.speed_acc_m_s2, 1e-3, 100.0);
    t.speed_arot_rad_s2 = robot->number_or("speed_arot_rad_s2", t.speed_arot_rad_s2, 1e-3, 1000.0);
  }
  if (doc.has("timing_file")) {
    if (doc.has("timing")) doc.fail("timing_file", "give a timing section or a timing_file, not both");
    std::filesystem::path file(doc.string("timing_file"));
    if (file.is_relative()) file = base_dir / file;
    return read_robot_timing(YamlReader::load(file).child("timing"), t);
  }
  if (auto timing = doc.optional_child("timing")) t = read_robot_timing(*timing, t);
  return t;
}

RobotTiming load_deploy_timing(const std::filesystem::path& deploy_yaml) {
  return read_deploy_timing(YamlReader::load(deploy_yaml), deploy_yaml.parent_path());
}

std::string robot_timing_yaml(const RobotTiming& t) {
  std::ostringstream o;
  o << "timing:\n"
    << "  lookahead_s: " << format_double(t.lookahead_s) << "\n"
    << "  monitor_period_s: " << format_double(t.monitor_period_s) << "\n"
    << "  monitor_age_s: " << format_double(t.monitor_age_s) << "\n"
    << "  ft_period_s: " << format_double(t.ft_period_s) << "\n"
    << "  jitter_s: " << format_double(t.jitter_s) << "\n"
    << "  tt_clear_ends: " << (t.tt_clear_ends ? "true" : "false") << "\n"
    << "  tt_reinit_s: " << format_double(t.tt_reinit_s) << "\n"
    << "  tt_state_after_init: " << t.tt_state_after_init << "\n"
    << "  tt_underflow_ends: " << (t.tt_underflow_ends ? "true" : "false") << "\n"
    << "  command_channel: " << command_channel_name(t.command_channel) << "\n"
    << "  speed_delay_s: " << format_double(t.speed_delay_s) << "\n"
    << "  speed_acc_m_s2: " << format_double(t.speed_acc_m_s2) << "\n"
    << "  speed_arot_rad_s2: " << format_double(t.speed_arot_rad_s2) << "\n"
    << "  speed_t_s: " << format_double(t.speed_t_s) << "\n";
  return o.str();
}

}  // namespace hrcscan
