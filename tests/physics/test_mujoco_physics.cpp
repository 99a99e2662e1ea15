// The second engine and the Hertz law: the solref/solimp mapping against its
// closed form, Hertz's force against a hand-computed value, the phantom file's
// contact_law, the generated MJCF, and (where MuJoCo is built) the MuJoCo scene
// against gravity on the sensor, its contact rows against the mapping's
// assumptions, and a Session on it being deterministic.

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>

#include "core/io/input_error.hpp"
#include "sim/mujoco_scene.hpp"
#include "sim/phantom.hpp"
#include "sim/phantom_file.hpp"
#include "sim/physics_engine.hpp"
#include "sim/world.hpp"
#ifdef HRCSCAN_HAVE_MUJOCO_TESTS
#include "sim/mujoco_physics.hpp"
#endif

namespace hrcscan::sim {
namespace {

TEST(Hertz, ForceIsTheClosedForm) {
  // 4/3 · 60 kPa · √0.015 m · (0.004 m)^1.5, by hand: 80000 · 0.1224745 · 2.529822e-4 = 2.478709 N.
  EXPECT_NEAR(hertz_force_n(60e3, 0.015, 0.004), 2.478709, 1e-6);
  EXPECT_EQ(hertz_force_n(60e3, 0.015, 0.0), 0.0);
  EXPECT_EQ(hertz_force_n(60e3, 0.015, -0.001), 0.0);
  // δ^{3/2}: doubling the depth multiplies the force by 2√2.
  EXPECT_NEAR(hertz_force_n(60e3, 0.015, 0.008) / hertz_force_n(60e3, 0.015, 0.004), 2.0 * std::sqrt(2.0), 1e-12);
}

TEST(Hertz, SecantStiffnessTimesDepthIsTheForce) {
  PhantomSpec s;
  s.contact_law = ContactLaw::kHertz;
  s.elastic_modulus_pa = 60e3;
  const Phantom p(s, 0);
  for (double d : {0.001, 0.004, 0.009})
    EXPECT_NEAR(p.contact_stiffness_PH(0.01, 0.02, d, 0.015) * d, hertz_force_n(60e3, 0.015, d), 1e-12);
  // The stiffness pattern multiplies E* as it multiplies k_0.
  s.stiffness_variation = 0.3;
  const Phantom q(s, 0, 2.0);
  const double pattern = q.stiffness_PH(0.03, 0.02) / s.stiffness_n_per_m;
  EXPECT_NEAR(q.contact_stiffness_PH(0.03, 0.02, 0.004, 0.015) * 0.004, pattern * hertz_force_n(60e3, 0.015, 0.004),
              1e-12);
}

TEST(Hertz, LinearLawIsBitForBitTheStiffness) {
  PhantomSpec s = load_shipped_phantom("belly");
  const Phantom p(s, 7, 1.3);
  for (double u : {-0.05, 0.0, 0.07}) {
    const double a = p.contact_stiffness_PH(u, 0.03, 0.006, 0.015), b = p.stiffness_PH(u, 0.03);
    EXPECT_EQ(std::memcmp(&a, &b, sizeof a), 0);
  }
}

std::string phantom_error(const std::string& contact) {
  const std::string yaml =
      "name: t\npose: {position_m: [0.4, 0.1, 0.1]}\nskin: {half_length_u_m: 0.1, half_length_v_m: 0.1}\n"
      "contact: " +
      contact + "\n";
  try {
    parse_phantom_spec(yaml, "p.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(PhantomFile, ContactLaw) {
  const PhantomSpec h = parse_phantom_spec(
      "name: t\npose: {position_m: [0.4, 0.1, 0.1]}\nskin: {half_length_u_m: 0.1, half_length_v_m: 0.1}\n"
      "contact: {contact_law: hertz, elastic_modulus_pa: 50000, damping_ns_per_m: 20, friction_mu: 0.6}\n",
      "p.yaml");
  EXPECT_EQ(h.contact_law, ContactLaw::kHertz);
  EXPECT_EQ(h.elastic_modulus_pa, 50000.0);
  EXPECT_EQ(load_shipped_phantom("belly").contact_law, ContactLaw::kLinear);
  const std::string bad =
      phantom_error("{contact_law: maxwell, stiffness_n_per_m: 600, damping_ns_per_m: 2, friction_mu: 0.6}");
  EXPECT_NE(bad.find("p.yaml"), std::string::npos) << bad;
  EXPECT_NE(bad.find("contact_law"), std::string::npos) << bad;
  EXPECT_NE(bad.find("maxwell"), std::string::npos) << bad;
  EXPECT_NE(phantom_error("{contact_law: hertz, stiffness_n_per_m: 600, elastic_modulus_pa: 5e4, damping_ns_per_m: 2, "
                          "friction_mu: 0.6}")
                .find("stiffness_n_per_m"),
            std::string::npos);
  EXPECT_NE(phantom_error("{contact_law: hertz, damping_ns_per_m: 2, friction_mu: 0.6}").find("elastic_modulus_pa"),
            std::string::npos);
  EXPECT_NE(phantom_error("{elastic_modulus_pa: 5e4, stiffness_n_per_m: 600, damping_ns_per_m: 2, friction_mu: 0.6}")
                .find("elastic_modulus_pa"),
            std::string::npos);
}

TEST(MujocoMapping, StaticAndViscousForcesAreTheContactLaw) {
  // MuJoCo 2.2.2, direct mode with constant impedance d: K = k_s/d², B = b_s/d,
  // R = (1 − d)/d·Â; an active contact at rest or in steady motion has R·f = aref
  // = K·d·δ + B·δ̇. Written out here from those definitions, not from the mapping.
  const double k = 750.0, c = 40.0, inv_w = 2.7;
  for (double d : {0.05, 0.2, 0.6}) {
    const SoftContactParams p = mujoco_soft_contact(k, c, inv_w, d);
    EXPECT_EQ(p.solimp[0], d);
    EXPECT_EQ(p.solimp[1], d);
    EXPECT_LT(p.solref[0], 0.0);
    EXPECT_LT(p.solref[1], 0.0);
    const double K = -p.solref[0] / (d * d), B = -p.solref[1] / d, R = (1.0 - d) / d * inv_w;
    const double delta = 0.006, rate = 0.01;
    EXPECT_NEAR((K * d * delta + B * rate) / R, k * delta + c * rate, 1e-9);
  }
}

TEST(MujocoMapping, ImpedanceIsTheSmallestWithTheDampingReferenceInOneStep) {
  const double dt = 0.001;
  for (double c : {0.0, 40.0, 66.0, 1000.0}) {
    const double inv_w = 3.0;
    const double d = mujoco_contact_impedance(c, inv_w, dt);
    EXPECT_GE(d, 0.05);
    EXPECT_LE(d, 0.9);
    const SoftContactParams p = mujoco_soft_contact(600.0, c, inv_w, d);
    const double B = -p.solref[1] / d;
    if (d < 0.9) {
      EXPECT_LE(B * dt, 0.5 + 1e-12) << c;
    }
    if (d > 0.05 && d < 0.9) {
      EXPECT_NEAR(B * dt, 0.5, 1e-12) << c;  // the smallest d with the damping reference within one step
    }
  }
}

TEST(MujocoScene, MjcfIsBuiltFromTheArmModel) {
  const ArmModel model = load_arm_model(shipped_data_dir() / "robots" / "elite_ec66.urdf");
  const Phantom belly(load_shipped_phantom("belly"), 3);
  const SkinHeightField skin = sample_skin(belly, 0.01);
  EXPECT_EQ(skin.ncol, 33);  // 0.32 m at 10 mm
  EXPECT_EQ(skin.nrow, 25);  // 0.24 m
  // A sample is the analytic height at its grid point, normalised over [z_min, z_max].
  const double u = (2.0 * 5 / (skin.ncol - 1) - 1.0) * skin.half_u_m,
               v = (2.0 * 7 / (skin.nrow - 1) - 1.0) * skin.half_v_m;
  EXPECT_NEAR(skin.z_min_m + skin.elevation[7 * skin.ncol + 5] * (skin.z_max_m - skin.z_min_m), belly.height_PH(u, v),
              1e-8);
  const std::string x = make_mujoco_mjcf(model, &belly, &skin, MujocoSceneOptions{});
  for (int i = 0; i < 6; ++i) {
    const std::string joint = "<joint name=\"" + model.bodies[i].joint_name + "\" type=\"hinge\"";
    EXPECT_NE(x.find(joint), std::string::npos) << joint;
    EXPECT_NE(x.find("<motor joint=\"" + model.bodies[i].joint_name + "\""), std::string::npos);
  }
  EXPECT_NE(x.find("type=\"hfield\""), std::string::npos);
  EXPECT_NE(x.find("name=\"tip\" type=\"sphere\" size=\"0.014999999999999999\""), std::string::npos);
  EXPECT_NE(x.find("<force name=\"ft_force\" site=\"ft_sensor\"/>"), std::string::npos);
  EXPECT_NE(x.find("impratio=\"0.01\" noslip_iterations=\"20\""), std::string::npos);
  EXPECT_EQ(make_mujoco_mjcf(model, nullptr, nullptr, MujocoSceneOptions{}).find("hfield"), std::string::npos);
}

TEST(PhysicsEngine, EngineNames) {
  EXPECT_EQ(parse_engine_kind("bullet"), PhysicsEngineKind::kBullet);
  EXPECT_EQ(parse_engine_kind("mujoco"), PhysicsEngineKind::kMujoco);
  try {
    parse_engine_kind("ode");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--engine"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("ode"), std::string::npos);
  }
}

#ifdef HRCSCAN_HAVE_MUJOCO_TESTS
ArmModel ec66() { return load_arm_model(shipped_data_dir() / "robots" / "elite_ec66.urdf"); }

TEST(MujocoPhysics, SensorReadsTheLoadsWeightAtRest) {
  const ArmModel model = ec66();
  MujocoPhysics arm(model, nullptr, PhysicsOptions{});
  for (int k = 0; k < 500; ++k) arm.step();
  const Pose probe = arm.probe_pose_RB();
  const Mat3 R_RB_SS = probe.q.toRotationMatrix() * model.R_probe_SS();
  const double mg = model.load_mass_kg() * 9.81;
  const Vec3 expected = R_RB_SS.transpose() * Vec3(0, 0, -mg);
  EXPECT_LT((arm.sensor_wrench_SS().force - expected).norm(), 1e-3 * mg);
  const Vec3 t_expected = model.load_com_SS().cross(expected);
  EXPECT_LT((arm.sensor_wrench_SS().torque - t_expected).norm(), 1e-3 * mg * model.load_com_SS().norm());
  EXPECT_LT((arm.q() - model.home_q).cwiseAbs().maxCoeff(), 1e-4);  // the servos hold the arm
}

TEST(MujocoPhysics, ContactRowsAreWhatTheMappingAssumes) {
  const ArmModel model = ec66();
  PhantomSpec s;
  s.position_RB = Vec3(0.45, 0.12152, 0.35 + 0.004);  // the skin 4 mm above the home tcp: pressed 4 mm
  s.half_length_u_m = s.half_length_v_m = 0.2;
  s.stiffness_n_per_m = 1000.0;
  s.damping_ns_per_m = 40.0;
  const Phantom flat(s, 0);
  MujocoPhysics arm(model, &flat, PhysicsOptions{});
  for (int k = 0; k < 50; ++k) arm.step();
  const auto d = arm.diagnostics();
  ASSERT_GT(d.raw_contacts, 1);           // MuJoCo's height field makes one contact per prism ...
  ASSERT_TRUE(arm.contact().in_contact);  // ... of which one is kept
  EXPECT_EQ(d.truncated_steps, 0);
  EXPECT_NEAR(d.efc_diag_approx, d.inv_weight, 1e-12 * d.inv_weight);                      // Â = body_invweight0
  EXPECT_NEAR(d.efc_R, (1.0 - d.impedance) / d.impedance * d.inv_weight, 1e-9 * d.efc_R);  // R = (1 − d)/d·Â
  EXPECT_EQ(d.impratio, kMujocoImpratio);
  EXPECT_NEAR(d.efc_R_friction, d.efc_R / d.impratio, 1e-9 * d.efc_R / d.impratio);  // friction: R/impratio
  // The normal is MuJoCo's (MPR against a prism of the height field): within 2° of the flat skin's.
  EXPECT_GT(arm.contact().normal_RB.z(), std::cos(2.0 * 3.14159265358979 / 180.0));
}

TEST(MujocoPhysics, WorldSessionIsDeterministicAndPresses) {
  auto run = [](std::uint64_t seed) {
    WorldConfig wc = make_world_config("belly", "volunteer_a", ScanMode::kHybrid, seed);
    wc.engine = PhysicsEngineKind::kMujoco;
    wc.start_height_m = 0.003;
    World world(wc);
    ControllerConfig cc;
    Parameters p;
    p.load.gravity_n = world.arm().load_mass_kg() * 9.81;
    p.load.com_SS = world.arm().load_com_SS();
    p.load.force_bias_SS = wc.ft.force_bias_n;
    p.load.torque_bias_SS = wc.ft.torque_bias_nm;
    HybridController controller(cc, p);
    world.run_ticks(controller, 100);
    return std::make_pair(world.true_tcp_pose_RB().p, world.last_tick_truth().normal_force_n);
  };
  const auto a = run(4), b = run(4), c = run(5);
  EXPECT_EQ(a.first, b.first);
  EXPECT_EQ(a.second, b.second);
  EXPECT_NE(a.first, c.first);
  EXPECT_GT(a.second, 0.5);  // in contact after 2 s
}
#else
TEST(MujocoPhysics, NotBuiltSaysSo) {
  EXPECT_FALSE(mujoco_available());
  const ArmModel model = load_arm_model(shipped_data_dir() / "robots" / "elite_ec66.urdf");
  EXPECT_THROW(make_physics_engine(PhysicsEngineKind::kMujoco, model, nullptr, PhysicsOptions{}), InputError);
}
#endif

}  // namespace
}  // namespace hrcscan::sim
