#include "sim/physics_engine.hpp"

#include "core/io/input_error.hpp"
#include "sim/arm_physics.hpp"
#ifdef HRCSCAN_HAVE_MUJOCO
#include "sim/mujoco_physics.hpp"
#endif

namespace hrcscan::sim {

const char* engine_name(PhysicsEngineKind kind) { return kind == PhysicsEngineKind::kMujoco ? "mujoco" : "bullet"; }

PhysicsEngineKind parse_engine_kind(const std::string& text, const std::string& where) {
  if (text == "bullet") return PhysicsEngineKind::kBullet;
  if (text == "mujoco") return PhysicsEngineKind::kMujoco;
  throw InputError(where, "expected bullet or mujoco, got '" + text + "'");
}

bool mujoco_available() {
#ifdef HRCSCAN_HAVE_MUJOCO
  return true;
#else
  return false;
#endif
}

Vec3 PhysicsEngine::tip_center_RB() const {
  const Pose p = probe_pose_RB();
  return p.p + p.q * model().tip_center_in_probe;
}

Pose PhysicsEngine::tcp_pose_RB() const {
  const Pose p = probe_pose_RB();
  Pose out;
  out.p = p.p + p.q * model().tcp_in_probe.p;
  out.q = (p.q * model().tcp_in_probe.q).normalized();
  return out;
}

std::unique_ptr<PhysicsEngine> make_physics_engine(PhysicsEngineKind kind, const ArmModel& model,
                                                   const Phantom* phantom, const PhysicsOptions& options) {
  if (kind == PhysicsEngineKind::kMujoco) {
#ifdef HRCSCAN_HAVE_MUJOCO
    return std::make_unique<MujocoPhysics>(model, phantom, options);
#else
    throw InputError("--engine", "mujoco: this build has no MuJoCo (install libmujoco-dev and reconfigure)");
#endif
  }
  return std::make_unique<ArmPhysics>(model, phantom, options);
}

}  // namespace hrcscan::sim
