#include "sim/mujoco_physics.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include <Eigen/LU>

#include "core/io/input_error.hpp"
#include "sim/mujoco_scene.hpp"

namespace hrcscan::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr const char* kSceneFile = "hrcscan_scene.xml";

mjModel* compile(const std::string& mjcf, const std::string& source) {
  // mjVFS holds 2000 file names of 1000 characters: on the heap.
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  if (mj_makeEmptyFileVFS(vfs.get(), kSceneFile, static_cast<int>(mjcf.size())) != 0)
    throw InputError(source, "MuJoCo: cannot make the scene file in its virtual file system");
  const int i = mj_findFileVFS(vfs.get(), kSceneFile);
  std::memcpy(vfs->filedata[i], mjcf.data(), mjcf.size());
  char error[1000] = "";
  mjModel* m = mj_loadXML(kSceneFile, vfs.get(), error, sizeof error);
  mj_deleteVFS(vfs.get());
  if (!m) throw InputError(source, std::string("MuJoCo rejected the generated scene: ") + error);
  return m;
}

int id_of(const mjModel* m, int type, const char* name, const std::string& source) {
  const int id = mj_name2id(m, type, name);
  if (id < 0) throw InputError(source, std::string("MuJoCo scene has no '") + name + "'");
  return id;
}

Vec3 v3(const mjtNum* p) { return Vec3(p[0], p[1], p[2]); }

}  // namespace

struct MujocoPhysics::Impl {
  ArmModel model;
  const Phantom* phantom;
  PhysicsOptions options;
  std::unique_ptr<mjModel, void (*)(mjModel*)> model_owner{nullptr, mj_deleteModel};
  std::unique_ptr<mjData, void (*)(mjData*)> data_owner{nullptr, mj_deleteData};
  mjModel* m = nullptr;  // model_owner's
  mjData* d = nullptr;   // data_owner's
  int probe_body = -1, tip_geom = -1, skin_geom = -1;
  int force_adr = 0, torque_adr = 0;
  int qpos_adr[6] = {}, dof_adr[6] = {};
  double inv_weight = 0.0, impedance = 0.0;
  double omega = 0.0;
  JointVector lower, upper, vmax;
  JointVector q_target = JointVector::Zero(), qd_target = JointVector::Zero();
  JointVector integral = JointVector::Zero();
  ContactDiagnostics diag;
  // Per-step scratch (no allocation in step()).
  mjtNum full_m[36] = {};

  Impl(const ArmModel& mdl, const Phantom* p, const PhysicsOptions& o) : model(mdl), phantom(p), options(o) {
    MujocoSceneOptions so;
    so.dt_s = options.dt_s;
    so.gravity_m_s2 = options.gravity_m_s2;
    SkinHeightField skin;
    if (phantom) skin = sample_skin(*phantom, so.hfield_cell_m);
    model_owner.reset(compile(make_mujoco_mjcf(model, phantom, phantom ? &skin : nullptr, so), model.source));
    m = model_owner.get();
    if (m->nv != 6 || m->nu != 6) throw InputError(model.source, "MuJoCo scene: expected 6 joints and 6 motors");
    probe_body = id_of(m, mjOBJ_BODY, kMjProbeBody, model.source);
    tip_geom = id_of(m, mjOBJ_GEOM, kMjTipGeom, model.source);
    force_adr = m->sensor_adr[id_of(m, mjOBJ_SENSOR, kMjForceSensor, model.source)];
    torque_adr = m->sensor_adr[id_of(m, mjOBJ_SENSOR, kMjTorqueSensor, model.source)];
    if (phantom) {
      skin_geom = id_of(m, mjOBJ_GEOM, kMjSkinGeom, model.source);
      const int h = m->geom_dataid[skin_geom];
      std::copy(skin.elevation.begin(), skin.elevation.end(), m->hfield_data + m->hfield_adr[h]);
    }
    for (int i = 0; i < 6; ++i) {
      const ArmBody& b = model.bodies[i];
      const int j = id_of(m, mjOBJ_JOINT, b.joint_name.c_str(), model.source);
      qpos_adr[i] = m->jnt_qposadr[j];
      dof_adr[i] = m->jnt_dofadr[j];
      lower[i] = b.lower_rad;
      upper[i] = b.upper_rad;
      vmax[i] = b.velocity_rad_s;
    }
    // The contact mapping (sim/mujoco_scene.hpp): Â and d of this model.
    inv_weight = m->body_invweight0[2 * probe_body];
    impedance = mujoco_contact_impedance(phantom ? phantom->damping_ns_per_m() : 0.0, inv_weight, options.dt_s);

    diag.inv_weight = inv_weight;
    diag.impedance = impedance;
    diag.impratio = m->opt.impratio;
    omega = 2.0 * kPi * options.servo_frequency_hz;
    data_owner.reset(mj_makeData(m));
    d = data_owner.get();
  }

