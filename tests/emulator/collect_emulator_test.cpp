// `hrcscan collect-calibration` and `hrcscan collect-friction` with
// --robot DEPLOY.yaml, as processes against the Elite EC and Net F/T emulators
// on 127.0.0.1 (ephemeral ports; no haptic section: collection needs none).
// The Net F/T emulator's wrench source — called on its own 1 kHz thread — is
// the physics: at the emulated arm's current joints it computes, with the
// toolkit's FK of data/robots/elite_ec66.urdf, the reading a sensor (link
// ft_sensor = SS, RE's axes) carrying a known load gives (the identification
// forward model static_reading_SS: R_RB_SSᵀ·[0,0,−G] + bias, c × that + torque
// bias), plus a flat compliant Coulomb surface for friction, plus seeded noise.
// Then `hrcscan calibrate` / `hrcscan identify-friction` must recover the truth.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <random>

#include "core/config/parameters_file.hpp"
#include "core/robot/kinematics.hpp"
#include "identification/load_model.hpp"
#include "tests/emulator/deploy_process.hpp"
#include "tests/emulator/ec_controller_emulator.hpp"
#include "tests/emulator/emulator_test_support.hpp"
#include "tests/emulator/netft_emulator.hpp"

namespace hrcscan::emulator {
namespace {

using namespace testing;

/// Not the URDF's default probe (0.5 kg, CoG 6 cm): a test cannot pass by reading defaults.
LoadParameters test_load() {
  return {.gravity_n = 7.3,
          .com_SS = Vec3(0.004, -0.003, 0.061),
          .force_bias_SS = Vec3(0.6, -0.9, 1.4),
          .torque_bias_SS = Vec3(0.03, -0.02, 0.015)};
}

constexpr double kSigmaForceN = 0.05;     ///< per 1 kHz record
constexpr double kSigmaTorqueNm = 0.002;  ///< per 1 kHz record

/// A flat compliant surface, plane z = z_RB (normal +Z_RB), with Coulomb friction.
struct Surface {
  double z_RB = 0.0;
  double stiffness_n_per_m = 1500.0;
  double mu = 0.45;
  double static_speed_mps = 0.001;  ///< tangential speed below which no friction is applied
};

/// The EC emulator (home joints), a Net F/T emulator whose records come from
/// the load (and the surface, if any) at the arm's current pose, a deploy.yaml.
class CollectRig {
 public:
  CollectRig(const std::string& name, std::optional<Surface> surface)
      : chain_(SerialChain::from_urdf_file(ec66_urdf())), surface_(surface) {
    dir_ = fresh_test_dir("hrcscan_collect", name);
    ec_ = std::make_unique<EcControllerEmulator>(ec66_home_emulator());
    NetFtEmulatorOptions fo;
    fo.wrench = [this](double) { return reading(); };  // on the emulator's thread only
    ft_ = std::make_unique<NetFtEmulator>(fo);
  }
  ~CollectRig() {
    ft_.reset();
    ec_.reset();
    if (!std::getenv("HRCSCAN_KEEP_COLLECT_DIRS")) fs::remove_all(dir_);
  }

  /// deploy.yaml for the two emulators; `command_port` 0: the EC emulator's.
  fs::path write_config(std::uint16_t command_port = 0) const {
    const fs::path path = dir_ / "deploy.yaml";
    // Generous staleness limits: a starved thread on a loaded machine must not end the run
    // (the deploy fault tests check fault detection).
    std::ofstream(path) << "period_s: 0.02\ncontroller: " << HRCSCAN_DATA_DIR << "/config/controller.yaml\n"
                        << "robot:\n  address: 127.0.0.1\n  command_port: "
                        << (command_port ? command_port : ec_->command_port())
                        << "\n  monitor_port: " << ec_->monitor_port() << "\n  urdf: " << ec66_urdf()
                        << "\n  lookahead_s: 0.04\n  monitor_stale_s: 0.5\n  reply_timeout_s: 2.0\n"
                        << "ft:\n  address: 127.0.0.1\n  port: " << ft_->port()
                        << "\n  local_address: 127.0.0.1\n  stale_s: 0.5\n  start_timeout_s: 5\n";
    return path;
  }
  fs::path write_load_yaml() const {
    Parameters p;
    p.load = test_load();
    const fs::path path = dir_ / "true_load.yaml";
    std::ofstream(path) << parameters_yaml(p, true, false, false);
    return path;
  }
  /// Runs `hrcscan <verb> args...` to completion (exit code; -1: timed out and killed).
  int run(const std::string& verb, const std::vector<std::string>& args, double timeout_s, std::string& err) const {
    HrcscanProcess p(verb, args, dir_);
    if (!p.started()) return -2;
    const int code = p.wait(timeout_s);
    err = p.stderr_text();
    std::printf("hrcscan %s: exit %d\n%s", verb.c_str(), code, err.c_str());
    return code;
  }

