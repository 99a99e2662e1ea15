// End to end in the simulator: slide on the phantom with the tool kept normal
// (the paper's Fig. 3), then identify μ against the phantom's own value.

#include <gtest/gtest.h>

#include <cstdio>

#include "identification/friction_collection.hpp"
#include "identification/friction_identification.hpp"
#include "sim/world.hpp"

namespace hrcscan::identification {
namespace {

TEST(SimFriction, CollectAndIdentifyTheKineticCoefficient) {
  for (const double mu : {0.6, 0.3}) {
    sim::WorldConfig config = sim::make_world_config("belly", "volunteer_a", sim::ScanMode::kHybrid, 7);
    config.phantom.friction_mu = mu;
    sim::World world(config);
    LoadParameters load;  // the simulator's truth (calibration is tested on its own)
    load.gravity_n = world.arm().load_mass_kg() * sim::PhysicsOptions().gravity_m_s2;
    load.com_SS = world.arm().load_com_SS();
    load.force_bias_SS = config.ft.force_bias_n;
    load.torque_bias_SS = config.ft.torque_bias_nm;
    FrictionCollectionOptions options;
    options.slide_s = 1.5;
    const auto samples = collect_friction(
        world, world, world, load, [&world](const Pose&) { return Vec3(-world.surface_under_tool().normal_RB); },
        options);
    const auto robust = identify_friction_robust(samples, load);
    const auto paper = identify_friction_paper(samples, load);
    std::printf("sim mu %.2f: robust %.4f ± %.4f (%zu of %zu sliding rows), paper %.4f; %zu rows\n", mu, robust.mu_k,
                robust.mu_k_std, robust.rows_used, robust.sliding_rows, paper.mu_k, samples.samples.size());
    EXPECT_NEAR(robust.mu_k, mu, 0.02);
    EXPECT_NEAR(paper.mu_k, mu, 0.02);
    // The dwell rows are static and excluded; the slides are not.
    EXPECT_LT(robust.sliding_rows, samples.samples.size());
    EXPECT_GT(robust.sliding_rows, samples.samples.size() / 2);
    EXPECT_LT(world.tool_normal_angle_rad(), 0.05);
  }
}

}  // namespace
}  // namespace hrcscan::identification