  double joint_pos(int i) const { return d->qpos[qpos_adr[i]]; }
  double joint_vel(int i) const { return d->qvel[dof_adr[i]]; }

  /// Of MuJoCo's height-field contacts of the tip, keeps the deepest with the
  /// phantom's contact parameters at its point, and rebuilds the constraints.
  void select_contact() {
    diag.raw_contacts = d->ncon;
    if (d->ncon == 0) return;
    if (d->ncon >= mjMAXCONPAIR) ++diag.truncated_steps;
    int best = -1;
    for (int i = 0; i < d->ncon; ++i) {
      const mjContact& c = d->contact[i];
      const bool pair = (c.geom1 == tip_geom && c.geom2 == skin_geom) || (c.geom2 == tip_geom && c.geom1 == skin_geom);
      if (pair && (best < 0 || c.dist < d->contact[best].dist)) best = i;
    }
    if (best >= 0) {
      mjContact c = d->contact[best];
      // The skin point: the contact point is midway between the two surfaces.
      const double sign = c.geom1 == skin_geom ? 1.0 : -1.0;  // the frame's normal points from geom1 to geom2
      const Vec3 n_out = sign * v3(c.frame);
      const Vec3 skin_RB = v3(c.pos) - 0.5 * c.dist * n_out;
      const Vec3 foot_PH = phantom->to_PH(skin_RB);
      const double k =
          std::max(1e-6, phantom->contact_stiffness_PH(foot_PH.x(), foot_PH.y(), -c.dist, model.tip_radius_m));
      const SoftContactParams p = mujoco_soft_contact(k, phantom->damping_ns_per_m(), inv_weight, impedance);
      std::copy(p.solref, p.solref + mjNREF, c.solref);
      std::copy(p.solimp, p.solimp + mjNIMP, c.solimp);
      const double mu = phantom->friction_mu();
      c.friction[0] = c.friction[1] = mu;
      c.friction[2] = c.friction[3] = c.friction[4] = 0.0;
      c.dim = mu > 0.0 ? 3 : 1;  // a zero-μ cone of dimension 3 carries no force in MuJoCo 2.2.2
      d->contact[0] = c;
      d->ncon = 1;
    } else {
      d->ncon = 0;
    }
    mj_makeConstraint(m, d);
    mj_projectConstraint(m, d);
    mj_referenceConstraint(m, d);
  }

