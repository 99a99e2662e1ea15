#pragma once
// What the live view shows of one tick, from a TickRecord of the ring (a running
// session) or from a row of a finished run's log.csv, and its JSON object (the
// page's one record format: SSE frames and /log alike).

#include <cstdint>
#include <limits>
#include <string>

#include "core/log/tick_ring.hpp"

namespace hrcscan::live {

struct LiveSample {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  std::uint64_t index = 0;            ///< tick number (the ring's record index; the log's row)
  double t = 0.0;                     ///< tick time (s)
  double f_ez = kNaN;                 ///< compensated normal force (N, SS z)
  double f_d = kNaN;                  ///< desired force (N)
  double angle_deg = kNaN;            ///< tool-to-normal angle: the simulation's truth, else the commanded turn
  bool angle_is_truth = false;        ///< true: angle_deg is the truth; false: the commanded turn
  int contact = -1;                   ///< 1 in contact, 0 free, -1 unknown (a deploy log has no contact column)
  bool clutch = false;                ///< haptic button held
  double x = kNaN, y = kNaN;          ///< measured TCP in RB (m)
  double cmd_x = kNaN, cmd_y = kNaN;  ///< commanded TCP in RB (m)
  std::string safety = "ok";          ///< safety_reason_name: "ok" or the stop reason
  double safety_value = kNaN;         ///< the figure that fired the stop, in safety_unit
  std::string safety_unit;            ///< safety_value_unit of the reason
  double lateness_s = kNaN;           ///< the tick's start after its deadline (s)
};

/// The angle between the measured and the commanded tool Z (rad): how far the
/// orientation loop is turning the tool this tick (deploy's stand-in for the truth).
double commanded_turn_rad(const Pose& tcp_RB, const Pose& cmd_RB);

/// The sample of a ring record: the record's truth angle if it has one, else the commanded turn.
LiveSample sample_from_record(const TickRecord& record);

/// Appends `s` as one JSON object (NaN as null), no allocation once `out` has capacity
/// (but for the safety strings).
void append_sample_json(const LiveSample& s, std::string& out);

}  // namespace hrcscan::live
