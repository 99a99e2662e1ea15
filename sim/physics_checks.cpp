#include "sim/physics_checks.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <random>
#include <sstream>

#include "core/control/hybrid_controller.hpp"
#include "core/io/input_error.hpp"
#include "core/robot/kinematics.hpp"
#include "sim/arm_physics.hpp"
#ifdef HRCSCAN_HAVE_MUJOCO
#include "sim/mujoco_physics.hpp"
#endif
#include "sim/ft_sensor_model.hpp"
#include "sim/phantom_file.hpp"
#include "sim/world.hpp"

namespace hrcscan::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kG = 9.81;

std::filesystem::path resolve(const std::filesystem::path& urdf) {
  return urdf.empty() ? shipped_data_dir() / "robots" / "elite_ec66.urdf" : urdf;
}

std::string fmt(double v, int digits = 6) {
  std::ostringstream s;
  s.precision(digits);
  s << v;
  return s.str();
}

CheckResult row(const std::string& name, double measured, double expected, double tolerance, const std::string& detail,
                bool extra_ok = true) {
  CheckResult r{name, measured, expected, tolerance, false, detail};
  r.pass = extra_ok && std::isfinite(measured) && std::abs(measured - expected) <= tolerance;
  return r;
}

/// A flat, uniform skin at height z (RB), no pose uncertainty.
PhantomSpec flat_skin(const Vec3& centre, double k, double damping, double mu) {
  PhantomSpec s;
  s.name = "flat";
  s.position_RB = centre;
  s.half_length_u_m = 0.3;
  s.half_length_v_m = 0.3;
  s.stiffness_n_per_m = k;
  s.damping_ns_per_m = damping;
  s.friction_mu = mu;
  return s;
}

/// Drives the TCP along a path with the IK at every physics step (a test rig,
/// not the World's 20 ms interpolation), calling `each` after every step.
class TcpDriver {
 public:
  TcpDriver(PhysicsEngine& arm, const SerialChain& chain) : arm_(arm), chain_(chain), ws_(chain), q_(6), out_(6) {
    const JointVector q = arm.q();
    for (int i = 0; i < 6; ++i) q_[i] = q[i];
  }
  /// Follows path(t) for `duration` seconds; false if an IK failed.
  bool follow(const std::function<Pose(double)>& path, double duration, const std::function<void(double)>& each) {
    const double dt = arm_.dt();
    const long n = std::lround(duration / dt);
    for (long k = 1; k <= n; ++k) {
      const double t = k * dt;
      if (!chain_.ik(ws_, path(t), q_, out_)) return false;
      JointVector q, qd;
      for (int i = 0; i < 6; ++i) {
        q[i] = out_[i];
        qd[i] = (out_[i] - q_[i]) / dt;
      }
      q_ = out_;
      arm_.set_motor_targets(q, qd);
      arm_.step();
      if (each) each(t);
    }
    return true;
  }

 private:
  PhysicsEngine& arm_;
  const SerialChain& chain_;
  ChainWorkspace ws_;
  Eigen::VectorXd q_, out_;
};

Pose lerp_pose(const Pose& a, const Pose& b, double s) {
  s = std::clamp(s, 0.0, 1.0);
  s = s * s * (3.0 - 2.0 * s);
  Pose p;
  p.p = a.p + s * (b.p - a.p);
  p.q = a.q.slerp(s, b.q);
  return p;
}

/// The contact force on the tool in RB from the sensor's wrench: the reading
/// minus the load's weight (the load mass is the URDF's, not the simulation's).
Vec3 contact_from_sensor(const PhysicsEngine& arm) {
  const Pose probe = arm.probe_pose_RB();
  const Mat3 R_RB_SS = probe.q.toRotationMatrix() * arm.model().R_probe_SS();
  return R_RB_SS * arm.sensor_wrench_SS().force - Vec3(0, 0, -arm.model().load_mass_kg() * kG);
}

struct Rig {
  ArmModel model;
  SerialChain chain;
  Pose home;
};

Rig make_rig(const std::filesystem::path& urdf) {
  Rig r{load_arm_model(urdf), SerialChain::from_urdf_file(urdf, "", "tcp"), Pose()};
  Eigen::VectorXd q(6);
  for (int i = 0; i < 6; ++i) q[i] = r.model.home_q[i];
  ChainWorkspace ws(r.chain);
  r.home = r.chain.fk(ws, q);
  return r;
}

