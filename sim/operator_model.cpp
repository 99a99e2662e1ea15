#include "sim/operator_model.hpp"

#include <algorithm>
#include <cmath>

namespace hrcscan::sim {
namespace {
constexpr double kPi = 3.14159265358979323846;
double smoothstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}
}  // namespace

OperatorModel::OperatorModel(const OperatorProfile& profile, ScanMode mode, const TeleoperationConfig& teleop,
                             double stroke_start_s, double observation_dt_s, std::uint64_t seed)
    : profile_(profile),
      mode_(mode),
      teleop_(teleop),
      stroke_start_s_(stroke_start_s),
      obs_dt_s_(observation_dt_s),
      rng_(seed) {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const double a = profile.tremor_rms_m / std::sqrt(1.5);  // three sinusoids of amplitude a: RMS a·√1.5
  for (int axis = 0; axis < 3; ++axis) {
    for (int k = 0; k < 3; ++k) {
      tremor_freq_[axis][k] = std::clamp(profile.tremor_frequency_hz + 2.4 * (u01(rng_) - 0.5), 8.0, 12.0);
      tremor_phase_[axis][k] = 2.0 * kPi * u01(rng_);
      tremor_amp_[axis][k] = a;
    }
  }
  sight_height_noise_ = n01_(rng_);
  sight_angle_noise_ = Eigen::Vector2d(n01_(rng_), n01_(rng_));
  const std::size_t delay_steps = static_cast<std::size_t>(std::lround(profile.reaction_time_s / obs_dt_s_));
  ring_.assign(delay_steps + 2, OperatorObservation{});
  phase_until_ = profile.reaction_time_s;
}

void OperatorModel::observe(const OperatorObservation& obs) {
  ring_[ring_count_ % ring_.size()] = obs;
  ++ring_count_;
}

const OperatorObservation& OperatorModel::delayed() const {
  // The observation reaction_time old (the oldest one until that much has been seen).
  const std::size_t delay = ring_.size() - 2;
  if (ring_count_ == 0) return ring_[0];
  const std::size_t newest = ring_count_ - 1;
  const std::size_t idx = newest >= delay ? newest - delay : 0;
  return ring_[idx % ring_.size()];
}

double OperatorModel::ou_step(double x, double tau_s, double dt) {
  const double a = std::exp(-dt / tau_s);
  return a * x + std::sqrt(1.0 - a * a) * n01_(rng_);
}

void OperatorModel::advance(double t) {
  const double dt = t - t_;
  if (dt <= 0.0) return;
  t_ = t;
  const OperatorProfile& p = profile_;
  switch (phase_) {
    case Phase::kWaitStart:
    case Phase::kWaitPress:
      if (t >= phase_until_) {
        phase_ = Phase::kEngaged;
        // Resume the stroke from the centre, in the direction it was going.
        stroke_phase_ = std::cos(stroke_phase_) >= 0.0 ? 0.0 : kPi;
      }
      return;
    case Phase::kRecentring: {
      const double s = smoothstep(1.0 - (phase_until_ - t) / p.recentre_time_s);
      hand_TB_ = recentre_from_ + s * (centre_TB_ - recentre_from_);
      if (t >= phase_until_) {
        hand_TB_ = centre_TB_;
        height_offset_TB_ = 0.0;
        phase_ = Phase::kWaitPress;
        phase_until_ = t + p.reaction_time_s;
      }
      return;
    }
    case Phase::kEngaged:
      break;
  }

  if (t >= stroke_start_s_) {
    speed_noise_ = ou_step(speed_noise_, 1.5, dt);
    const double factor = std::max(0.3, 1.0 + p.speed_variation * speed_noise_);
    stroke_phase_ += 2.0 * kPi / p.stroke_period_s * factor * dt;
    hand_TB_.x() = centre_TB_.x() + p.stroke_amplitude_m * std::sin(stroke_phase_);
    hand_TB_.z() += progress_dir_ * p.progress_speed_m_s * dt;
    travel_ += p.progress_speed_m_s * dt;
    if (travel_ >= p.travel_m) {
      travel_ = 0.0;
      progress_dir_ = -progress_dir_;
    }
  }

  if (mode_ == ScanMode::kTeleoperation) {
    // Delayed, noisy sight of the probe; a proportional correction of the
    // height (Eq. 2) and of the tilt (Eq. 4), robot-side, mapped to the hand.
    const OperatorObservation& seen = delayed();
    sight_height_noise_ = ou_step(sight_height_noise_, 0.5, dt);
    sight_angle_noise_.x() = ou_step(sight_angle_noise_.x(), 0.5, dt);
    sight_angle_noise_.y() = ou_step(sight_angle_noise_.y(), 0.5, dt);
    const double gap_seen = seen.gap_m + p.sight_height_noise_m * sight_height_noise_;
    const double vz =
        std::clamp(-p.height_gain_per_s * (gap_seen + p.target_indentation_m), -p.max_speed_m_s, p.max_speed_m_s);
    const Vec3 dx_RB(0.0, 0.0, vz * dt);
    const Vec3 dx_TB = (teleop_.R_RB_TB.transpose() * dx_RB).cwiseQuotient(teleop_.scale);
    hand_TB_ += dx_TB;
    height_offset_TB_ += dx_TB.y();

    Vec3 n_seen = seen.normal_RB + p.sight_angle_noise_rad * Vec3(sight_angle_noise_.x(), sight_angle_noise_.y(), 0);
    n_seen.normalize();
    const Vec3 axis = seen.tool_z_RB.cross(-n_seen);  // turns the tool axis onto the inward normal
    const double s = axis.norm();
    if (s > 1e-9) {
      const double angle = std::atan2(s, seen.tool_z_RB.dot(-n_seen));
      const Vec3 w_TB = teleop_.R_RB_TB.transpose() * (axis / s) * (p.tilt_gain_per_s * angle);
      const double turn = w_TB.norm() * dt;
      if (turn > 0.0) stylus_ = (Quat(Eigen::AngleAxisd(turn, w_TB.normalized())) * stylus_).normalized();
    }
  }

  if (std::abs(hand_TB_.z() - centre_TB_.z()) > p.progress_span_m) {
    phase_ = Phase::kRecentring;
    recentre_from_ = hand_TB_;
    phase_until_ = t + p.recentre_time_s;
  }
}

HapticSample OperatorModel::sample(double t) {
  advance(t);
  HapticSample s;
  s.p_TB = hand_TB_;
  for (int axis = 0; axis < 3; ++axis)
    for (int k = 0; k < 3; ++k)
      s.p_TB[axis] += tremor_amp_[axis][k] * std::sin(2.0 * kPi * tremor_freq_[axis][k] * t + tremor_phase_[axis][k]);
  s.q_TB_TT = stylus_;
  s.button = phase_ == Phase::kEngaged;
  return s;
}

}  // namespace hrcscan::sim
