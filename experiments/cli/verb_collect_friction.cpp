// hrcscan collect-friction: press on the phantom, keep the tool normal, slide at a
// constant velocity in the XY plane of RE heading by heading, record the rows.
// --robot sim: the simulated EC66 on a phantom (the simulator knows the normal);
// --robot DEPLOY.yaml: the Elite robot and the Net F/T of that deploy file
// (core/deploy/deploy_devices.hpp); the normal is unknown there, so the tool Z
// at the start is held: the operator puts the probe normal to the surface first.

#include <cstdio>
#include <iostream>

#include "core/config/parameters_file.hpp"
#include "core/config/yaml_reader.hpp"
#include "core/io/atomic_file.hpp"
#include "core/io/input_error.hpp"
#include "experiments/cli/interrupt_guard.hpp"
#include "experiments/cli/verb.hpp"
#include "core/deploy/deploy_devices.hpp"
#include "identification/friction_collection.hpp"
#ifndef HRCSCAN_ROBOT_ONLY
#include "sim/phantom_file.hpp"
#include "sim/world.hpp"
#endif

namespace hrcscan::cli {

class CollectFrictionVerb final : public Verb {
 public:
  void setup(CLI::App& app) override {
    app.add_option("--robot", robot_,
                   "the robot: sim (the simulated EC66), or a deploy YAML (any other value; e.g. a copy of "
                   "data/deploy/loopback.yaml): its Elite robot and Net F/T (its haptic section is not used). "
                   "On the robot the surface normal is unknown: put the probe normal to the surface, a few mm "
                   "above it, before starting; the start tool Z is kept throughout")
        ->required();
    app.add_option("--phantom", phantom_, "phantom YAML (data/phantoms/*.yaml; sim only, required there)");
    app.add_option("--out", out_, "friction samples CSV to write")->required();
    app.add_option("--load", load_,
                   "parameters YAML with the load section for the force loop (from hrcscan calibrate; required with a "
                   "deploy YAML; sim default: the simulator's truth)");
    app.add_option("--speed", options_.speed_mps, "sliding speed in the XY plane of RE (m/s)")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
    app.add_option("--force", options_.desired_force_n, "normal force to hold (N, negative: pressing)")
        ->capture_default_str();
    app.add_option("--slide", options_.slide_s, "slide time per heading (s)")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
    app.add_option("--seed", seed_, "simulator seed (phantom pose, sensor noise; sim only)")->capture_default_str();
  }

  int run() override {
    using namespace identification;
    if (options_.desired_force_n >= 0.0)
      throw InputError("--force",
                       "expected a negative (pressing) force, got " + std::to_string(options_.desired_force_n));
    return robot_ == "sim" ? run_sim() : run_deploy();
  }

 private:
  /// The load section of --load (InputError if it has none).
  LoadParameters read_load() const {
    if (!YamlReader::load(load_).has("load"))
      throw InputError(load_, "key load: missing (expected the output of hrcscan calibrate)");
    return load_parameters(load_).load;
  }

  int run_sim() {
#ifdef HRCSCAN_ROBOT_ONLY
    throw InputError("--robot",
                     "sim: this hrcscan is a robot-only build (HRCSCAN_ROBOT_ONLY, no simulator): name a "
                     "deploy YAML");
#else
    using namespace identification;
    if (phantom_.empty()) throw InputError("--phantom", "required with --robot sim");
    sim::WorldConfig config = sim::make_world_config("belly", "volunteer_a", sim::ScanMode::kHybrid, seed_);
    config.phantom = sim::load_phantom_spec(phantom_);
    sim::World world(config);

    LoadParameters load;
    if (!load_.empty()) {
      load = read_load();
    } else {
      load.gravity_n = world.arm().load_mass_kg() * sim::PhysicsOptions().gravity_m_s2;
      load.com_SS = world.arm().load_com_SS();
      load.force_bias_SS = config.ft.force_bias_n;
      load.torque_bias_SS = config.ft.torque_bias_nm;
    }
    options_.control_period_s = config.control_period_s;
    // The simulator knows the skin normal: it plays the operator who keeps the tool normal.
    const auto normal = [&world](const Pose&) { return Vec3(-world.surface_under_tool().normal_RB); };
    const FrictionSamples samples = collect_friction(world, world, world, load, normal, options_, out_);
    write_file_atomically(out_, friction_samples_csv(samples.samples));
    std::fprintf(stderr,
                 "collect-friction (sim): %zu rows (%zu headings at %.4f m/s, %.1f N) on %s (sim truth mu %.3f); "
                 "%.1f s simulated; wrote %s\n",
                 samples.samples.size(), options_.headings_rad.size(), options_.speed_mps, options_.desired_force_n,
                 phantom_.c_str(), config.phantom.friction_mu, world.now(), out_.c_str());
    return 0;
#endif
  }

  int run_deploy() {
    using namespace identification;
    if (load_.empty())
      throw InputError("--load",
                       "required with a deploy YAML (the robot does not know its load): identify "
                       "it with `hrcscan collect-calibration` and `hrcscan calibrate`");
    const LoadParameters load = read_load();
    deploy::DeployConfig cfg = deploy::load_robot_option_config(robot_);
    deploy::DeployDevices devices(cfg);
    devices.connect([](const std::string& text) { std::cerr << "hrcscan collect-friction: " << text << "\n"; });
    drivers::EliteRobot& robot = devices.robot();
    const RobotState state = devices.read_robot_state();
    // The surface normal is unknown here: keep the tool Z the operator set up (normal to the surface).
    const Vec3 z_start_RB = state.tcp_RB.q * Vec3::UnitZ();
    const auto normal = [z_start_RB](const Pose&) { return z_start_RB; };
    options_.control_period_s = cfg.period_s;
    const FrictionSamples samples = collect_interruptibly(robot, [&](RobotInterface& r) {
      return collect_friction(r, devices.ft(), devices.clock(), load, normal, options_, out_);
    });
    devices.close();
    write_file_atomically(out_, friction_samples_csv(samples.samples));
    std::fprintf(stderr,
                 "hrcscan collect-friction: %zu rows (%zu headings at %.4f m/s, %.1f N), tool Z held at "
                 "[%.3f %.3f %.3f]; %.1f s; wrote %s\n",
                 samples.samples.size(), options_.headings_rad.size(), options_.speed_mps, options_.desired_force_n,
                 z_start_RB.x(), z_start_RB.y(), z_start_RB.z(), devices.clock().now(), out_.c_str());
    return 0;
  }

  std::string robot_, phantom_, out_, load_;
  std::uint64_t seed_ = 1;
  identification::FrictionCollectionOptions options_;
};

HRCSCAN_REGISTER_VERB(CollectFrictionVerb, "collect-friction",
                      "Slide the probe on a phantom at constant velocity and record friction samples")

}  // namespace hrcscan::cli