// ---- hooke_contact ----------------------------------------------------------
struct PressResult {
  bool ok = false;
  double depth_m[3] = {}, force_n[3] = {};
  double k_mean = 0.0, worst_k_dev = 0.0;
  std::string detail;
};

/// Static presses on a flat skin at three depths on `engine`: F_n (from the F/T
/// sensor) and the sphere's geometric depth at each.
PressResult press(const Rig& rig, PhysicsEngineKind engine, const PhantomSpec& spec, const double (&depths)[3]) {
  const Vec3 skin_top = rig.home.p - Vec3(0, 0, 0.01);  // 10 mm below the tip
  PhantomSpec s = spec;
  s.position_RB = skin_top;
  const Phantom skin(s, 0);
  const auto arm = make_physics_engine(engine, rig.model, &skin, PhysicsOptions{});
  TcpDriver drive(*arm, rig.chain);
  PressResult out;
  Pose from = rig.home;
  for (int i = 0; i < 3; ++i) {
    Pose to = rig.home;
    to.p.z() = skin_top.z() - depths[i];
    if (!drive.follow([&](double t) { return lerp_pose(from, to, t / 0.8); }, 1.5, nullptr)) {
      out.detail = "IK failed";
      return out;
    }
    from = to;
    double f = 0.0, pen = 0.0;
    const int n = 200;
    drive.follow([&](double) { return to; }, n * arm->dt(),
                 [&](double) {
                   double sd = 0.0;
                   const SurfacePoint sp = skin.project_RB(arm->tip_center_RB(), &sd);
                   f += contact_from_sensor(*arm).dot(sp.normal_RB);
                   pen += arm->model().tip_radius_m - sd;  // geometric depth of the sphere
                 });
    out.force_n[i] = f / n;
    out.depth_m[i] = pen / n;
    const double k_eff = out.force_n[i] / out.depth_m[i];
    out.k_mean += k_eff / 3.0;
    out.worst_k_dev = std::max(out.worst_k_dev, std::abs(k_eff - spec.stiffness_n_per_m));
    out.detail += "depth " + fmt(out.depth_m[i] * 1e3, 4) + " mm: F_n " + fmt(out.force_n[i], 5) + " N; ";
  }
  out.ok = true;
  return out;
}

CheckResult hooke_contact(const std::filesystem::path& urdf) {
  const Rig rig = make_rig(urdf);
  const double k = 1000.0;
  const PressResult r =
      press(rig, PhysicsEngineKind::kBullet, flat_skin(Vec3::Zero(), k, 30.0, 0.6), {0.003, 0.006, 0.009});
  if (!r.ok) return row("hooke_contact", NAN, k, 0.02 * k, r.detail);
  return row("hooke_contact", r.k_mean, k, 0.02 * k,
             r.detail + "F_n/depth (N/m) from the F/T sensor, worst deviation " + fmt(r.worst_k_dev, 4) + " N/m",
             r.worst_k_dev <= 0.02 * k);
}

// ---- coulomb_friction -------------------------------------------------------
struct SlideResult {
  bool ok = false;
  double ratio = 0.0, mean_fn = 0.0;
};

/// Sliding at constant speed under a 6 mm press on a flat skin on `engine`:
/// the mean |F_t|/|F_n| from the F/T sensor, past the stick-slip transient.
SlideResult slide(const Rig& rig, PhysicsEngineKind engine, double k, double mu, double speed) {
  const Vec3 skin_top = rig.home.p - Vec3(0, 0, 0.01);
  const Phantom skin(flat_skin(skin_top, k, 30.0, mu), 0);
  const auto arm = make_physics_engine(engine, rig.model, &skin, PhysicsOptions{});
  TcpDriver drive(*arm, rig.chain);
  Pose pressed = rig.home;
  pressed.p.z() = skin_top.z() - 0.006;
  SlideResult out;
  if (!drive.follow([&](double t) { return lerp_pose(rig.home, pressed, t / 0.8); }, 1.2, nullptr)) return out;
  double ratio_sum = 0.0, fn_sum = 0.0;
  long n = 0;
  const Vec3 dir = Vec3(1, 1, 0).normalized();
  out.ok = drive.follow(
      [&](double t) {
        Pose p = pressed;
        p.p += dir * speed * t;
        return p;
      },
      2.0,
      [&](double t) {
        if (t < 0.5) return;  // past the stick-slip transient
        const Vec3 f = contact_from_sensor(*arm);
        const double fn = f.z();
        const double ft = Vec3(f.x(), f.y(), 0).norm();
        ratio_sum += ft / fn;
        fn_sum += fn;
        ++n;
      });
  out.ratio = ratio_sum / n;
  out.mean_fn = fn_sum / n;
  return out;
}

