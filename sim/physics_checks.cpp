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

CheckResult row(const std::string& name, double measured, double expected, double tolerance,
                const std::string& detail, bool extra_ok = true) {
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
  TcpDriver(ArmPhysics& arm, const SerialChain& chain) : arm_(arm), chain_(chain), q_(6), out_(6) {
    const JointVector q = arm.q();
    for (int i = 0; i < 6; ++i) q_[i] = q[i];
  }
  /// Follows path(t) for `duration` seconds; false if an IK failed.
  bool follow(const std::function<Pose(double)>& path, double duration, const std::function<void(double)>& each) {
    const double dt = arm_.dt();
    const long n = std::lround(duration / dt);
    for (long k = 1; k <= n; ++k) {
      const double t = k * dt;
      if (!chain_.ik(path(t), q_, out_)) return false;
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
  ArmPhysics& arm_;
  const SerialChain& chain_;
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
Vec3 contact_from_sensor(const ArmPhysics& arm) {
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
  r.home = r.chain.fk(q);
  return r;
}

// ---- hooke_contact ----------------------------------------------------------
CheckResult hooke_contact(const std::filesystem::path& urdf) {
  const Rig rig = make_rig(urdf);
  const double k = 1000.0;
  const Vec3 skin_top = rig.home.p - Vec3(0, 0, 0.01);  // 10 mm below the tip
  const Phantom skin(flat_skin(skin_top, k, 30.0, 0.6), 0);
  ArmPhysics arm(rig.model, &skin, PhysicsOptions{});
  TcpDriver drive(arm, rig.chain);
  double worst = 0.0, k_sum = 0.0;
  std::string detail;
  Pose from = rig.home;
  for (double depth : {0.003, 0.006, 0.009}) {
    Pose to = rig.home;
    to.p.z() = skin_top.z() - depth;
    if (!drive.follow([&](double t) { return lerp_pose(from, to, t / 0.8); }, 1.5, nullptr))
      return row("hooke_contact", NAN, k, 0.02 * k, "IK failed");
    from = to;
    double f = 0.0, pen = 0.0;
    const int n = 200;
    drive.follow([&](double) { return to; }, n * arm.dt(), [&](double) {
      double sd = 0.0;
      const SurfacePoint s = skin.project_RB(arm.tip_center_RB(), &sd);
      f += contact_from_sensor(arm).dot(s.normal_RB);
      pen += arm.model().tip_radius_m - sd;  // geometric depth of the sphere
    });
    f /= n;
    pen /= n;
    const double k_eff = f / pen;
    k_sum += k_eff;
    worst = std::max(worst, std::abs(k_eff - k));
    detail += "depth " + fmt(pen * 1e3, 4) + " mm: F_n " + fmt(f, 5) + " N; ";
  }
  const double k_mean = k_sum / 3.0;
  return row("hooke_contact", k_mean, k, 0.02 * k,
             detail + "F_n/depth (N/m) from the F/T sensor, worst deviation " + fmt(worst, 4) + " N/m",
             worst <= 0.02 * k);
}

// ---- coulomb_friction -------------------------------------------------------
CheckResult coulomb_friction(const std::filesystem::path& urdf) {
  const Rig rig = make_rig(urdf);
  const double k = 1000.0, mu = 0.6, speed = 0.02;
  const Vec3 skin_top = rig.home.p - Vec3(0, 0, 0.01);
  const Phantom skin(flat_skin(skin_top, k, 30.0, mu), 0);
  ArmPhysics arm(rig.model, &skin, PhysicsOptions{});
  TcpDriver drive(arm, rig.chain);
  Pose pressed = rig.home;
  pressed.p.z() = skin_top.z() - 0.006;
  if (!drive.follow([&](double t) { return lerp_pose(rig.home, pressed, t / 0.8); }, 1.2, nullptr))
    return row("coulomb_friction", NAN, mu, 0.03 * mu, "IK failed");
  double ratio_sum = 0.0, fn_sum = 0.0;
  long n = 0;
  const Vec3 dir = Vec3(1, 1, 0).normalized();
  const bool ok = drive.follow(
      [&](double t) {
        Pose p = pressed;
        p.p += dir * speed * t;
        return p;
      },
      2.0, [&](double t) {
        if (t < 0.5) return;  // past the stick-slip transient
        const Vec3 f = contact_from_sensor(arm);
        const double fn = f.z();
        const double ft = Vec3(f.x(), f.y(), 0).norm();
        ratio_sum += ft / fn;
        fn_sum += fn;
        ++n;
      });
  if (!ok) return row("coulomb_friction", NAN, mu, 0.03 * mu, "IK failed");
  const double ratio = ratio_sum / n;
  return row("coulomb_friction", ratio, mu, 0.03 * mu,
             "|F_t|/|F_n| from the F/T sensor sliding at " + fmt(speed * 1e3, 3) + " mm/s under F_n " +
                 fmt(fn_sum / n, 4) + " N");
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
  const std::vector<Vec3> turns = {Vec3(0, 0, 0),          Vec3(0.5, 0, 0),   Vec3(0, 0.6, 0),
                                   Vec3(0.4, 0.4, 0.8),    Vec3(-0.7, 0.2, -1.0), Vec3(0.2, -0.8, 2.0)};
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
    drive.follow([&](double) { return to; }, n * arm.dt(), [&](double) {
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
  long ticks = 0;
  std::vector<double> log;
};

class Recorder final : public TickSink {
 public:
  Recorder(World& world, ScanStats& stats, double from_s, double fd) : world_(world), s_(stats), from_(from_s), fd_(fd) {}
  void write(const ControllerInput& in, const ControllerOutput& out) override {
    const double row[] = {in.t, in.tcp_RB.p.x(), in.tcp_RB.p.y(), in.tcp_RB.p.z(), in.tcp_RB.q.w(), in.tcp_RB.q.x(),
                          in.tcp_RB.q.y(), in.tcp_RB.q.z(), in.ft_SS.force.x(), in.ft_SS.force.y(),
                          in.ft_SS.force.z(), in.ft_SS.torque.x(), in.ft_SS.torque.y(), in.ft_SS.torque.z(),
                          in.haptic.p_TB.x(), in.haptic.p_TB.y(), in.haptic.p_TB.z(), in.haptic.q_TB_TT.w(),
                          in.haptic.q_TB_TT.x(), in.haptic.q_TB_TT.y(), in.haptic.q_TB_TT.z(),
                          double(in.haptic.button), out.cmd_RB.p.x(), out.cmd_RB.p.y(), out.cmd_RB.p.z(),
                          out.cmd_RB.q.w(), out.cmd_RB.q.x(), out.cmd_RB.q.y(), out.cmd_RB.q.z(),
                          out.external_SS.force.x(), out.external_SS.force.y(), out.external_SS.force.z(),
                          out.external_SS.torque.x(), out.external_SS.torque.y(), out.external_SS.torque.z(),
                          out.desired_force_n, out.stiffness_kv, double(out.safety)};
    s_.log.insert(s_.log.end(), std::begin(row), std::end(row));
    if (in.t >= from_) {
      s_.mean_normal_n += world_.last_tick_truth().normal_force_n;
      const double e = out.external_SS.force.z() - fd_;
      s_.rms_error_n += e * e;
      ++s_.ticks;
    }
  }

 private:
  World& world_;
  ScanStats& s_;
  double from_;
  double fd_;
};

ScanStats run_scan(const std::filesystem::path& urdf, double dt, double seconds, std::uint64_t seed,
                   bool orientation) {
  WorldConfig wc = make_world_config("belly", "volunteer_a", ScanMode::kHybrid, seed);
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
             "belly scan (orientation loop off) " + fmt(seconds, 3) + " s, dt 1 ms vs 0.5 ms: mean F_n " + fmt(a.mean_normal_n, 5) +
                 " vs " + fmt(b.mean_normal_n, 5) + " N, RMS error " + fmt(a.rms_error_n, 4) + " vs " +
                 fmt(b.rms_error_n, 4) + " N (relative change, the larger)");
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
    const Pose target = rig.chain.fk(q);
    if (!rig.chain.ik(target, seed, out)) ++failed;
    const Pose got = rig.chain.fk(out);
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
CheckResult motor_tracking(const std::filesystem::path& urdf) {
  const Rig rig = make_rig(urdf);
  ArmPhysics arm(rig.model, nullptr, PhysicsOptions{});
  double worst_err = 0.0, worst_speed = 0.0, worst_torque = 0.0;
  JointVector q0 = rig.model.home_q;
  for (int j = 0; j < 6; ++j) {
    JointVector target = q0;
    target[j] += 0.4;
    arm.set_motor_targets(target, JointVector::Zero());
    const long n = std::lround(1.2 / arm.dt());
    for (long k = 0; k < n; ++k) {
      arm.step();
      const JointVector qd = arm.qd(), tau = arm.motor_torques();
      for (int i = 0; i < 6; ++i) {
        worst_speed = std::max(worst_speed, std::abs(qd[i]) / rig.model.bodies[i].velocity_rad_s);
        worst_torque = std::max(worst_torque, std::abs(tau[i]) / rig.model.bodies[i].effort_nm);
      }
    }
    worst_err = std::max(worst_err, (arm.q() - target).cwiseAbs().maxCoeff());
    q0 = target;
  }
  const bool ok = worst_speed <= 1.02 && worst_torque <= 1.0 + 1e-9;
  return row("motor_tracking", worst_err, 0.0, 1e-3,
             "max joint error (rad) 1.2 s after a 0.4 rad step of each joint; peak speed " +
                 fmt(worst_speed * 100, 4) + " % and peak torque " + fmt(worst_torque * 100, 4) +
                 " % of the URDF limits",
             ok);
}

using CheckFn = CheckResult (*)(const std::filesystem::path&);
struct Entry {
  const char* name;
  CheckFn fn;
};
const Entry kChecks[] = {{"hooke_contact", hooke_contact},     {"coulomb_friction", coulomb_friction},
                         {"ft_gravity", ft_gravity},           {"timestep_convergence", timestep_convergence},
                         {"determinism", determinism},         {"ik_roundtrip", ik_roundtrip},
                         {"motor_tracking", motor_tracking}};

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
