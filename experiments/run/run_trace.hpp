#pragma once
// The per-tick signals a run's metrics are computed from: the controller's
// compensated normal force and desired force, the simulator's truth (contact,
// tool-to-normal angle) and the safety state. One entry per control tick.

#include <cstdint>
#include <vector>

namespace hrcscan::experiments {

struct RunTrace {
  std::vector<double> t_s;              ///< tick time (s)
  std::vector<double> f_ez_n;           ///< compensated normal force f_ez in SS (N; pressing < 0)
  std::vector<double> f_d_n;            ///< desired force f_d (N)
  std::vector<double> true_normal_n;    ///< true normal contact force (N, >= 0), mean over the tick
  std::vector<double> contact;          ///< fraction of the tick's physics steps in true contact, [0, 1]
  std::vector<double> angle_rad;        ///< angle between tool Z and the inward true normal (rad)
  std::vector<std::uint8_t> safety_ok;  ///< 1 while the safety state is ok
  /// Measured TCP position in RB (m); optional (empty, or one entry per tick).
  std::vector<double> x_m, y_m, z_m;
  /// True tip gap above the skin along its normal (m, < 0 pressed in); optional.
  std::vector<double> gap_m;
  double wall_time_s = 0.0;  ///< wall-clock time the run took (s)

  std::size_t size() const { return t_s.size(); }
  void reserve(std::size_t n) {
    t_s.reserve(n);
    f_ez_n.reserve(n);
    f_d_n.reserve(n);
    true_normal_n.reserve(n);
    contact.reserve(n);
    angle_rad.reserve(n);
    safety_ok.reserve(n);
    x_m.reserve(n);
    y_m.reserve(n);
    z_m.reserve(n);
    gap_m.reserve(n);
  }
  void push_position(double x, double y, double z) {
    x_m.push_back(x);
    y_m.push_back(y);
    z_m.push_back(z);
  }
  /// Appends one tick.
  void push(double t, double f_ez, double f_d, double true_normal, double contact_fraction, double angle, bool ok) {
    t_s.push_back(t);
    f_ez_n.push_back(f_ez);
    f_d_n.push_back(f_d);
    true_normal_n.push_back(true_normal);
    contact.push_back(contact_fraction);
    angle_rad.push_back(angle);
    safety_ok.push_back(ok ? 1 : 0);
  }
};

}  // namespace hrcscan::experiments
