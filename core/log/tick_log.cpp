#include "core/log/tick_log.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>

#include "core/io/csv_table.hpp"
#include "core/io/input_error.hpp"

namespace hrcscan {
namespace {

// Shortest round-trip form, as format_double, without a temporary string.
void append_double(std::string& line, double v) {
  char buf[64];
  const auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, v);
  if (ec == std::errc())
    line.append(buf, ptr);
  else
    line += "nan";
}

// A separating comma, except at the start of a row (of `line`, or after the previous row's newline).
void cell(std::string& line, double v) {
  if (!line.empty() && line.back() != '\n') line += ',';
  append_double(line, v);
}

void join_header(std::string& line, const std::vector<std::string>& cols) {
  for (const auto& c : cols) {
    if (!line.empty()) line += ',';
    line += c;
  }
}

}  // namespace

const std::vector<std::string>& tick_log_input_columns() {
  static const std::vector<std::string> cols = {"t",  "px",  "py",  "pz",  "qw",  "qx",    "qy", "qz",
                                                "fx", "fy",  "fz",  "tx",  "ty",  "tz",    "hx", "hy",
                                                "hz", "hqw", "hqx", "hqy", "hqz", "button"};
  return cols;
}

const std::vector<std::string>& tick_log_output_columns() {
  static const std::vector<std::string> cols = {
      "cmd_px",       "cmd_py",      "cmd_pz",  "cmd_qw",    "cmd_qx", "cmd_qy", "cmd_qz", "fex",
      "fey",          "fez",         "mex",     "mey",       "mez",    "fd",     "kv",     "safety",
      "safety_value", "stop_action", "f_bound", "retract_m", "ke",     "brake"};
  return cols;
}

const std::vector<std::string>& tick_log_timing_columns() {
  static const std::vector<std::string> cols = {"tick_late_s", "tick_dur_s", "tick_skipped", "tick_unplayed"};
  return cols;
}

void append_timing_cells(std::string& line, const TickTiming& timing) {
  cell(line, timing.lateness_s);
  cell(line, timing.duration_s);
  line += ',';
  char buf[24];
  const auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, timing.skipped);
  line.append(buf, ec == std::errc() ? ptr : buf);
  line += timing.unplayed ? ",1" : ",0";
}

const std::vector<std::string>& tick_log_extreme_columns() {
  static const std::vector<std::string> cols = {"fx_min", "fy_min", "fz_min", "fx_max", "fy_max", "fz_max"};
  return cols;
}

std::string tick_log_header(const std::vector<std::string>& extra_columns, bool with_outputs) {
  std::string header;
  join_header(header, tick_log_input_columns());
  if (with_outputs) join_header(header, tick_log_output_columns());
  join_header(header, extra_columns);
  if (with_outputs) join_header(header, tick_log_timing_columns());
  join_header(header, tick_log_extreme_columns());
  return header;
}

void append_tick_row(std::string& line, const ControllerInput& in, const ControllerOutput& out,
                     const TickTiming& timing, const double* extra, std::size_t n_extra, bool with_outputs) {
  append_input_cells(line, in);
  if (with_outputs) append_output_cells(line, out);  // cell() puts the separating comma
  for (std::size_t i = 0; i < n_extra; ++i) {
    line += ',';
    append_double(line, extra[i]);
  }
  if (with_outputs) append_timing_cells(line, timing);
  for (int i = 0; i < 3; ++i) cell(line, in.ft_force_min_SS[i]);
  for (int i = 0; i < 3; ++i) cell(line, in.ft_force_max_SS[i]);
  line += '\n';
}

void append_input_cells(std::string& line, const ControllerInput& in) {
  cell(line, in.t);
  for (int i = 0; i < 3; ++i) cell(line, in.tcp_RB.p[i]);
  cell(line, in.tcp_RB.q.w());
  cell(line, in.tcp_RB.q.x());
  cell(line, in.tcp_RB.q.y());
  cell(line, in.tcp_RB.q.z());
  for (int i = 0; i < 3; ++i) cell(line, in.ft_SS.force[i]);
  for (int i = 0; i < 3; ++i) cell(line, in.ft_SS.torque[i]);
  for (int i = 0; i < 3; ++i) cell(line, in.haptic.p_TB[i]);
  cell(line, in.haptic.q_TB_TT.w());
  cell(line, in.haptic.q_TB_TT.x());
  cell(line, in.haptic.q_TB_TT.y());
  cell(line, in.haptic.q_TB_TT.z());
  line += in.haptic.button ? ",1" : ",0";
}

