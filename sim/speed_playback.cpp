#include "sim/speed_playback.hpp"

namespace hrcscan::sim {

SpeedPlayback::SpeedPlayback(const SerialChain& chain, const RobotTiming& timing, const JointVector& q0, double t0_s)
    : chain_(chain),
      ws_(chain_),
      timing_(timing),
      channel_(SpeedChannelLimits{timing.speed_delay_s, timing.speed_acc_m_s2, timing.speed_arot_rad_s2}),
      q_(q0),
      t_(t0_s),
      seed_(Eigen::VectorXd::Zero(6)),
      out_(Eigen::VectorXd::Zero(6)) {
  for (int i = 0; i < 6; ++i) seed_[i] = q0[i];
  tcp_ = chain_.fk(ws_, seed_);
  channel_.reset(t0_s);
}

void SpeedPlayback::command(double arrival_s, const Twist& v) {
  // The timing's accelerations are what the arm reaches a twist with (commanded or limit).
  channel_.command(arrival_s, v, timing_.speed_acc_m_s2, timing_.speed_arot_rad_s2, timing_.speed_t_s);
}

void SpeedPlayback::stop(double tau_s) { channel_.stop(tau_s, timing_.speed_acc_m_s2, timing_.speed_arot_rad_s2); }

void SpeedPlayback::setpoint(double tau_s, JointVector& q, JointVector& qd) {
  qd.setZero();
  if (tau_s > t_) {
    Vec3 dp, dth;
    channel_.advance(tau_s, dp, dth);
    if (dp.squaredNorm() > 0.0 || dth.squaredNorm() > 0.0) {
      tcp_.p += dp;
      const double a = dth.norm();
      if (a > 0.0) tcp_.q = (Quat(Eigen::AngleAxisd(a, dth / a)) * tcp_.q).normalized();
      for (int i = 0; i < 6; ++i) seed_[i] = q_[i];
      if (chain_.ik(ws_, tcp_, seed_, out_)) {
        JointVector next;
        for (int i = 0; i < 6; ++i) next[i] = out_[i];
        qd = (next - q_) / (tau_s - t_);
        q_ = next;
      }
    }
    t_ = tau_s;
  }
  q = q_;
}

}  // namespace hrcscan::sim