CheckResult coulomb_friction(const std::filesystem::path& urdf) {
  const Rig rig = make_rig(urdf);
  const double k = 1000.0, mu = 0.6, speed = 0.02;
  const SlideResult r = slide(rig, PhysicsEngineKind::kBullet, k, mu, speed);
  if (!r.ok) return row("coulomb_friction", NAN, mu, 0.03 * mu, "IK failed");
  return row("coulomb_friction", r.ratio, mu, 0.03 * mu,
             "|F_t|/|F_n| from the F/T sensor sliding at " + fmt(speed * 1e3, 3) + " mm/s under F_n " +
                 fmt(r.mean_fn, 4) + " N");
}

// ---- ft_gravity -------------------------------------------------------------
CheckResult ft_gravity(const std::filesystem::path& urdf) {
  const Rig rig = make_rig(urdf);
  ArmPhysics arm(rig.model, nullptr, PhysicsOptions{});
  TcpDriver drive(arm, rig.chain);
  FtSensorConfig cfg;  // the default sensor: bias, noise and quantisation on
  FtSensorModel sensor(cfg, 7);
  const double m = rig.model.load_mass_kg();
  const Vec3 c = rig.model.load_com_SS();
  const double mg = m * kG;
  const std::vector<Vec3> turns = {Vec3(0, 0, 0),       Vec3(0.5, 0, 0),       Vec3(0, 0.6, 0),
                                   Vec3(0.4, 0.4, 0.8), Vec3(-0.7, 0.2, -1.0), Vec3(0.2, -0.8, 2.0)};
  Pose from = rig.home;
  double worst_f = 0.0, worst_t = 0.0;
  for (const Vec3& rv : turns) {
    Pose to = rig.home;
    if (rv.norm() > 0) to.q = (Quat(Eigen::AngleAxisd(rv.norm(), rv.normalized())) * rig.home.q).normalized();
    if (!drive.follow([&](double t) { return lerp_pose(from, to, t / 1.0); }, 1.6, nullptr))
      return row("ft_gravity", NAN, 0, 0.005, "IK failed");
    from = to;
    Wrench sum;
    const int n = 500;
    drive.follow([&](double) { return to; }, n * arm.dt(),
                 [&](double) {
                   const Wrench w = sensor.sample(arm.sensor_wrench_SS());
                   sum.force += w.force;
                   sum.torque += w.torque;
                 });
    const Vec3 f = sum.force / n, tq = sum.torque / n;
    const Mat3 R_RB_SS = arm.probe_pose_RB().q.toRotationMatrix() * rig.model.R_probe_SS();
    const Vec3 g_SS = R_RB_SS.transpose() * Vec3(0, 0, -mg);
    const Vec3 f_exp = g_SS + cfg.force_bias_n;
    const Vec3 t_exp = c.cross(g_SS) + cfg.torque_bias_nm;
    worst_f = std::max(worst_f, (f - f_exp).norm() / mg);
    if (c.norm() > 1e-3) worst_t = std::max(worst_t, (tq - t_exp).norm() / (mg * c.norm()));
  }
  const double worst = std::max(worst_f, worst_t);
  return row("ft_gravity", worst, 0.0, 0.005,
             "max |reading - expected| / (m*g) over 6 static poses (biased, noisy, quantised sensor, 0.5 s "
             "means): force " +
                 fmt(worst_f, 3) + ", torque (per m*g*|c|) " + fmt(worst_t, 3) + "; m*g = " + fmt(mg, 5) + " N");
}

