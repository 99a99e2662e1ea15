#include "identification/calibration_collection.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "identification/calibration_poses.hpp"

namespace hrcscan::identification {
namespace {

[[noreturn]] void fail(const ErrorSource& device, const std::string& what) {
  throw std::runtime_error(what + ": " + device.last_error());
}

}  // namespace

CalibrationSamples collect_calibration(RobotInterface& robot, ForceTorqueSensor& sensor, Clock& clock,
                                       const std::vector<Quat>& orientations_RB_SS, const Vec3& p_SS_RB,
                                       const Vec3& tcp_in_SS, const CollectionOptions& options,
                                       const std::string& name) {
  CalibrationSamples out;
  out.name = name;
  const double dt = options.control_period_s;
  RobotState state;
  if (!robot.read_state(state)) fail(robot, "read_state");
  Quat from = state.tcp_RB.q;
  double t = clock.now();
  // Read on every tick, moving or not: the interface's reading is the mean over the last period
  // only if it is read every period (the Net F/T driver averages all records since its last
  // read, so a first read after a move would average the whole move into the sample).
  FtSample ft;
  auto tick = [&](const Quat& q) {
    if (!robot.send_target(tcp_pose_for_sensor(p_SS_RB, q, tcp_in_SS)))
      fail(robot, "send_target (moving to orientation " + std::to_string(out.samples.size() + 1) + " of " +
                      std::to_string(orientations_RB_SS.size()) + ")");
    t += dt;
    clock.sleep_until(t);
    if (!sensor.read(ft)) fail(sensor, "F/T read");
  };
  const Quat start = from;
  auto move = [&](const Quat& a, const Quat& b) {
    const double angle = a.angularDistance(b);
    if (angle < 1e-9) return;
    const int moves = std::max(
        1, static_cast<int>(std::ceil(std::max(options.min_move_s, angle / options.max_angular_speed_rad_s) / dt)));
    for (int k = 1; k <= moves; ++k) {
      // Smooth start and stop: s(τ) = τ²(3 − 2τ).
      const double tau = static_cast<double>(k) / moves;
      tick(a.slerp(tau * tau * (3.0 - 2.0 * tau), b));
    }
  };
  for (const Quat& to : orientations_RB_SS) {
    if (options.via_start && out.samples.size() > 0) {
      move(from, start);
      from = start;
    }
    move(from, to);
    const int settle = static_cast<int>(std::lround(options.settle_s / dt));
    for (int k = 0; k < settle; ++k) tick(to);
    const int average = std::max(1, static_cast<int>(std::lround(options.average_s / dt)));
    Wrench sum;
    Eigen::Vector4d q_sum = Eigen::Vector4d::Zero();
    for (int k = 0; k < average; ++k) {
      tick(to);
      if (!robot.read_state(state)) fail(robot, "read_state");
      sum.force += ft.wrench_SS.force;
      sum.torque += ft.wrench_SS.torque;
      Eigen::Vector4d c = state.tcp_RB.q.coeffs();
      if (c.dot(to.coeffs()) < 0) c = -c;
      q_sum += c;
    }
    CalibrationSample s;
    s.q_RB_SS = Quat(q_sum.normalized());  // coeffs() order is x, y, z, w
    s.ft_SS.force = sum.force / average;
    s.ft_SS.torque = sum.torque / average;
    out.samples.push_back(s);
    from = to;
  }
  return out;
}

}  // namespace hrcscan::identification