  /// The servo law of PhysicsOptions as a computed torque from MuJoCo's M and
  /// bias, within the efforts as Bullet's servo rows are: a joint whose torque
  /// would exceed its effort gets the effort, and the others still reach their
  /// accelerations against what it then does (the box-constrained solution of
  /// M·q̈ = τ − b, by active sets: the joint furthest over first, one per pass).
  void servo_torques() {
    const double w = omega, z = options.servo_damping_ratio, dt = options.dt_s;
    Eigen::Matrix<double, 6, 1> a, b, tau_out, effort;
    for (int i = 0; i < 6; ++i) {
      const double qi = joint_pos(i), vi = joint_vel(i);
      double ai = w * w * (q_target[i] + integral[i] - qi) + 2.0 * z * w * (qd_target[i] - vi);
      const double v_next = std::clamp(vi + ai * dt, -vmax[i], vmax[i]);
      a[i] = (v_next - vi) / dt;
      b[i] = d->qfrc_bias[dof_adr[i]];
      effort[i] = model.bodies[i].effort_nm;
    }
    mj_fullM(m, full_m, d->qM);
    Eigen::Matrix<double, 6, 6> M;
    for (int r = 0; r < 6; ++r)
      for (int c = 0; c < 6; ++c) M(r, c) = full_m[6 * dof_adr[r] + dof_adr[c]];
    bool saturated[6] = {false, false, false, false, false, false};
    for (int pass = 0; pass <= 6; ++pass) {
      // Saturated joints: τ fixed at the effort, acceleration free; the others: acceleration fixed.
      Eigen::Matrix<double, 6, 6> S = Eigen::Matrix<double, 6, 6>::Identity();
      Eigen::Matrix<double, 6, 1> rhs;
      // Unknown x_i = a_i (saturated) or τ_i (free); M·a − τ = −b row by row.
      for (int r = 0; r < 6; ++r) {
        rhs[r] = -b[r];
        for (int c = 0; c < 6; ++c) {
          if (saturated[c])
            S(r, c) = M(r, c);
          else {
            S(r, c) = c == r ? -1.0 : 0.0;
            rhs[r] -= M(r, c) * a[c];
          }
        }
        if (saturated[r]) rhs[r] += tau_out[r];
      }
      const Eigen::Matrix<double, 6, 1> x = S.partialPivLu().solve(rhs);
      // Saturate the joint furthest over its effort, then solve again: another joint's
      // excess may have come from the acceleration that joint can no longer have.
      int worst = -1;
      double worst_ratio = 1.0;
      for (int i = 0; i < 6; ++i) {
        if (saturated[i]) continue;
        tau_out[i] = x[i];
        const double ratio = std::abs(x[i]) / effort[i];
        if (ratio > worst_ratio) {
          worst_ratio = ratio;
          worst = i;
        }
      }
      if (worst < 0) break;
      saturated[worst] = true;
      tau_out[worst] = std::clamp(x[worst], -effort[worst], effort[worst]);
    }
    for (int i = 0; i < 6; ++i) tau_out[i] = std::clamp(tau_out[i], -effort[i], effort[i]);
    // Motor i drives joint i (the MJCF lists them in joint order).
    for (int i = 0; i < 6; ++i) d->ctrl[i] = tau_out[i];
  }

  void record_diagnostics() {
    diag.efc_diag_approx = diag.efc_R = diag.efc_R_friction = 0.0;
    if (d->ncon == 1 && d->contact[0].efc_address >= 0) {
      const int a = d->contact[0].efc_address;
      diag.efc_diag_approx = d->efc_diagApprox[a];
      diag.efc_R = d->efc_R[a];
      diag.efc_R_friction = d->efc_R[a + 1];
    }
  }
};

MujocoPhysics::MujocoPhysics(const ArmModel& model, const Phantom* phantom, const PhysicsOptions& options)
    : impl_(std::make_unique<Impl>(model, phantom, options)) {
  reset(impl_->model.home_q);
}

MujocoPhysics::~MujocoPhysics() = default;

void MujocoPhysics::reset(const JointVector& q) {
  Impl& s = *impl_;
  mj_resetData(s.m, s.d);
  for (int i = 0; i < 6; ++i) s.d->qpos[s.qpos_adr[i]] = q[i];
  mj_forward(s.m, s.d);
  s.integral.setZero();
  set_motor_targets(q, JointVector::Zero());
}

void MujocoPhysics::set_motor_targets(const JointVector& q, const JointVector& qd) {
  Impl& s = *impl_;
  for (int i = 0; i < 6; ++i) s.q_target[i] = std::clamp(q[i], s.lower[i], s.upper[i]);
  s.qd_target = qd;
}

