#pragma once
// What identification learns and the controller consumes (DESIGN.md,
// "Parameters"). Plain values; the YAML form lives in core/config/parameters_file.hpp.

#include <array>
#include <optional>
#include <string>

#include "core/control/types.hpp"

namespace hrcscan {

/// Load (probe + mount) and F/T bias, the unknowns of Eqs. (5)–(16).
struct LoadParameters {
  double gravity_n = 0.0;              ///< G, the load's weight (N)
  Vec3 com_SS = Vec3::Zero();          ///< centre of gravity (x, y, z) in SS (m)
  Vec3 force_bias_SS = Vec3::Zero();   ///< F_x0, F_y0, F_z0 (N)
  Vec3 torque_bias_SS = Vec3::Zero();  ///< M_x0, M_y0, M_z0 (N·m)
  /// Base tilt (rad): gravity in RB is Rx(tilt[0])·Ry(tilt[1])·[0,0,−G]. The paper
  /// assumes a level base (both zero); the Ceres calibration may estimate them.
  Eigen::Vector2d base_tilt_rad = Eigen::Vector2d::Zero();

  /// Unit gravity direction in RB implied by the base tilt.
  Vec3 gravity_direction_RB() const {
    return (Eigen::AngleAxisd(base_tilt_rad[0], Vec3::UnitX()) * Eigen::AngleAxisd(base_tilt_rad[1], Vec3::UnitY()) *
            Vec3(0, 0, -1));
  }
};

/// Coulomb friction of the surface, Eq. (21).
struct FrictionParameters {
  double mu_k = 0.6;  ///< kinetic friction coefficient μ_k (the paper's phantom: 0.6)
};

/// A closed interval [min, max] (min <= max, both finite).
struct ValidatedRange {
  double min = 0.0;
  double max = 0.0;
  bool contains(double x) const { return x >= min && x <= max; }
};

/// What a gain set was validated for (e.g. by `hrcscan tune`); nullopt: not validated.
struct GainValidation {
  std::optional<ValidatedRange> latency_s;          ///< command latency (RobotTiming::command_latency_s)
  std::optional<ValidatedRange> stiffness_n_per_m;  ///< surface stiffness k_e
  /// The command channel the runs went through: "tt" or "speed" (RobotTiming::command_channel);
  /// "": not stated (files tuned before the speed channel existed: TT).
  std::string command_channel;
};

/// One set of gains of the variable-stiffness admittance, Eqs. (35)–(37), with its
/// schedules. Defaults: the paper's Section 6.
struct GainSet {
  double kp = 0.08;
  double ki = 0.1;
  double kd = 0.3;
  double damping_ns_per_m = 100.0;  ///< b (N·s/m)
  /// > 0: b is scheduled on the estimated surface stiffness k̂_e,
  /// b(k̂_e) = b·k̂_e / reference — the contact loop gain k_e·(k_p + 1)/b then stays
  /// that of the reference surface on every surface (not in the paper). 0: b fixed.
  double reference_stiffness_n_per_m = 0.0;
  /// > 0: the gains are those for this command latency (s) and are scaled to the
  /// robot's (ControllerConfig::command_latency_s) by latency_schedule.hpp —
  /// b and k_d by α, k_i by 1/α, α = (L + T)/(reference + T) (not in the paper). 0: as they are.
  double reference_latency_s = 0.0;
};

/// The force gains: one set (the paper's form), or a latency schedule — further sets for
/// longer command latencies beside this one (`gains.by_latency`, not in the paper). The
/// time-scaling of reference_latency_s holds only near the latency a set was tuned at (the
/// 2 Hz F/T filter, the monitor frames and the speed limits do not scale with it), so a
/// set tuned at each of a few latencies serves a robot better than one set scaled from
/// 20 ms to 120 ms. The controller takes the set tuned for the smallest latency at or
/// above the robot's and scales it to the robot's by α (latency_schedule.hpp).
struct ForceGains : GainSet {
  static constexpr int kMaxLatencySets = 6;
  /// The further sets, reference_latency_s ascending and above this set's (> 0).
  std::array<GainSet, kMaxLatencySets> by_latency{};
  int by_latency_count = 0;
};

/// Which file each section of a Parameters came from ("": none — the compiled-in
/// default, or set by code such as a scenario's `load: truth`). What the robot verbs
/// check before they run, rather than comparing values with the defaults.
struct ParameterSources {
  std::string load, friction, gains;
};

struct Parameters {
  LoadParameters load;
  FrictionParameters friction;
  ForceGains gains;
  /// What `gains` were validated for (the file's gains.validated); default: nothing.
  GainValidation gains_validated;
  ParameterSources from_file;
};

}  // namespace hrcscan
