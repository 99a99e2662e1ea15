#include "core/deploy/deploy_config.hpp"

#include <cmath>

#include "core/config/controller_config_file.hpp"
#include "core/config/parameters_file.hpp"
#include "core/config/yaml_reader.hpp"
#include "core/drivers/haptic_key_file.hpp"
#include "core/drivers/posix_socket.hpp"
#include "core/io/input_error.hpp"

namespace hrcscan::deploy {

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

std::filesystem::path resolve(const std::filesystem::path& base, const std::string& p) {
  const std::filesystem::path path(p);
  return path.is_absolute() ? path : base / path;
}

std::string address(const YamlReader& r, const std::string& key, const std::string& fallback) {
  const std::string text = r.string_or(key, fallback);
  try {
    drivers::ipv4_endpoint(text, 0);
  } catch (const drivers::DriverError&) {
    r.fail(key,
           "expected a numeric IPv4 address (no host names: hrcscan binds and connects only to "
           "configured addresses), got '" +
               text + "'");
  }
  return text;
}

std::uint16_t port(const YamlReader& r, const std::string& key, long fallback) {
  return static_cast<std::uint16_t>(r.integer_or(key, fallback, 1, 65535));
}

void read_robot(const YamlReader& r, const std::filesystem::path& base, drivers::EliteRobotOptions& o) {
  r.reject_unknown({"address",
                    "command_port",
                    "monitor_port",
                    "connect_timeout_s",
                    "reply_timeout_s",
                    "servo_timeout_s",
                    "lookahead_s",
                    "smoothness",
                    "monitor_stale_s",
                    "state_poll_period_s",
                    "urdf",
                    "base_link",
                    "tip_link",
                    "tool_offset_m",
                    "tool_quat_wxyz",
                    "pose_source",
                    "tcp_check_m",
                    "tcp_check_deg",
                    "max_joint_speed_fraction",
                    "stream_reply_timeout_s",
                    "hold_reply_timeout_s",
                    "tt_response",
                    "max_tracking_error_deg",
                    "command_channel",
                    "speed_t_s",
                    "speed_acc_m_s2",
                    "speed_arot_rad_s2",
                    "speed_rotation_unit",
                    "speed_max_m_s",
                    "speed_max_rad_s",
                    "speed_delay_s",
                    "max_tracking_error_m",
                    "speed_track_window_s"});
  o.command_channel =
      r.choice_or("command_channel", "tt", {"tt", "speed"}) == "speed" ? CommandChannel::kSpeed : CommandChannel::kTt;
  o.speed_t_s = r.number_or("speed_t_s", o.speed_t_s, 0.004, 1.0);
  o.speed_acc_m_s2 = r.number_or("speed_acc_m_s2", o.speed_acc_m_s2, 0.01, 20.0);
  o.speed_arot_rad_s2 = r.number_or("speed_arot_rad_s2", o.speed_arot_rad_s2, 0.01, 100.0);
  o.speed_rotation_in_degrees = r.choice_or("speed_rotation_unit", "rad", {"rad", "deg"}) == "deg";
  o.speed_max_m_s = r.number_or("speed_max_m_s", o.speed_max_m_s, 0.001, 1.0);
  o.speed_max_rad_s = r.number_or("speed_max_rad_s", o.speed_max_rad_s, 0.001, 3.2);
  o.speed_delay_s = r.number_or("speed_delay_s", o.speed_delay_s, 0.0, 1.0);
  o.max_tracking_error_m = r.number_or("max_tracking_error_m", o.max_tracking_error_m, 1e-4, 0.05);
  o.speed_track_window_s = r.number_or("speed_track_window_s", o.speed_track_window_s, 0.02, 5.0);
  o.address = address(r, "address", o.address);
  o.command_port = port(r, "command_port", o.command_port);
  o.monitor_port = port(r, "monitor_port", o.monitor_port);
  o.connect_timeout_s = r.number_or("connect_timeout_s", o.connect_timeout_s, 0.01, 60.0);
  o.reply_timeout_s = r.number_or("reply_timeout_s", o.reply_timeout_s, 0.001, 10.0);
  o.stream_reply_timeout_s = r.number_or("stream_reply_timeout_s", o.stream_reply_timeout_s, 0.005, 1.0);
  o.hold_reply_timeout_s = r.number_or("hold_reply_timeout_s", o.hold_reply_timeout_s, 0.005, 1.0);
  o.tt_response = r.boolean_or("tt_response", o.tt_response);
  if (r.has("max_tracking_error_deg")) {
    // One number for every joint, or six (joint 1 first); degrees, > 0 and at most 45.
    const YAML::Node n = r.node()["max_tracking_error_deg"];
    const std::vector<double> deg = n.IsSequence()
                                        ? r.numbers("max_tracking_error_deg", 6, 6)
                                        : std::vector<double>(6, r.number("max_tracking_error_deg", 0.0, 45.0));
    for (std::size_t i = 0; i < 6; ++i) {
      if (!(deg[i] > 0.0 && deg[i] <= 45.0)) {
        r.fail("max_tracking_error_deg", "expected degrees in (0, 45] per joint, got " + std::to_string(deg[i]) +
                                             " for joint " + std::to_string(i + 1));
      }
      o.max_tracking_error_rad[static_cast<Eigen::Index>(i)] = deg[i] * kDeg;
    }
  }
  o.servo_timeout_s = r.number_or("servo_timeout_s", o.servo_timeout_s, 0.01, 60.0);
  o.lookahead_s = r.number_or("lookahead_s", o.lookahead_s, 0.01, 1.0);
  if (std::fabs(o.lookahead_s * 1000.0 - std::round(o.lookahead_s * 1000.0)) > 1e-6) {
    r.fail("lookahead_s", "expected a whole number of milliseconds (the controller takes ms)");
  }
  o.smoothness = r.number_or("smoothness", o.smoothness, 0.0, 1.0);
  o.monitor_stale_s = r.number_or("monitor_stale_s", o.monitor_stale_s, 0.009, 1.0);
  o.state_poll_period_s = r.number_or("state_poll_period_s", o.state_poll_period_s, 0.02, 10.0);
  o.urdf = resolve(base, r.string_or("urdf", "../robots/elite_ec66.urdf"));
  o.base_link = r.string_or("base_link", "");
  o.tip_link = r.string_or("tip_link", "");
  const auto t = r.vec3_or("tool_offset_m", {0, 0, 0});
  o.tool_in_tip.p = Vec3(t[0], t[1], t[2]);
  if (r.has("tool_quat_wxyz")) {
    const std::vector<double> q = r.numbers("tool_quat_wxyz", 4, 4);
    const Quat quat(q[0], q[1], q[2], q[3]);
    if (std::fabs(quat.norm() - 1.0) > 1e-6) r.fail("tool_quat_wxyz", "expected a unit quaternion qw,qx,qy,qz");
    o.tool_in_tip.q = quat.normalized();
  }
  o.pose_from_controller = r.choice_or("pose_source", "fk", {"fk", "controller"}) == "controller";
  o.tcp_check_m = r.number_or("tcp_check_m", o.tcp_check_m, 0.0, 1.0);
  o.tcp_check_rad = r.number_or("tcp_check_deg", o.tcp_check_rad / kDeg, 0.0, 180.0) * kDeg;
  o.max_joint_speed_fraction = r.number_or("max_joint_speed_fraction", o.max_joint_speed_fraction, 0.01, 1.0);
}

void read_ft(const YamlReader& r, drivers::NetFtOptions& o) {
  r.reject_unknown({"address", "port", "local_address", "counts_per_force", "counts_per_torque", "stale_s",
                    "bias_on_start", "start_timeout_s", "config_port", "config_timeout_s", "free_space_limit_n"});
  o.address = address(r, "address", o.address);
  o.port = port(r, "port", o.port);
  o.local_address = address(r, "local_address", o.local_address);
  o.counts_per_force = r.number_or("counts_per_force", o.counts_per_force, 1e-9, 1e12);
  o.counts_per_torque = r.number_or("counts_per_torque", o.counts_per_torque, 1e-9, 1e12);
  o.stale_s = r.number_or("stale_s", o.stale_s, 0.002, 1.0);
  o.bias_on_start = r.boolean_or("bias_on_start", o.bias_on_start);
  o.start_timeout_s = r.number_or("start_timeout_s", o.start_timeout_s, 0.01, 60.0);
  o.config_port = static_cast<std::uint16_t>(r.integer_or("config_port", o.config_port, 0, 65535));
  o.config_timeout_s = r.number_or("config_timeout_s", o.config_timeout_s, 0.01, 10.0);
}

void read_haptic(const YamlReader& r, const std::filesystem::path& base, drivers::HapticUdpOptions& o) {
  r.reject_unknown({"bind_address", "port", "sender_address", "stale_s", "start_timeout_s", "key_file"});
  o.bind_address = address(r, "bind_address", o.bind_address);
  o.port = port(r, "port", o.port);
  o.sender_address =
      r.has("sender_address") && !r.string("sender_address").empty() ? address(r, "sender_address", "") : std::string();
  if (o.sender_address == "0.0.0.0") {
    r.fail("sender_address",
           "0.0.0.0 is not a sender (it would not filter anything): name the master's IPv4 "
           "address, or leave the key out to accept any sender that signs with the key");
  }
  o.stale_s = r.number_or("stale_s", o.stale_s, 0.002, 10.0);
  o.start_timeout_s = r.number_or("start_timeout_s", o.start_timeout_s, 0.01, 600.0);
  if (r.has("key_file")) {
    const std::filesystem::path file = resolve(base, r.string("key_file"));
    try {
      o.key = drivers::load_haptic_key_file(file);
    } catch (const InputError& e) {
      r.fail("key_file", e.what());
    }
  } else if (!drivers::is_loopback_ipv4(o.bind_address)) {
    r.fail("key_file", "missing: bind_address " + o.bind_address +
                           " is not a loopback address, and unauthenticated haptic packets (version 1) are "
                           "accepted on loopback only; create a key with `hrcscan keygen --out KEY` and give "
                           "its path here and to the sender");
  }
}

void read_realtime(const YamlReader& r, DeployRealtime& o) {
  r.reject_unknown({"enabled", "priority", "cpu", "lock_memory", "best_effort", "max_consecutive_overruns",
                    "watchdog_periods", "log_ring_ticks"});
  o.enabled = r.boolean_or("enabled", o.enabled);
  o.priority = static_cast<int>(r.integer_or("priority", o.priority, 1, 98));
  o.cpu = static_cast<int>(r.integer_or("cpu", o.cpu, -1, 1023));
  o.lock_memory = r.boolean_or("lock_memory", o.lock_memory);
  o.best_effort = r.boolean_or("best_effort", o.best_effort);
  o.max_consecutive_overruns =
      static_cast<int>(r.integer_or("max_consecutive_overruns", o.max_consecutive_overruns, 1, 1000));
  o.watchdog_periods = static_cast<int>(r.integer_or("watchdog_periods", o.watchdog_periods, 2, 100));
  o.log_ring_ticks = r.integer_or("log_ring_ticks", o.log_ring_ticks, 16, 1048576);
}

ControllerConfig read_controller(const YamlReader& doc, const std::filesystem::path& base) {
  const std::string default_file = "../config/controller.yaml";
  if (!doc.has("controller")) return load_controller_config(resolve(base, default_file));
  const YAML::Node node = doc.node()["controller"];
  if (node.IsScalar()) return load_controller_config(resolve(base, node.Scalar()));
  if (!node.IsMap()) doc.fail("controller", "expected a path, or a mapping of controller.yaml keys (with `file`)");
  // A mapping: keys laid over `file` (default: the shipped controller.yaml), as in scenario files.
  YAML::Node keys = YAML::Clone(node);
  std::filesystem::path file = resolve(base, default_file);
  if (node["file"]) {
    if (!node["file"].IsScalar()) doc.fail("controller.file", "expected a path");
    file = resolve(base, node["file"].Scalar());
    keys.remove("file");
  }
  const YamlReader file_doc = YamlReader::load(file);
  return read_controller_config(YamlReader(yaml_overlay(file_doc.node(), keys), doc.file(), "controller"));
}

DeployConfig read(const YamlReader& doc, const std::filesystem::path& base, const std::vector<std::string>& extra) {
  // `timing` / `timing_file`: the robot's timing, read by load_deploy_timing (core/config/robot_timing_file.hpp).
  doc.reject_unknown({"period_s", "duration_s", "log", "controller", "params", "robot", "ft", "haptic", "timing",
                      "timing_file", "realtime"});
  DeployConfig c;
  c.period_s = doc.number_or("period_s", c.period_s, 0.002, 0.1);
  if (std::fabs(c.period_s * 1000.0 - std::round(c.period_s * 1000.0)) > 1e-6) {
    doc.fail("period_s", "expected a whole number of milliseconds (the TT sample time is in ms)");
  }
  c.duration_s = doc.number_or("duration_s", c.duration_s, 0.0, 1e7);
  c.log_path = doc.string_or("log", c.log_path.string());

  c.controller = read_controller(doc, base);
  if (std::fabs(c.controller.period_s - c.period_s) > 1e-9) {
    doc.fail("period_s", "is " + std::to_string(c.period_s) + " s but the controller's period_s is " +
                             std::to_string(c.controller.period_s) + " s: they must agree");
  }
  if (doc.has("params")) {
    const YAML::Node list = doc.node()["params"];
    if (list.IsScalar()) {
      merge_parameters(resolve(base, list.as<std::string>()), c.params);
    } else if (list.IsSequence()) {
      for (const auto& item : list) {
        if (!item.IsScalar()) doc.fail("params", "expected a list of file paths");
        merge_parameters(resolve(base, item.as<std::string>()), c.params);
      }
    } else if (!list.IsNull()) {
      doc.fail("params", "expected a file path or a list of them");
    }
  }
  for (const auto& p : extra) merge_parameters(p, c.params);

  if (auto r = doc.optional_child("robot")) {
    read_robot(*r, base, c.robot);
    // A twist must outlive the tick that replaces it, or the arm stops between ticks.
    if (c.robot.command_channel == CommandChannel::kSpeed && c.robot.speed_t_s < c.period_s)
      r->fail("speed_t_s", "expected at least the control period (" + std::to_string(c.period_s) +
                               " s): each moveBySpeedl must hold until the next tick's replaces it");
  } else {
    c.robot.urdf = resolve(base, "../robots/elite_ec66.urdf");
  }
  if (auto f = doc.optional_child("ft")) {
    read_ft(*f, c.ft);
    c.free_space_limit_n = f->number_or("free_space_limit_n", c.free_space_limit_n, 0.01, 100.0);
  }
  if (auto h = doc.optional_child("haptic")) read_haptic(*h, base, c.haptic);
  if (auto rt = doc.optional_child("realtime")) read_realtime(*rt, c.realtime);
  // Where the speed channel's delay was given (apply_deploy_preflight aligns the driver's with
  // the timing's): read here without loading a timing file, which identify-latency may be about
  // to write.
  c.speed_delay_in_robot = doc.has("robot") && doc.child("robot").has("speed_delay_s");
  c.speed_delay_given = c.speed_delay_in_robot || doc.has("timing_file") ||
                        (doc.has("timing") && doc.child("timing").has("speed_delay_s"));
  c.robot.period_s = c.period_s;
  // The speed channel's twist is taken from what the controller builds its target on.
  c.robot.speed_from_measured = c.controller.target_base == TargetBase::kCurrentPose;
  return c;
}

}  // namespace