  const fs::path& dir() const { return dir_; }
  /// How far behind its TT stream the emulated arm fell at most (s): the emulator's due
  /// times, max(arrival + lookahead, previous due + t), minus arrival, minus the lookahead.
  double max_tt_backlog_s() const {
    double due = -1e9, worst = 0.0;
    const auto times = ec_->tt_target_times();
    for (const auto& t : times) {
      const double a = std::chrono::duration<double>(t - times.front()).count();
      due = std::max(a + 0.04, due + 0.02);
      worst = std::max(worst, due - a - 0.04);
    }
    return worst;
  }

 private:
  Wrench reading() {
    const Eigen::VectorXd q = ec_->joints_rad();
    const Pose ss = chain_.fk_link(q, "ft_sensor");
    Wrench w = identification::static_reading_SS(test_load(), ss.q);
    if (surface_) {
      const Wrench c = contact_SS(q, ss);
      w.force += c.force;
      w.torque += c.torque;
    }
    std::normal_distribution<double> nf(0.0, kSigmaForceN), nt(0.0, kSigmaTorqueNm);
    w.force += Vec3(nf(rng_), nf(rng_), nf(rng_));
    w.torque += Vec3(nt(rng_), nt(rng_), nt(rng_));
    return w;
  }

  /// The surface's wrench on the tool, applied at the TCP, in SS.
  Wrench contact_SS(const Eigen::VectorXd& q, const Pose& ss) {
    const Pose tcp = chain_.fk(q);
    // Velocity over windows of >= 10 ms of wall time (the records may come in bursts).
    const auto now = std::chrono::steady_clock::now();
    if (!have_ref_) {
      ref_t_ = now;
      ref_p_ = tcp.p;
      have_ref_ = true;
    } else if (seconds_between(ref_t_, now) >= 0.01) {
      v_RB_ = (tcp.p - ref_p_) / seconds_between(ref_t_, now);
      ref_t_ = now;
      ref_p_ = tcp.p;
    }
    const double depth = std::max(0.0, surface_->z_RB - tcp.p.z());
    const double fn = surface_->stiffness_n_per_m * depth;
    Vec3 f_RB(0, 0, fn);  // the surface pushes the tool up: reads negative F_z in SS (tool Z down)
    const Vec3 v_t(v_RB_.x(), v_RB_.y(), 0.0);
    if (fn > 0.0 && v_t.norm() > surface_->static_speed_mps) f_RB -= surface_->mu * fn * v_t.normalized();
    Wrench w;
    w.force = ss.q.conjugate() * f_RB;
    const Vec3 tcp_in_SS = ss.q.conjugate() * (tcp.p - ss.p);
    w.torque = tcp_in_SS.cross(w.force);
    return w;
  }