void append_output_cells(std::string& line, const ControllerOutput& out) {
  for (int i = 0; i < 3; ++i) cell(line, out.cmd_RB.p[i]);
  cell(line, out.cmd_RB.q.w());
  cell(line, out.cmd_RB.q.x());
  cell(line, out.cmd_RB.q.y());
  cell(line, out.cmd_RB.q.z());
  for (int i = 0; i < 3; ++i) cell(line, out.external_SS.force[i]);
  for (int i = 0; i < 3; ++i) cell(line, out.external_SS.torque[i]);
  cell(line, out.desired_force_n);
  cell(line, out.stiffness_kv);
  line += ',';
  line += safety_reason_name(out.safety);
  cell(line, out.safety_value);
  line += ',';
  line += stop_action_name(out.stop_action);
  cell(line, out.force_bound_n);
  cell(line, out.retract_m);
  cell(line, out.stiffness_estimate_n_per_m);
  line += out.brake ? ",1" : ",0";
}

TickLogWriter::TickLogWriter(std::ostream& out, std::vector<std::string> extra_columns, bool with_outputs)
    : out_(out), extra_(extra_columns.size(), 0.0), with_outputs_(with_outputs) {
  out_ << tick_log_header(extra_columns, with_outputs_) << '\n';
  line_.reserve(1024);
}

void TickLogWriter::write(const ControllerInput& in, const ControllerOutput& out) {
  line_.clear();
  append_tick_row(line_, in, out, timing_, extra_.data(), extra_.size(), with_outputs_);
  out_ << line_;
}

std::vector<ControllerInput> tick_log_inputs(const CsvTable& table) {
  table.require(tick_log_input_columns());
  std::vector<std::size_t> idx;
  for (const auto& c : tick_log_input_columns()) idx.push_back(table.index(c));
  const bool extremes = std::all_of(tick_log_extreme_columns().begin(), tick_log_extreme_columns().end(),
                                    [&](const std::string& c) { return table.has(c); });
  std::vector<std::size_t> ext;
  if (extremes)
    for (const auto& c : tick_log_extreme_columns()) ext.push_back(table.index(c));
  std::vector<ControllerInput> rows;
  rows.reserve(table.rows());
  for (std::size_t r = 0; r < table.rows(); ++r) {
    auto n = [&](int k) { return table.number(r, idx[static_cast<std::size_t>(k)]); };
    ControllerInput in;
    in.t = n(0);
    if (!std::isfinite(in.t))
      throw InputError(table.name() + ":" + std::to_string(table.line(r)), "column 't': expected a finite time");
    if (!rows.empty() && !(in.t > rows.back().t))
      throw InputError(table.name() + ":" + std::to_string(table.line(r)), "column 't': time must increase (got " +
                                                                               table.text(r, idx[0]) + " after " +
                                                                               format_double(rows.back().t) + ")");
    in.tcp_RB.p = Vec3(n(1), n(2), n(3));
    in.tcp_RB.q = Quat(n(4), n(5), n(6), n(7));
    in.ft_SS.force = Vec3(n(8), n(9), n(10));
    in.ft_SS.torque = Vec3(n(11), n(12), n(13));
    in.haptic.p_TB = Vec3(n(14), n(15), n(16));
    in.haptic.q_TB_TT = Quat(n(17), n(18), n(19), n(20));
    const double b = n(21);
    if (b != 0.0 && b != 1.0)
      throw InputError(table.name() + ":" + std::to_string(table.line(r)),
                       "column 'button': expected 0 or 1, got '" + table.text(r, idx[21]) + "'");
    in.haptic.button = b == 1.0;
    if (extremes) {
      for (int i = 0; i < 3; ++i) {
        in.ft_force_min_SS[i] = table.number(r, ext[static_cast<std::size_t>(i)]);
        in.ft_force_max_SS[i] = table.number(r, ext[static_cast<std::size_t>(3 + i)]);
      }
    }
    in.tcp_stamp = in.ft_stamp = in.haptic_stamp = in.t;
    rows.push_back(in);
  }
  return rows;
}

std::vector<ControllerInput> read_tick_log_inputs(const std::filesystem::path& path) {
  return tick_log_inputs(CsvTable::read(path));
}

std::vector<ControllerInput> parse_tick_log_inputs(std::string_view text, const std::string& name) {
  return tick_log_inputs(CsvTable::parse(text, name));
}

}  // namespace hrcscan