// ---- scans (timestep_convergence, determinism) -------------------------------
struct ScanStats {
  double mean_normal_n = 0.0;
  double rms_error_n = 0.0;
  double mean_angle_rad = 0.0;    ///< tool axis to the true skin normal
  double rms_true_error_n = 0.0;  ///< RMS of the true normal force (tick mean) − |f_d|
  long ticks = 0;
  std::vector<double> log;
};

class Recorder final : public TickSink {
 public:
  Recorder(World& world, ScanStats& stats, double from_s, double fd)
      : world_(world), s_(stats), from_(from_s), fd_(fd) {}
  void write(const ControllerInput& in, const ControllerOutput& out) override {
    const double row[] = {in.t,
                          in.tcp_RB.p.x(),
                          in.tcp_RB.p.y(),
                          in.tcp_RB.p.z(),
                          in.tcp_RB.q.w(),
                          in.tcp_RB.q.x(),
                          in.tcp_RB.q.y(),
                          in.tcp_RB.q.z(),
                          in.ft_SS.force.x(),
                          in.ft_SS.force.y(),
                          in.ft_SS.force.z(),
                          in.ft_SS.torque.x(),
                          in.ft_SS.torque.y(),
                          in.ft_SS.torque.z(),
                          in.haptic.p_TB.x(),
                          in.haptic.p_TB.y(),
                          in.haptic.p_TB.z(),
                          in.haptic.q_TB_TT.w(),
                          in.haptic.q_TB_TT.x(),
                          in.haptic.q_TB_TT.y(),
                          in.haptic.q_TB_TT.z(),
                          double(in.haptic.button),
                          out.cmd_RB.p.x(),
                          out.cmd_RB.p.y(),
                          out.cmd_RB.p.z(),
                          out.cmd_RB.q.w(),
                          out.cmd_RB.q.x(),
                          out.cmd_RB.q.y(),
                          out.cmd_RB.q.z(),
                          out.external_SS.force.x(),
                          out.external_SS.force.y(),
                          out.external_SS.force.z(),
                          out.external_SS.torque.x(),
                          out.external_SS.torque.y(),
                          out.external_SS.torque.z(),
                          out.desired_force_n,
                          out.stiffness_kv,
                          double(out.safety)};
    s_.log.insert(s_.log.end(), std::begin(row), std::end(row));
    if (in.t >= from_) {
      s_.mean_normal_n += world_.last_tick_truth().normal_force_n;
      const double e = out.external_SS.force.z() - fd_;
      s_.rms_error_n += e * e;
      s_.mean_angle_rad += world_.tool_normal_angle_rad();
      const double et = world_.last_tick_truth().normal_force_n + fd_;
      s_.rms_true_error_n += et * et;
      ++s_.ticks;
    }
  }

 private:
  World& world_;
  ScanStats& s_;
  double from_;
  double fd_;
};

ScanStats run_scan(const std::filesystem::path& urdf, double dt, double seconds, std::uint64_t seed, bool orientation,
                   PhysicsEngineKind engine = PhysicsEngineKind::kBullet) {
  WorldConfig wc = make_world_config("belly", "volunteer_a", ScanMode::kHybrid, seed);
  wc.engine = engine;
  wc.urdf = urdf;
  wc.physics_dt_s = dt;
  wc.start_height_m = 0.005;
  // The arm one tick behind and Eq. (37) unlimited, as these gains were chosen for: a
  // steady contact, so the comparison measures the physics step, not the controller.
  wc.timing.lookahead_s = wc.control_period_s;
  World world(wc);
  ControllerConfig cc;
  cc.orientation.enabled = orientation;
  cc.force.max_approach_speed_m_s = cc.force.max_retract_speed_m_s = 0.0;
  Parameters p;  // the true load and bias: this checks the simulator, not the identification
  p.load.gravity_n = world.arm().load_mass_kg() * kG;
  p.load.com_SS = world.arm().load_com_SS();
  p.load.force_bias_SS = wc.ft.force_bias_n;
  p.load.torque_bias_SS = wc.ft.torque_bias_nm;
  // Gains that hold a steady contact on the belly (no derivative kick), so the
  // comparison measures the physics step, not a controller limit cycle.
  p.gains.kp = 0.1;
  p.gains.ki = 1.0;
  p.gains.kd = 0.0;
  p.gains.damping_ns_per_m = 100.0;
  HybridController controller(cc, p);
  ScanStats stats;
  Recorder rec(world, stats, 4.0, cc.force.desired_force_n);
  world.run_ticks(controller, std::lround(seconds / wc.control_period_s), &rec, false);
  if (stats.ticks > 0) {
    stats.mean_normal_n /= stats.ticks;
    stats.rms_error_n = std::sqrt(stats.rms_error_n / stats.ticks);
    stats.mean_angle_rad /= stats.ticks;
    stats.rms_true_error_n = std::sqrt(stats.rms_true_error_n / stats.ticks);
  }
  return stats;
}