  ChainKinematics chain_;  // FK on the emulator's F/T thread only
  std::optional<Surface> surface_;
  fs::path dir_;
  std::unique_ptr<EcControllerEmulator> ec_;
  std::unique_ptr<NetFtEmulator> ft_;
  std::mt19937_64 rng_{20240611};
  bool have_ref_ = false;
  std::chrono::steady_clock::time_point ref_t_;
  Vec3 ref_p_ = Vec3::Zero(), v_RB_ = Vec3::Zero();
};

// Eight orientations, each reading the mean of ~400 records (0.4 s at 1 kHz): per sample
// σ ≈ 0.05/√400 = 0.0025 N and 0.002/√400 = 1e-4 N·m. The fit (24 force and 24 torque
// equations for 4 + 6 unknowns) then has σ(G), σ(bias) ≈ 1–2 mN, σ(CoG) ≈ 1e-4/7.3 ≈ 15 µm,
// σ(torque bias) ≈ 0.1 mN·m. The tolerances are ≥ 10 σ: they fail on a frame, sign or
// timing error (a wrong pose per sample moves G by tenths of a newton), not on noise.
TEST(CollectOnEmulators, CalibrationRecoversTheLoadAndBiases) {
  CollectRig rig("calibration", std::nullopt);
  const fs::path config = rig.write_config();
  const fs::path samples = rig.dir() / "S.csv", load = rig.dir() / "load.yaml";
  std::string err;
  ASSERT_EQ(rig.run("collect-calibration",
                    {"--robot", config.string(), "--out", samples.string(), "--poses", "8", "--settle", "0.4",
                     "--average", "0.4"},
                    240.0, err),
            0)
      << err;
  EXPECT_NE(err.find("condition number"), std::string::npos) << err;
  std::printf("TT backlog at most %.3f s\n", rig.max_tt_backlog_s());
  EXPECT_NE(err.find(samples.string()), std::string::npos) << err;
  ASSERT_EQ(rig.run("calibrate", {"--samples", samples.string(), "--out", load.string()}, 120.0, err), 0) << err;

  const LoadParameters got = load_parameters(load).load, truth = test_load();
  std::printf(
      "G %.4f N (truth %.4f); CoG [%.5f %.5f %.5f] m (truth [%.5f %.5f %.5f]);\n"
      "force bias [%.4f %.4f %.4f] N (truth [%.4f %.4f %.4f]); torque bias [%.5f %.5f %.5f] N·m "
      "(truth [%.5f %.5f %.5f])\n",
      got.gravity_n, truth.gravity_n, got.com_SS.x(), got.com_SS.y(), got.com_SS.z(), truth.com_SS.x(),
      truth.com_SS.y(), truth.com_SS.z(), got.force_bias_SS.x(), got.force_bias_SS.y(), got.force_bias_SS.z(),
      truth.force_bias_SS.x(), truth.force_bias_SS.y(), truth.force_bias_SS.z(), got.torque_bias_SS.x(),
      got.torque_bias_SS.y(), got.torque_bias_SS.z(), truth.torque_bias_SS.x(), truth.torque_bias_SS.y(),
      truth.torque_bias_SS.z());
  EXPECT_NEAR(got.gravity_n, truth.gravity_n, 0.02);
  EXPECT_LT((got.com_SS - truth.com_SS).norm(), 0.5e-3);
  EXPECT_LT((got.force_bias_SS - truth.force_bias_SS).norm(), 0.03);
  EXPECT_LT((got.torque_bias_SS - truth.torque_bias_SS).norm(), 1.5e-3);
}

// Sliding at 10 mm/s with −5 N held on a 1500 N/m surface 3 mm below the start TCP.
// Noise: a 20-record tick mean has σ ≈ 0.011 N on the ~2.25 N friction force, i.e. ≈ 0.005
// on μ per row, averaged over ~400 sliding rows. What is left is systematic: the emulator's
// velocity (10 ms windows of the arm's motion) and the rows' (20 ms ticks) disagree at the
// starts and ends of slides, and the force loop ripples F_n. 0.02 bounds those with margin.
TEST(CollectOnEmulators, FrictionRecoversMu) {
  Surface surface;
  surface.z_RB =
      ChainKinematics(SerialChain::from_urdf_file(ec66_urdf())).fk(Eigen::VectorXd(ec66_home())).p.z() - 0.003;
  CollectRig rig("friction", surface);
  const fs::path config = rig.write_config(), true_load = rig.write_load_yaml();
  const fs::path samples = rig.dir() / "F.csv", mu = rig.dir() / "mu.yaml";
  std::string err;
  ASSERT_EQ(
      rig.run("collect-friction",
              {"--robot", config.string(), "--load", true_load.string(), "--out", samples.string(), "--slide", "1.0"},
              240.0, err),
      0)
      << err;
  ASSERT_EQ(rig.run("identify-friction",
                    {"--samples", samples.string(), "--load", true_load.string(), "--out", mu.string()}, 120.0, err),
            0)
      << err;
  const double mu_hat = load_parameters(mu).friction.mu_k;
  std::printf("mu %.4f (truth %.4f)\n", mu_hat, surface.mu);
  EXPECT_NEAR(mu_hat, surface.mu, 0.02);
}

TEST(CollectOnEmulators, MissingDeployFileExitsTwoNamingIt) {
  CollectRig rig("missing", std::nullopt);
  const fs::path missing = rig.dir() / "no_such_deploy.yaml", out = rig.dir() / "S.csv";
  std::string err;
  EXPECT_EQ(rig.run("collect-calibration", {"--robot", missing.string(), "--out", out.string()}, 60.0, err), 2);
  EXPECT_NE(err.find(missing.string()), std::string::npos) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(CollectOnEmulators, NothingListeningOnTheRobotPortExitsOneWithTheReason) {
  CollectRig rig("refused", std::nullopt);
  std::uint16_t closed_port;
  {
    drivers::Socket listener = drivers::tcp_listen("127.0.0.1", 0);
    closed_port = drivers::local_port(listener);
  }  // closed: nothing listens there now
  const fs::path config = rig.write_config(closed_port), out = rig.dir() / "F.csv";
  const fs::path load = rig.write_load_yaml();
  std::string err;
  EXPECT_EQ(rig.run("collect-friction", {"--robot", config.string(), "--load", load.string(), "--out", out.string()},
                    60.0, err),
            1);
  // Progress lines, then exactly one error line naming the device and the reason.
  const std::string last = err.substr(err.rfind('\n', err.size() - 2) + 1);
  // A DriverError names the device and is printed as is (core/io/errors.hpp).
  EXPECT_EQ(last.rfind("hrcscan collect-friction: robot: ", 0), 0u) << err;
  EXPECT_NE(last.find(std::to_string(closed_port)), std::string::npos) << err;
  EXPECT_EQ(err.find(std::to_string(closed_port)), err.rfind(std::to_string(closed_port))) << err;
  EXPECT_EQ(err.find("error"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(CollectOnEmulators, CtrlCHoldsTheRobotAndWritesNothing) {
  CollectRig rig("sigint", std::nullopt);
  const fs::path config = rig.write_config(), out = rig.dir() / "S.csv";
  HrcscanProcess p("collect-calibration", {"--robot", config.string(), "--out", out.string()}, rig.dir());
  ASSERT_TRUE(p.started());
  ASSERT_TRUE(p.wait_for_stderr("turning at up to", 60.0)) << p.stderr_text();  // moving between poses
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  p.interrupt();
  const int code = p.wait(30.0);
  const std::string err = p.stderr_text();
  EXPECT_EQ(code, 1) << err;
  EXPECT_NE(err.find("interrupted (Ctrl-C): the robot holds; nothing written"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace hrcscan::emulator
