// Each check of `hrcscan verify-physics` must pass on the shipped arm.

#include <gtest/gtest.h>

#include "core/io/input_error.hpp"
#include "sim/physics_checks.hpp"
#include "sim/physics_engine.hpp"

namespace hrcscan::sim {
namespace {

void expect_pass(const std::string& name) {
  const CheckResult r = run_physics_check(name);
  EXPECT_EQ(r.name, name);
  EXPECT_TRUE(r.pass) << name << ": measured " << r.measured << ", expected " << r.expected << " ± " << r.tolerance
                      << " — " << r.detail;
}

TEST(PhysicsChecks, HookeContact) { expect_pass("hooke_contact"); }
TEST(PhysicsChecks, CoulombFriction) { expect_pass("coulomb_friction"); }
TEST(PhysicsChecks, FtGravity) { expect_pass("ft_gravity"); }
TEST(PhysicsChecks, TimestepConvergence) { expect_pass("timestep_convergence"); }
TEST(PhysicsChecks, Determinism) { expect_pass("determinism"); }
TEST(PhysicsChecks, IkRoundtrip) { expect_pass("ik_roundtrip"); }
TEST(PhysicsChecks, MotorTracking) { expect_pass("motor_tracking"); }

TEST(PhysicsChecks, CrossHertzBullet) { expect_pass("cross_hertz_bullet"); }
// The MuJoCo cross checks where MuJoCo is built (issue 25's target: >= 3 of them).
TEST(PhysicsChecks, CrossMujoco) {
  if (!mujoco_available()) GTEST_SKIP() << "built without MuJoCo";
  int n = 0;
  for (const auto& name : physics_check_names())
    if (name.rfind("cross_mujoco_", 0) == 0 || name == "cross_hertz_mujoco") {
      expect_pass(name);
      ++n;
    }
  EXPECT_GE(n, 4);
}

TEST(PhysicsChecks, NamesInOrderAndUnknownRejected) {
  const auto& names = physics_check_names();
  ASSERT_EQ(names.size(), mujoco_available() ? 15u : 8u);
  EXPECT_EQ(names.front(), "hooke_contact");
  EXPECT_THROW(run_physics_check("no_such_check"), InputError);
}

}  // namespace
}  // namespace hrcscan::sim