void MujocoPhysics::step() {
  Impl& s = *impl_;
  const double dt = s.options.dt_s;
  if (s.options.servo_integral_time_s > 0.0) {
    constexpr double kLimit = 0.005;  // as the Bullet servo's anti-windup
    for (int i = 0; i < 6; ++i)
      s.integral[i] = std::clamp(
          s.integral[i] + dt / s.options.servo_integral_time_s * (s.q_target[i] - s.joint_pos(i)), -kLimit, kLimit);
  }
  mj_step1(s.m, s.d);
  if (s.phantom) s.select_contact();
  s.servo_torques();
  mj_step2(s.m, s.d);
  s.record_diagnostics();
  mj_kinematics(s.m, s.d);  // the bodies at the integrated joints, as Bullet reports them after its step
}

JointVector MujocoPhysics::q() const {
  JointVector q;
  for (int i = 0; i < 6; ++i) q[i] = impl_->joint_pos(i);
  return q;
}

JointVector MujocoPhysics::qd() const {
  JointVector v;
  for (int i = 0; i < 6; ++i) v[i] = impl_->joint_vel(i);
  return v;
}

JointVector MujocoPhysics::motor_torques() const {
  JointVector t;
  for (int i = 0; i < 6; ++i) t[i] = impl_->d->actuator_force[i];
  return t;
}

Wrench MujocoPhysics::sensor_wrench_SS() const {
  // MuJoCo's force/torque sensors: the parent's wrench on the probe at the site, in site (SS) axes.
  const Impl& s = *impl_;
  Wrench w;
  w.force = -v3(s.d->sensordata + s.force_adr);
  w.torque = -v3(s.d->sensordata + s.torque_adr);
  return w;
}

ContactState MujocoPhysics::contact() const {
  const Impl& s = *impl_;
  ContactState c;
  if (!s.phantom || s.d->ncon != 1 || s.d->contact[0].efc_address < 0) return c;
  const mjContact& con = s.d->contact[0];
  mjtNum f[6];
  mj_contactForce(s.m, s.d, 0, f);
  // The contact frame's normal points from geom1 to geom2; f is geom1's force on geom2 in that frame.
  const double sign = con.geom2 == s.tip_geom ? 1.0 : -1.0;
  const Vec3 n = v3(con.frame), t1 = v3(con.frame + 3), t2 = v3(con.frame + 6);
  c.in_contact = true;
  c.normal_RB = sign * n;
  c.point_RB = v3(con.pos) - 0.5 * con.dist * c.normal_RB;
  c.penetration_m = std::max(0.0, -con.dist);
  c.normal_force_n = f[0];
  c.tangential_force_RB = sign * (f[1] * t1 + f[2] * t2);
  return c;
}

Pose MujocoPhysics::probe_pose_RB() const {
  const Impl& s = *impl_;
  const mjtNum* p = s.d->xpos + 3 * s.probe_body;
  const mjtNum* q = s.d->xquat + 4 * s.probe_body;
  Pose out;
  out.p = Vec3(p[0], p[1], p[2]);
  out.q = Quat(q[0], q[1], q[2], q[3]).normalized();
  return out;
}

const ArmModel& MujocoPhysics::model() const { return impl_->model; }
double MujocoPhysics::dt() const { return impl_->options.dt_s; }

MujocoPhysics::ContactDiagnostics MujocoPhysics::diagnostics() const { return impl_->diag; }

double MujocoPhysics::skin_height_RB(double x, double y) const {
  const Impl& s = *impl_;
  if (s.skin_geom < 0) return std::numeric_limits<double>::quiet_NaN();
  const double top = 10.0;
  const mjtNum pnt[3] = {x, y, top}, dir[3] = {0, 0, -1};
  const mjtNum t = mj_rayHfield(s.m, s.d, s.skin_geom, pnt, dir);
  return t < 0 ? std::numeric_limits<double>::quiet_NaN() : top - t;
}

}  // namespace hrcscan::sim