CheckResult timestep_convergence(const std::filesystem::path& urdf) {
  // The orientation loop is off here: its tilt has a neutral mode (friction
  // reversals push it either way) that amplifies any perturbation, even a
  // last-digit one, into a different trajectory; with it on, two step sizes
  // give statistically alike but not comparable runs. Force, XY admittance,
  // friction, sensor and operator stay in the loop.
  const double seconds = 16.0;
  const ScanStats a = run_scan(urdf, 0.001, seconds, 11, false);
  const ScanStats b = run_scan(urdf, 0.0005, seconds, 11, false);
  const double d_mean = std::abs(b.mean_normal_n - a.mean_normal_n) / std::abs(a.mean_normal_n);
  const double d_rms = std::abs(b.rms_error_n - a.rms_error_n) / std::abs(a.rms_error_n);
  return row("timestep_convergence", std::max(d_mean, d_rms), 0.0, 0.05,
             "belly scan (orientation loop off) " + fmt(seconds, 3) + " s, dt 1 ms vs 0.5 ms: mean F_n " +
                 fmt(a.mean_normal_n, 5) + " vs " + fmt(b.mean_normal_n, 5) + " N, RMS error " + fmt(a.rms_error_n, 4) +
                 " vs " + fmt(b.rms_error_n, 4) + " N (relative change, the larger)");
}

CheckResult determinism(const std::filesystem::path& urdf) {
  const ScanStats a = run_scan(urdf, 0.001, 4.0, 5, true);
  const ScanStats b = run_scan(urdf, 0.001, 4.0, 5, true);
  const ScanStats c = run_scan(urdf, 0.001, 4.0, 6, true);
  long differ = a.log.size() == b.log.size() ? 0 : -1;
  if (differ == 0)
    for (std::size_t i = 0; i < a.log.size(); ++i)
      if (std::memcmp(&a.log[i], &b.log[i], sizeof(double)) != 0) ++differ;
  const bool seed_matters = a.log.size() != c.log.size() || a.log != c.log;
  return row("determinism", static_cast<double>(differ), 0.0, 0.0,
             "values differing between two 4 s belly runs with seed 5 (" + std::to_string(a.log.size()) +
                 " values); another seed " + (seed_matters ? "differs" : "does NOT differ"),
             seed_matters && differ == 0);
}

// ---- ik_roundtrip -----------------------------------------------------------
CheckResult ik_roundtrip(const std::filesystem::path& urdf) {
  const Rig rig = make_rig(urdf);
  ChainWorkspace ws(rig.chain);
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-0.6, 0.6);
  Eigen::VectorXd q(6), seed(6), out(6);
  double worst_p = 0.0, worst_r = 0.0;
  int failed = 0;
  for (int k = 0; k < 100; ++k) {
    for (int i = 0; i < 6; ++i) {
      q[i] = rig.model.home_q[i] + u(rng);
      seed[i] = q[i] + 0.3 * u(rng);  // a nearby start, as the servo's previous solution would be
    }
    const Pose target = rig.chain.fk(ws, q);
    if (!rig.chain.ik(ws, target, seed, out)) ++failed;
    const Pose got = rig.chain.fk(ws, out);
    worst_p = std::max(worst_p, (got.p - target.p).norm());
    worst_r = std::max(worst_r, got.q.angularDistance(target.q));
  }
  const bool ok = worst_r <= 0.1 * kPi / 180.0 && failed == 0;
  return row("ik_roundtrip", worst_p, 0.0, 1e-4,
             "max position error (m) over 100 poses; max angle " + fmt(worst_r * 180.0 / kPi, 3) +
                 " deg (limit 0.1); IK failures " + std::to_string(failed),
             ok);
}

