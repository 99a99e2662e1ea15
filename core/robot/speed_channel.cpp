#include "core/robot/speed_channel.hpp"

#include <algorithm>
#include <cmath>

namespace hrcscan {

namespace {

/// One half of the twist (3 components at offset `at`) moving toward `target` at `rate` for
/// `dt`, exactly: a straight line in velocity space, then the target held.
void ramp(Twist& v, const Twist& target, int at, double rate, double dt, Vec3& disp) {
  const Vec3 v0 = v.segment<3>(at);
  const Vec3 goal = target.segment<3>(at);
  const Vec3 gap = goal - v0;
  const double dist = gap.norm();
  if (dist <= 0.0 || !(rate > 0.0)) {
    disp += v0 * dt;
    return;
  }
  const double reach = dist / rate;
  const Vec3 u = gap / dist;
  if (dt <= reach) {
    disp += v0 * dt + 0.5 * rate * dt * dt * u;
    v.segment<3>(at) = v0 + rate * dt * u;
  } else {
    disp += v0 * reach + 0.5 * rate * reach * reach * u + goal * (dt - reach);
    v.segment<3>(at) = goal;
  }
}

}  // namespace

SpeedChannel::SpeedChannel(SpeedChannelLimits limits) : limits_(limits) {}

void SpeedChannel::reset(double t_s) {
  head_ = size_ = 0;
  have_active_ = false;
  t_ = t_s;
  v_.setZero();
}

bool SpeedChannel::command(double arrival_s, const Twist& v, double acc_m_s2, double arot_rad_s2, double hold_s) {
  if (size_ == kCapacity) return false;
  Command& c = pending_[(head_ + size_) % kCapacity];
  c.effective_s = arrival_s + limits_.delay_s;
  c.v = v;
  c.acc = std::min(acc_m_s2, limits_.acc_limit_m_s2);
  c.arot = std::min(arot_rad_s2, limits_.arot_limit_rad_s2);
  c.end_s = c.effective_s + hold_s;
  ++size_;
  return true;
}

bool SpeedChannel::stop(double arrival_s, double acc_m_s2, double arot_rad_s2) {
  return command(arrival_s, Twist::Zero(), acc_m_s2, arot_rad_s2, 1e300);
}

bool SpeedChannel::moving() const {
  if (v_.squaredNorm() > 0.0 || size_ > 0) return true;
  return have_active_ && t_ < active_.end_s && active_.v.squaredNorm() > 0.0;
}

void SpeedChannel::integrate(double until, Vec3& dp, Vec3& dth) {
  const double dt = until - t_;
  if (!(dt > 0.0)) return;
  if (!have_active_) {
    dp += v_.head<3>() * dt;
    dth += v_.tail<3>() * dt;
    t_ = until;
    return;
  }
  const Twist target = t_ < active_.end_s ? active_.v : Twist::Zero();
  ramp(v_, target, 0, active_.acc, dt, dp);
  ramp(v_, target, 3, active_.arot, dt, dth);
  t_ = until;
}

void SpeedChannel::advance(double tau_s, Vec3& dp_RB, Vec3& dtheta_RB) {
  dp_RB.setZero();
  dtheta_RB.setZero();
  while (t_ < tau_s) {
    // The next event: a pending command taking effect, or the active one's hold ending.
    double next = tau_s;
    if (size_ > 0) next = std::min(next, std::max(pending_[head_].effective_s, t_));
    if (have_active_ && active_.end_s > t_) next = std::min(next, active_.end_s);
    integrate(next, dp_RB, dtheta_RB);
    t_ = next;
    while (size_ > 0 && pending_[head_].effective_s <= t_) {
      active_ = pending_[head_];
      have_active_ = true;
      head_ = (head_ + 1) % kCapacity;
      --size_;
    }
  }
}

}  // namespace hrcscan
