#pragma once
// One simulated volunteer at the haptic master (data/operators/*.yaml): how he
// strokes, how much his hand trembles, how fast he reacts, and — in the
// teleoperation-only baseline — how well he keeps the contact by sight.
// Lengths are at the device (TB), before the teleoperation scale S.
//
//   name: volunteer_a
//   strokes: {amplitude_m: 0.010, period_s: 5.0, speed_variation: 0.15,
//             progress_speed_m_s: 0.0006, progress_span_m: 0.015, travel_m: 0.03}
//   tremor:  {rms_m: 0.00015, frequency_hz: 9.0}
//   reaction: {reaction_time_s: 0.22, recentre_time_s: 0.6}
//   sight:   {height_noise_m: 0.0015, angle_noise_deg: 3, height_gain_per_s: 2.5,
//             tilt_gain_per_s: 1.5, target_indentation_m: 0.006, max_speed_m_s: 0.03}

#include <filesystem>
#include <string>

namespace hrcscan::sim {

struct OperatorProfile {
  std::string name = "volunteer_a";
  // Strokes: x of TB goes back and forth (a sinusoid of varying speed), z of TB
  // advances slowly; the clutch re-centres the hand when z has drifted too far.
  double stroke_amplitude_m = 0.010;   ///< ± along TB x
  double stroke_period_s = 5.0;        ///< one back-and-forth at nominal speed
  double speed_variation = 0.15;       ///< relative std of the stroke speed (slowly varying)
  double progress_speed_m_s = 0.0006;  ///< along TB z
  double progress_span_m = 0.015;      ///< hand drift along z before a clutch re-centring
  double travel_m = 0.03;              ///< device-side travel before the progress turns back
  // Physiological tremor: a narrow band around frequency_hz (8–12 Hz).
  double tremor_rms_m = 0.00015;  ///< per axis
  double tremor_frequency_hz = 9.0;
  // Reactions.
  double reaction_time_s = 0.25;  ///< sight-to-hand delay; also the pause before re-pressing the clutch
  double recentre_time_s = 0.6;   ///< moving the released stylus back to the centre
  // Teleoperation only: keeping the contact by sight (a delayed, noisy proportional correction).
  double sight_height_noise_m = 0.0015;  ///< error of the seen indentation (slowly varying)
  double sight_angle_noise_rad = 0.05;   ///< error of the seen tilt
  double height_gain_per_s = 2.5;        ///< robot-side correction rate of the height error
  double tilt_gain_per_s = 1.5;          ///< correction rate of the tilt error
  double target_indentation_m = 0.006;   ///< how deep the operator tries to press (seen)
  double max_speed_m_s = 0.03;           ///< robot-side speed limit of his height corrections
};

OperatorProfile load_operator_profile(const std::filesystem::path& path);
OperatorProfile parse_operator_profile(const std::string& text, const std::string& name);
/// The shipped profile `name` (volunteer_a … volunteer_d): data/operators/<name>.yaml.
OperatorProfile load_shipped_operator(const std::string& name);

}  // namespace hrcscan::sim