// ---- motor_tracking ---------------------------------------------------------
struct TrackResult {
  double worst_err = 0.0, worst_speed = 0.0, worst_torque = 0.0;
  std::vector<double> q;  ///< every joint after every step
};

/// A 0.4 rad step of each joint in turn, 1.2 s each, in free space on `engine`.
TrackResult track_steps(const Rig& rig, PhysicsEngineKind engine) {
  const auto arm = make_physics_engine(engine, rig.model, nullptr, PhysicsOptions{});
  TrackResult out;
  JointVector q0 = rig.model.home_q;
  for (int j = 0; j < 6; ++j) {
    JointVector target = q0;
    target[j] += 0.4;
    arm->set_motor_targets(target, JointVector::Zero());
    const long n = std::lround(1.2 / arm->dt());
    for (long k = 0; k < n; ++k) {
      arm->step();
      const JointVector q = arm->q(), qd = arm->qd(), tau = arm->motor_torques();
      for (int i = 0; i < 6; ++i) {
        out.q.push_back(q[i]);
        out.worst_speed = std::max(out.worst_speed, std::abs(qd[i]) / rig.model.bodies[i].velocity_rad_s);
        out.worst_torque = std::max(out.worst_torque, std::abs(tau[i]) / rig.model.bodies[i].effort_nm);
      }
    }
    out.worst_err = std::max(out.worst_err, (arm->q() - target).cwiseAbs().maxCoeff());
    q0 = target;
  }
  return out;
}

CheckResult motor_tracking(const std::filesystem::path& urdf) {
  const Rig rig = make_rig(urdf);
  const TrackResult r = track_steps(rig, PhysicsEngineKind::kBullet);
  const bool ok = r.worst_speed <= 1.02 && r.worst_torque <= 1.0 + 1e-9;
  return row("motor_tracking", r.worst_err, 0.0, 1e-3,
             "max joint error (rad) 1.2 s after a 0.4 rad step of each joint; peak speed " +
                 fmt(r.worst_speed * 100, 4) + " % and peak torque " + fmt(r.worst_torque * 100, 4) +
                 " % of the URDF limits",
             ok);
}

// ---- cross checks: MuJoCo against Bullet, both against Hertz -----------------
// Each runs the same rig on both engines (the scene built from the same URDF and
// phantom). The tolerances are argued in README.md ("Physics cross-validation").

/// Static presses on a flat Hertz skin: F_n from the F/T sensor against
/// 4/3·E*·√R·δ^{3/2} at the measured geometric depth; the worst relative deviation.
CheckResult hertz_press(const std::filesystem::path& urdf, PhysicsEngineKind engine, const std::string& name) {
  const Rig rig = make_rig(urdf);
  // Frictionless: the normal law alone (MuJoCo couples a locked-in tangential load into
  // the normal force; cross_mujoco_friction measures that coupling).
  PhantomSpec spec = flat_skin(Vec3::Zero(), 1000.0, 30.0, 0.0);
  spec.contact_law = ContactLaw::kHertz;
  spec.elastic_modulus_pa = 60e3;  // soft tissue's order; about 5 N at 6 mm with the 15 mm tip
  const PressResult r = press(rig, engine, spec, {0.002, 0.004, 0.006});
  if (!r.ok) return row(name, NAN, 0.0, 0.02, r.detail);
  double worst = 0.0;
  std::string detail;
  for (int i = 0; i < 3; ++i) {
    const double expected = hertz_force_n(spec.elastic_modulus_pa, rig.model.tip_radius_m, r.depth_m[i]);
    worst = std::max(worst, std::abs(r.force_n[i] / expected - 1.0));
    detail += fmt(r.depth_m[i] * 1e3, 4) + " mm: " + fmt(r.force_n[i], 5) + " N vs Hertz " + fmt(expected, 5) + " N; ";
  }
  return row(name, worst, 0.0, 0.02,
             std::string(engine_name(engine)) + ", E* 60 kPa, R " + fmt(rig.model.tip_radius_m * 1e3, 3) +
                 " mm: " + detail + "max |F/F_Hertz - 1|");
}

CheckResult cross_hertz_bullet(const std::filesystem::path& urdf) {
  return hertz_press(urdf, PhysicsEngineKind::kBullet, "cross_hertz_bullet");
}