void DeployRealtime::validate(const std::string& where) const {
  const auto in = [&where](const char* key, long value, long lo, long hi) {
    if (value < lo || value > hi)
      throw InputError(where, std::string("realtime.") + key + ": expected " + std::to_string(lo) + "-" +
                                  std::to_string(hi) + ", got " + std::to_string(value));
  };
  in("priority", priority, 1, 98);
  in("cpu", cpu, -1, 1023);
  in("max_consecutive_overruns", max_consecutive_overruns, 1, 1000);
  in("watchdog_periods", watchdog_periods, 2, 100);
  in("log_ring_ticks", log_ring_ticks, 16, 1048576);
}

SessionOptions session_options(const DeployConfig& config) {
  SessionOptions options;
  options.period_s = config.period_s;
  options.duration_s = config.duration_s;
  options.end_on_stop = true;
  options.max_consecutive_overruns = config.realtime.max_consecutive_overruns;
  options.watchdog_periods = config.realtime.watchdog_periods;
  return options;
}

void validate(const DeployConfig& config, const std::string& where) {
  session_options(config).validate(where);
  config.robot.validate(where);
  config.ft.validate(where);
  config.haptic.validate(where);
  config.realtime.validate(where);
}

DeployConfig load_deploy_config(const std::filesystem::path& path, const std::vector<std::string>& extra_params) {
  const YamlReader doc = YamlReader::load(path);
  DeployConfig config =
      read(doc, path.parent_path().empty() ? std::filesystem::path(".") : path.parent_path(), extra_params);
  validate(config, path.string());
  return config;
}

DeployConfig parse_deploy_config(const std::string& text, const std::string& name,
                                 const std::filesystem::path& base_dir, const std::vector<std::string>& extra_params) {
  DeployConfig config = read(YamlReader::parse(text, name), base_dir, extra_params);
  validate(config, name);
  return config;
}

}  // namespace hrcscan::deploy
