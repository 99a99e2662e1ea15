#include "core/deploy/ft_free_space_check.hpp"

#include <cstdio>
#include <stdexcept>
#include <thread>

#include "core/control/load_compensation.hpp"

namespace hrcscan::deploy {

FreeSpaceCheck check_free_space_force(DeployDevices& devices, const DeployConfig& config, int ticks) {
  FreeSpaceCheck c;
  RobotState state;
  try {
    state = devices.read_robot_state();
  } catch (const std::runtime_error& e) {
    throw drivers::DriverError(e.what());
  }
  drivers::NetFtSensor& ft = devices.ft();
  const auto period = std::chrono::duration<double>(config.period_s);
  FtSample sample;
  // The first read's mean reaches back to the sensor's start: discard it.
  std::this_thread::sleep_for(period);
  if (!ft.read(sample)) throw drivers::DriverError("F/T sensor: " + ft.last_error());
  Vec3 sum = Vec3::Zero();
  for (int k = 0; k < ticks; ++k) {
    std::this_thread::sleep_for(period);
    if (!ft.read(sample)) throw drivers::DriverError("F/T sensor: " + ft.last_error());
    sum += sample.wrench_SS.force;
    ++c.reads;
  }
  c.raw_SS = sum / static_cast<double>(std::max<long>(c.reads, 1));
  const Mat3 R_RB_SS = state.tcp_RB.q.normalized().toRotationMatrix();  // SS is aligned with RE
  const LoadCompensator load(config.params.load);
  c.expected_SS = load.expected_reading_SS(R_RB_SS).force;
  c.compensated_SS = c.raw_SS - c.expected_SS;
  const double f = c.compensated_SS.norm();
  if (!(f < config.free_space_limit_n)) {
    const LoadParameters& p = config.params.load;
    char text[640];
    std::snprintf(text, sizeof(text),
                  "F/T sensor: start-up check: in free space the compensated force is %.2f N (limit %.2f N): raw "
                  "(%.2f, %.2f, %.2f) N, the load predicts (%.2f, %.2f, %.2f) N. Either ft.counts_per_force "
                  "(%.9g counts/N) is not the sensor's, or the load (gravity_n %.3f N, force_bias_n (%.3f, %.3f, "
                  "%.3f)) is not this probe's; or the probe touches something: start clear of the surface",
                  f, config.free_space_limit_n, c.raw_SS.x(), c.raw_SS.y(), c.raw_SS.z(), c.expected_SS.x(),
                  c.expected_SS.y(), c.expected_SS.z(), config.ft.counts_per_force, p.gravity_n, p.force_bias_SS.x(),
                  p.force_bias_SS.y(), p.force_bias_SS.z());
    throw drivers::DriverError(text);
  }
  return c;
}

}  // namespace hrcscan::deploy