#ifdef HRCSCAN_HAVE_MUJOCO
CheckResult cross_hertz_mujoco(const std::filesystem::path& urdf) {
  return hertz_press(urdf, PhysicsEngineKind::kMujoco, "cross_hertz_mujoco");
}

CheckResult cross_mujoco_press(const std::filesystem::path& urdf) {
  const Rig rig = make_rig(urdf);
  const double k = 1000.0;
  const PhantomSpec spec = flat_skin(Vec3::Zero(), k, 30.0, 0.0);  // frictionless, as hertz_press
  const PressResult b = press(rig, PhysicsEngineKind::kBullet, spec, {0.003, 0.006, 0.009});
  const PressResult m = press(rig, PhysicsEngineKind::kMujoco, spec, {0.003, 0.006, 0.009});
  if (!b.ok || !m.ok) return row("cross_mujoco_press", NAN, k, 0.02 * k, "IK failed");
  return row("cross_mujoco_press", m.k_mean, b.k_mean, 0.02 * k,
             "mean F_n/depth (N/m), MuJoCo vs Bullet, flat skin k " + fmt(k, 5) + " N/m; MuJoCo " + m.detail +
                 "Bullet " + b.detail + "MuJoCo's worst deviation from k " + fmt(m.worst_k_dev, 4) + " N/m",
             m.worst_k_dev <= 0.02 * k);
}

CheckResult cross_mujoco_friction(const std::filesystem::path& urdf) {
  const Rig rig = make_rig(urdf);
  const double k = 1000.0, mu = 0.6, speed = 0.02;
  const SlideResult b = slide(rig, PhysicsEngineKind::kBullet, k, mu, speed);
  const SlideResult m = slide(rig, PhysicsEngineKind::kMujoco, k, mu, speed);
  if (!b.ok || !m.ok) return row("cross_mujoco_friction", NAN, mu, 0.03 * mu, "IK failed");
  return row("cross_mujoco_friction", m.ratio, b.ratio, 0.03 * mu,
             "|F_t|/|F_n| sliding at " + fmt(speed * 1e3, 3) + " mm/s, MuJoCo vs Bullet (mu " + fmt(mu, 3) + "); F_n " +
                 fmt(m.mean_fn, 4) + " vs " + fmt(b.mean_fn, 4) + " N; MuJoCo vs mu: " + fmt(m.ratio - mu, 3),
             std::abs(m.ratio - mu) <= 0.03 * mu);
}

CheckResult cross_mujoco_tracking(const std::filesystem::path& urdf) {
  const Rig rig = make_rig(urdf);
  const TrackResult b = track_steps(rig, PhysicsEngineKind::kBullet);
  const TrackResult m = track_steps(rig, PhysicsEngineKind::kMujoco);
  double worst = 0.0;
  for (std::size_t i = 0; i < std::min(b.q.size(), m.q.size()); ++i) worst = std::max(worst, std::abs(b.q[i] - m.q[i]));
  const bool ok = b.q.size() == m.q.size() && m.worst_speed <= 1.02 && m.worst_torque <= 1.0 + 1e-9;
  return row("cross_mujoco_tracking", worst, 0.0, 0.002,
             "max |q_MuJoCo(t) - q_Bullet(t)| (rad) over a 0.4 rad step of each joint (1.2 s each, free space); "
             "MuJoCo's final error " +
                 fmt(m.worst_err, 3) + " rad, peak speed " + fmt(m.worst_speed * 100, 4) + " % and torque " +
                 fmt(m.worst_torque * 100, 4) + " % of the limits",
             ok);
}

/// The 10 s belly scan (the timestep check's rig, orientation loop on) on both engines.
struct ScanPair {
  ScanStats bullet, mujoco;
};
const ScanPair& belly_scans(const std::filesystem::path& urdf) {
  static std::filesystem::path cached_urdf;
  static ScanPair cached;
  static bool have = false;
  if (!have || cached_urdf != urdf) {
    cached.bullet = run_scan(urdf, 0.001, 10.0, 11, true, PhysicsEngineKind::kBullet);
    cached.mujoco = run_scan(urdf, 0.001, 10.0, 11, true, PhysicsEngineKind::kMujoco);
    cached_urdf = urdf;
    have = true;
  }
  return cached;
}

