#pragma once
// Optional, not in the paper: the load's inertial force removed from the F/T
// reading. A sensor carrying mass m reads m·(g − a) plus the contact: Eqs.
// (17)–(20) remove m·g, this removes −m·a, with a the mean acceleration of the
// load's centre of gravity over the tick the reading averages. a is predicted
// from the controller's own targets: the robot is taken to follow them
// `delay_ticks` behind, moving linearly within each tick (the simulator's inner
// loop; measure it on a robot before enabling this there). Every 50 Hz target
// step changes the velocity, so without this the reading carries m·Δv/T — which
// makes a fast orientation loop chatter (README, "The orientation loop").
//
// Real-time safe: a fixed ring of targets, no allocation.

#include <array>

#include "core/control/controller_config.hpp"
#include "core/control/parameters.hpp"
#include "core/control/types.hpp"

namespace hrcscan {

class InertiaCompensator {
 public:
  InertiaCompensator(const InertiaCompensationConfig& config, const LoadParameters& load, double period_s) noexcept;

  /// Records the target sent this tick (newest first); nothing when disabled.
  void push_target(const Pose& target_RB) noexcept;
  /// The force to add to a reading in SS: +m·R_RB_SSᵀ·a_CoG (zero when disabled
  /// or until enough targets are known).
  Vec3 force_SS(const Mat3& R_RB_SS) const noexcept;
  /// a_CoG in RB (m/s²) over the tick the current reading averages.
  Vec3 cog_acceleration_RB() const noexcept;
  void reset() noexcept { count_ = 0; }

 private:
  Vec3 cog_RB(int i) const noexcept;

  InertiaCompensationConfig config_;
  double mass_kg_;
  Vec3 cog_RE_;  ///< the CoG relative to the TCP, in RE (= SS) axes
  double period_s_;
  static constexpr int kCapacity = 8;  ///< delay_ticks + 2 at most
  std::array<Pose, kCapacity> targets_{};
  int count_ = 0;
};

}  // namespace hrcscan
