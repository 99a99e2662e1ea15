#pragma once
// Everything that makes one simulated scan: the arm, the phantom, the
// operator, who keeps the contact, the seed, where the probe starts and the
// physics step. `make_world_config` fills it from the shipped files.

#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>

#include "core/control/controller_config.hpp"
#include "core/robot/robot_timing.hpp"
#include "sim/ft_sensor_model.hpp"
#include "sim/operator_model.hpp"
#include "sim/operator_profile.hpp"
#include "sim/phantom.hpp"
#include "sim/physics_engine.hpp"

namespace hrcscan::sim {

struct WorldConfig {
  std::filesystem::path urdf;            ///< empty: the shipped data/robots/elite_ec66.urdf
  std::string tcp_link = "tcp";          ///< RE
  std::string ft_joint = "probe_joint";  ///< the fixed joint whose wrench the sensor reads
  /// > 0: replaces the mass below the sensor (probe + mount) from the URDF; its
  /// inertia is scaled alike. The load identification then has to find it.
  double load_mass_kg = 0.0;
  /// Finite: replaces the load's centre of gravity (in SS, m).
  Vec3 load_com_SS = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
  PhantomSpec phantom;
  double stiffness_scale = 1.0;             ///< multiplies the phantom's stiffness
  double stiffness_override_n_per_m = 0.0;  ///< > 0: replaces the phantom's k_0 (before the scale)
  OperatorProfile operator_profile;
  ScanMode mode = ScanMode::kHybrid;
  std::uint64_t seed = 1;  ///< phantom pose, sensor noise, operator: all derive from it
  /// Tip height above the true skin at the start (m, along RB z, tool pointing down).
  double start_height_m = 0.02;
  /// Start position in RB x, y; NaN: the phantom's nominal x, y.
  double start_x_m = std::numeric_limits<double>::quiet_NaN();
  double start_y_m = std::numeric_limits<double>::quiet_NaN();
  double physics_dt_s = 0.001;  ///< the physics step
  /// The robot's timing (core/robot/robot_timing.hpp): the TT lookahead the arm
  /// plays its targets at, the monitor frames the measured joints come in, the
  /// F/T record period (rounded to a whole number of physics steps, at least
  /// one) and the targets' arrival jitter. Defaults: the shipped deploy file
  /// (data/deploy/loopback.yaml: lookahead 0.1 s, 8 ms frames, 1 kHz F/T).
  RobotTiming timing;
  double control_period_s = 0.02;  ///< the controller's tick; a multiple of physics_dt_s
  double stroke_start_s = 2.0;     ///< the operator starts stroking at this time
  double settle_s = 0.3;           ///< physics run at the start pose before time 0
  /// The engine that steps the arm (sim/physics_engine.hpp); MuJoCo only where built.
  PhysicsEngineKind engine = PhysicsEngineKind::kBullet;
  int solver_iterations = 5;         ///< see PhysicsOptions
  double servo_frequency_hz = 30.0;  ///< the joint servos' bandwidth, see PhysicsOptions
  FtSensorConfig ft;
  TeleoperationConfig teleoperation;  ///< the operator's mapping; keep it equal to the controller's
};

/// A config with the shipped phantom `phantom` (belly, chest) and operator
/// `operator_name` (volunteer_a … volunteer_d). Throws InputError if either is unknown.
WorldConfig make_world_config(const std::string& phantom = "belly", const std::string& operator_name = "volunteer_a",
                              ScanMode mode = ScanMode::kHybrid, std::uint64_t seed = 1);

}  // namespace hrcscan::sim