CheckResult cross_mujoco_scan_rms(const std::filesystem::path& urdf) {
  const ScanPair& s = belly_scans(urdf);
  return row("cross_mujoco_scan_rms", s.mujoco.rms_error_n, s.bullet.rms_error_n, 0.15,
             "belly scan 10 s (seed 11, from 4 s): RMS of f_ez - f_d (N), MuJoCo vs Bullet; mean true F_n " +
                 fmt(s.mujoco.mean_normal_n, 4) + " vs " + fmt(s.bullet.mean_normal_n, 4) +
                 " N, RMS of the true F_n - |f_d| " + fmt(s.mujoco.rms_true_error_n, 3) + " vs " +
                 fmt(s.bullet.rms_true_error_n, 3) + " N");
}

CheckResult cross_mujoco_scan_angle(const std::filesystem::path& urdf) {
  const ScanPair& s = belly_scans(urdf);
  return row(
      "cross_mujoco_scan_angle", s.mujoco.mean_angle_rad * 180.0 / kPi, s.bullet.mean_angle_rad * 180.0 / kPi, 1.0,
      "belly scan 10 s (seed 11, from 4 s): mean angle tool axis to the true skin normal (deg), MuJoCo vs Bullet");
}

/// MuJoCo's height field (ray cast) against the analytic skin it was sampled from.
CheckResult cross_mujoco_hfield(const std::filesystem::path& urdf) {
  const Rig rig = make_rig(urdf);
  const Phantom belly(load_shipped_phantom("belly"), 11);
  MujocoPhysics arm(rig.model, &belly, PhysicsOptions{});
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-0.9, 0.9);
  double worst = 0.0;
  int missed = 0;
  for (int i = 0; i < 400; ++i) {
    const Vec3 p_PH(u(rng) * belly.spec().half_length_u_m, u(rng) * belly.spec().half_length_v_m, 0.0);
    const Vec3 c = belly.to_RB(p_PH);
    const SurfacePoint truth = belly.surface_at_RB(c.x(), c.y());
    const double h = arm.skin_height_RB(c.x(), c.y());
    if (std::isnan(h)) {
      ++missed;
      continue;
    }
    worst = std::max(worst, std::abs(h - truth.point_RB.z()));
  }
  return row("cross_mujoco_hfield", worst, 0.0, 2e-4,
             "max |MuJoCo height field - analytic skin| (m) at 400 points of the belly (seed 11), ray cast; misses " +
                 std::to_string(missed),
             missed == 0);
}
#endif

using CheckFn = CheckResult (*)(const std::filesystem::path&);
struct Entry {
  const char* name;
  CheckFn fn;
};
const Entry kChecks[] = {
    {"hooke_contact", hooke_contact},
    {"coulomb_friction", coulomb_friction},
    {"ft_gravity", ft_gravity},
    {"timestep_convergence", timestep_convergence},
    {"determinism", determinism},
    {"ik_roundtrip", ik_roundtrip},
    {"motor_tracking", motor_tracking},
    {"cross_hertz_bullet", cross_hertz_bullet},
#ifdef HRCSCAN_HAVE_MUJOCO
    {"cross_hertz_mujoco", cross_hertz_mujoco},
    {"cross_mujoco_press", cross_mujoco_press},
    {"cross_mujoco_friction", cross_mujoco_friction},
    {"cross_mujoco_tracking", cross_mujoco_tracking},
    {"cross_mujoco_hfield", cross_mujoco_hfield},
    {"cross_mujoco_scan_rms", cross_mujoco_scan_rms},
    {"cross_mujoco_scan_angle", cross_mujoco_scan_angle},
#endif
};

}  // namespace

const std::vector<std::string>& physics_check_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const auto& e : kChecks) v.emplace_back(e.name);
    return v;
  }();
  return names;
}

CheckResult run_physics_check(const std::string& name, const std::filesystem::path& urdf) {
  for (const auto& e : kChecks)
    if (name == e.name) return e.fn(resolve(urdf));
  throw InputError("verify-physics", "unknown check '" + name + "'");
}

std::vector<CheckResult> run_physics_checks(const std::filesystem::path& urdf) {
  std::vector<CheckResult> out;
  for (const auto& e : kChecks) out.push_back(e.fn(resolve(urdf)));
  return out;
}

}  // namespace hrcscan::sim
