#include "experiments/run/scenario_run.hpp"

#include <chrono>
#include <cmath>
#include <optional>

#include "core/control/hybrid_controller.hpp"
#include "core/log/tick_log.hpp"
#include "sim/world.hpp"

namespace hrcscan::experiments {
namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;
constexpr double kGravity = 9.81;  // the simulator's (sim::PhysicsOptions::gravity_m_s2)

/// Records the trace and, if asked, the tick log with the truth columns.
class TruthSink final : public TickSink {
 public:
  TruthSink(const sim::World& world, RunTrace& trace, std::ostream* log, TickTap* tap)
      : world_(world), trace_(trace), tap_(tap) {
    if (log) writer_.emplace(*log, truth_columns());
  }
  void set_timing(const TickTiming& timing) override {
    if (writer_) writer_->set_timing(timing);
  }
  void write(const ControllerInput& in, const ControllerOutput& out) override {
    const sim::TickTruth& truth = world_.last_tick_truth();
    const double angle = world_.tool_normal_angle_rad();
    trace_.push(in.t, out.external_SS.force.z(), out.desired_force_n, truth.normal_force_n, truth.contact_fraction,
                angle, out.safety == SafetyReason::kOk);
    trace_.push_position(in.tcp_RB.p.x(), in.tcp_RB.p.y(), in.tcp_RB.p.z());
    trace_.gap_m.push_back(world_.tip_gap_m());
    if (writer_) {
      const sim::SurfacePoint s = world_.surface_under_tool();
      auto& x = writer_->extra();
      x[0] = truth.normal_force_n;
      x[1] = truth.contact_fraction;
      x[2] = s.normal_RB.x();
      x[3] = s.normal_RB.y();
      x[4] = s.normal_RB.z();
      x[5] = angle * kRadToDeg;
      writer_->write(in, out);
    }
    if (tap_) tap_->tick(in, out, angle);
  }

 private:
  const sim::World& world_;
  RunTrace& trace_;
  TickTap* tap_;
  std::optional<TickLogWriter> writer_;
};

}  // namespace

const std::vector<std::string>& truth_columns() {
  static const std::vector<std::string> cols = {"true_fn", "true_contact", "true_nx",
                                                "true_ny", "true_nz",      "normal_angle_deg"};
  return cols;
}

RunOutcome run_scenario(const Scenario& scenario, std::ostream* log, const ForceGains* gains, TickTap* tap,
                        std::shared_ptr<const sim::RobotModel> robot) {
  const auto wall_start = std::chrono::steady_clock::now();
  sim::World world(scenario.world, std::move(robot));
  RunOutcome outcome;
  outcome.params = scenario.params;
  if (gains) outcome.params.gains = *gains;
  if (scenario.load_from_truth) {
    LoadParameters& load = outcome.params.load;
    load = LoadParameters{};
    load.gravity_n = world.arm().load_mass_kg() * kGravity;
    load.com_SS = world.arm().load_com_SS();
    load.force_bias_SS = scenario.world.ft.force_bias_n;
    load.torque_bias_SS = scenario.world.ft.torque_bias_nm;
  }
  ControllerConfig controller_config = scenario.controller;
  apply_robot_timing(controller_config, scenario.world.timing, controller_config.period_s);  // the robot it runs on
  HybridController controller(controller_config, outcome.params);
  const long ticks = std::lround(scenario.duration_s / scenario.world.control_period_s);
  outcome.trace.reserve(static_cast<std::size_t>(ticks));
  TruthSink sink(world, outcome.trace, log, tap);
  outcome.session = world.run_ticks(controller, ticks, &sink, /*end_on_stop=*/false);
  outcome.trace.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  outcome.summary = summarize(outcome.trace);
  return outcome;
}

}  // namespace hrcscan::experiments
