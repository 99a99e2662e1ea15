#pragma once
// The tick log of DESIGN.md: one row per control tick, the controller's inputs
// then its outputs, written by sim and deploy and read by `hrcscan replay`.
// Numbers are written in shortest round-trip form, so a log read back gives the
// same doubles bit for bit.

#include <filesystem>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "core/control/controller_io.hpp"
#include "core/robot/session.hpp"

namespace hrcscan {

class CsvTable;  // core/io/csv_table.hpp

/// Input columns: t,px,py,pz,qw,qx,qy,qz,fx,fy,fz,tx,ty,tz,hx,hy,hz,hqw,hqx,hqy,hqz,button
const std::vector<std::string>& tick_log_input_columns();
/// Output columns: cmd_px,...,cmd_qz,fex,fey,fez,mex,mey,mez,fd,kv,safety (DESIGN.md), then
/// safety_value (the stop's figure, NaN without), stop_action (none|retract|hold), f_bound
/// (the tick's raw compensated force bound, N) and retract_m (m): extra columns, which
/// readers of the DESIGN.md contract ignore.
const std::vector<std::string>& tick_log_output_columns();
/// Timing columns, in a row with outputs after any extra columns (then the extremes, below):
/// tick_late_s (the tick's start after its deadline, s), tick_dur_s (its duration, s),
/// tick_skipped (deadlines skipped just before it after an overrun), tick_unplayed (1: the robot
/// took no target, the controller continued from the measured pose). Measured on a
/// wall clock (deploy); 0 on a simulated clock, so a simulated log stays bit-identical.
const std::vector<std::string>& tick_log_timing_columns();

/// The tick's raw force extremes, last in every row: fx_min,fy_min,fz_min,fx_max,fy_max,fz_max
/// (N, SS; ControllerInput::ft_force_min/max_SS, NaN where the sensor reports none). The
/// controller's raw force limit and its touch read them, so replay needs them to give the
/// same outputs; a log without them replays as if none were reported.
const std::vector<std::string>& tick_log_extreme_columns();

/// The header row (no newline): inputs, outputs, `extra_columns`, timing (the last two with
/// outputs only), then the extremes.
std::string tick_log_header(const std::vector<std::string>& extra_columns, bool with_outputs = true);
/// Appends one row in the header's order, with its newline (no allocation once `line` has capacity).
void append_tick_row(std::string& line, const ControllerInput& in, const ControllerOutput& out,
                     const TickTiming& timing, const double* extra, std::size_t n_extra, bool with_outputs = true);

/// Writes rows to a stream. Extra columns (e.g. the simulator's ground truth)
/// follow the standard ones; set their values through extra() before write().
class TickLogWriter final : public TickSink {
 public:
  explicit TickLogWriter(std::ostream& out, std::vector<std::string> extra_columns = {}, bool with_outputs = true);
  void set_timing(const TickTiming& timing) override { timing_ = timing; }
  void write(const ControllerInput& in, const ControllerOutput& out) override;
  /// Values of the extra columns for the next row (preallocated, size = extra columns).
  std::vector<double>& extra() { return extra_; }
  void flush() { out_.flush(); }

 private:
  std::ostream& out_;
  std::vector<double> extra_;
  bool with_outputs_;
  TickTiming timing_;
  std::string line_;
};

/// Reads the input columns of a tick log, and the extremes where it has them (other extra
/// columns are ignored). Stamps are
/// set to t. Throws InputError naming file, line and column for a missing
/// column, a non-numeric cell, a button that is not 0/1, or a time that does not increase.
std::vector<ControllerInput> read_tick_log_inputs(const std::filesystem::path& path);
/// The same from text, as if read from a file called `name`.
std::vector<ControllerInput> parse_tick_log_inputs(std::string_view text, const std::string& name);
/// The same from a table already read (a reader that also wants other columns reads it once).
std::vector<ControllerInput> tick_log_inputs(const CsvTable& table);

/// Formats one row's input cells / output cells (comma-joined, no newline).
void append_input_cells(std::string& line, const ControllerInput& in);
void append_output_cells(std::string& line, const ControllerOutput& out);
void append_timing_cells(std::string& line, const TickTiming& timing);

}  // namespace hrcscan
