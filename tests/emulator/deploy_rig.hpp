#pragma once
// `hrcscan deploy` against the three emulators on 127.0.0.1 (DeployRig): the F/T
// emulator reads a spring surface 5 mm under the emulated arm's start TCP, plus
// the load's gravity if the rig is given one; and the tick log read back. The
// surface's true force is recorded at each F/T record (surface_samples()).

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "core/drivers/haptic_key_file.hpp"
#include "core/io/csv_table.hpp"
#include "core/log/tick_log.hpp"
#include "core/robot/kinematics.hpp"
#include "tests/emulator/deploy_process.hpp"
#include "tests/emulator/ec_controller_emulator.hpp"
#include "tests/emulator/emulator_test_support.hpp"
#include "tests/emulator/haptic_emulator.hpp"
#include "tests/emulator/netft_emulator.hpp"

namespace hrcscan::emulator::testing {

/// A UDP port that was free a moment ago (the deploy process binds it).
inline std::uint16_t free_udp_port() {
  drivers::Socket probe = drivers::udp_bind("127.0.0.1", 0);
  return drivers::local_port(probe);
}

/// Targets a stop may still stream: the retract of a stop in contact (at most 10 mm at
/// 0.05 m/s, then up to 0.5 s until the arm is there), 36 ticks, plus the tick in flight.
inline constexpr long kRetractTargets = 37;

/// What the driver tests deploy with: they test the drivers, not the gains.
inline const std::string kUnvalidated = "--allow-unvalidated-gains";

struct DeployRigOptions {
  EcEmulatorOptions ec = ec66_home_emulator();
  NetFtEmulatorOptions ft;                   ///< its `wrench` is the rig's surface (and load)
  double load_gravity_n = 0.0;               ///< a probe of this weight hangs on the sensor (the F/T reads its gravity)
  double surface_stiffness_n_per_m = 500.0;  ///< the spring surface `surface_gap_m` under the start TCP
  double surface_gap_m = 0.005;
};

/// One F/T record's truth: when the emulator sampled the surface, and its force (N, >= 0).
struct SurfaceSample {
  std::chrono::steady_clock::time_point t;
  double force_n = 0.0;
  double tcp_z_m = 0.0;  ///< the emulated arm's TCP height then (m, RB)
};

/// The three emulators, a spring surface 5 mm under the TCP, and a deploy.yaml for them.
class DeployRig {
 public:
  explicit DeployRig(const std::string& name, DeployRigOptions options = {})
      : chain_(SerialChain::from_urdf_file(ec66_urdf())),
        load_gravity_n_(options.load_gravity_n),
        stiffness_n_per_m_(options.surface_stiffness_n_per_m),
        surface_z_m_(chain_.fk(Eigen::VectorXd(options.ec.q0_rad)).p.z() - options.surface_gap_m) {
    dir_ = fresh_test_dir("hrcscan_deploy", name);
    ec_ = std::make_unique<EcControllerEmulator>(options.ec);
    options.ft.wrench = [this](double) { return surface_wrench(); };
    ft_ = std::make_unique<NetFtEmulator>(options.ft);
  }
  ~DeployRig() {
    haptic_.reset();
    ft_.reset();
    ec_.reset();
    std::filesystem::remove_all(dir_);
  }

  /// Writes deploy.yaml (`robot_extra` / `ft_extra` / `top_extra`: more lines for those
  /// sections, each "  key: value\n" / "key: value\n") and starts the haptic sender.
  std::filesystem::path write_config(double haptic_stale_s = 0.05, const std::string& robot_extra = "",
                                     const std::string& ft_extra = "", const std::string& top_extra = "") {
    HapticEmulatorOptions ho;
    ho.port = haptic_port_;
    ho.sample = haptic_sample ? haptic_sample : [](double) { return HapticSample{}; };  // default: clutch released
    if (!haptic_key_file.empty()) ho.key = drivers::load_haptic_key_file(haptic_key_file);
    haptic_.reset();
    haptic_ = std::make_unique<HapticEmulator>(ho);
    const std::filesystem::path path = dir_ / "deploy.yaml";
    std::ofstream out(path);
    out << "period_s: 0.02\nduration_s: 20\nlog: " << (dir_ / "log.csv").string() << "\n"
        << controller_line << (top_extra.find("params:") == std::string::npos ? params_line : std::string())
        << top_extra << "robot:\n  address: 127.0.0.1\n  command_port: " << ec_->command_port()
        << "\n  monitor_port: " << ec_->monitor_port() << "\n  urdf: " << ec66_urdf()
        << "\n  lookahead_s: " << lookahead_s << "\n  monitor_stale_s: 0.04\n"
        << robot_extra << "ft:\n  address: 127.0.0.1\n  port: " << ft_->port()
        << "\n  local_address: 127.0.0.1\n  stale_s: 0.02\n"
        << (ft_extra.find("config_port:") == std::string::npos
                ? "  config_port: " + std::to_string(ft_->config_port()) + "\n"
                : std::string())
        << ft_extra << "haptic:\n  bind_address: 127.0.0.1\n  port: " << haptic_port_
        << "\n  stale_s: " << haptic_stale_s << "\n  start_timeout_s: 5\n"
        << (haptic_key_file.empty() ? std::string() : "  key_file: " + haptic_key_file.string() + "\n");
    return path;
  }

  /// Waits until the deploy has streamed `n` TT targets in all.
  bool wait_streaming(DeployProcess& p, std::size_t n) {
    const auto deadline = Clock::now() + std::chrono::seconds(15);
    while (Clock::now() < deadline) {
      if (ec_->tt_targets_deg().size() >= n) return true;
      if (!p.running()) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return false;
  }

  /// The deploy.yaml's `params` line unless `top_extra` gives one: by default the
  /// emulators' own load and friction (data/params/emulator.yaml: weightless, unbiased,
  /// frictionless). The gains are the paper's, validated for nothing: the tests pass
  /// kUnvalidated.
  std::string params_line = std::string("params: [") + HRCSCAN_DATA_DIR + "/params/emulator.yaml]\n";

  /// The deploy.yaml's robot.lookahead_s (the EC emulator's TT lookahead).
  double lookahead_s = 0.04;

  /// The surface's true force at every F/T record so far.
  std::vector<SurfaceSample> surface_samples() const {
    std::lock_guard<std::mutex> lock(samples_mutex_);
    return samples_;
  }

  /// The deploy.yaml's `controller` line (e.g. a mapping that sets `mode`).
  std::string controller_line = std::string("controller: ") + HRCSCAN_DATA_DIR + "/config/controller.yaml\n";
  /// Set before write_config: the haptic sender signs with this key (version 2) and the
  /// deploy.yaml names it as haptic.key_file.
  std::filesystem::path haptic_key_file;
  /// Set before write_config: what the haptic sender streams (default: clutch released, at rest).
  std::function<HapticSample(double)> haptic_sample;
  /// The port the deploy's haptic receiver binds (where an attacker would send too).
  std::uint16_t haptic_port() const { return haptic_port_; }

  EcControllerEmulator& ec() { return *ec_; }
  NetFtEmulator& ft() { return *ft_; }
  HapticEmulator& haptic() { return *haptic_; }
  const std::filesystem::path& dir() const { return dir_; }

 private:
  Wrench surface_wrench() {
    // The environment pushes the tool up (+Z in RB) once the tip is below the surface: in SS
    // (tool Z down) that reads as negative Fz. The load's weight pulls the sensor along −Z in RB.
    const Pose tcp = chain_.fk(Eigen::VectorXd(ec_->joints_rad()));
    const double depth = std::max(0.0, surface_z_m_ - tcp.p.z());
    const double f = stiffness_n_per_m_ * depth;
    {
      std::lock_guard<std::mutex> lock(samples_mutex_);
      samples_.push_back({Clock::now(), f, tcp.p.z()});
    }
    Wrench w;
    w.force = tcp.q.conjugate() * Vec3(0, 0, f - load_gravity_n_);
    return w;
  }

  ChainKinematics chain_;
  double load_gravity_n_ = 0.0;
  double stiffness_n_per_m_ = 500.0;
  double surface_z_m_ = 0.345;
  mutable std::mutex samples_mutex_;
  std::vector<SurfaceSample> samples_;
  std::filesystem::path dir_;
  std::unique_ptr<EcControllerEmulator> ec_;
  std::unique_ptr<NetFtEmulator> ft_;
  std::unique_ptr<HapticEmulator> haptic_;
  std::uint16_t haptic_port_ = free_udp_port();
};

struct LogSummary {
  std::size_t rows = 0;
  std::size_t ok_rows = 0;
  std::string last_safety;
};

inline LogSummary summarize_log(const std::filesystem::path& path) {
  LogSummary s;
  const std::vector<ControllerInput> inputs = read_tick_log_inputs(path);  // readable: throws if not
  s.rows = inputs.size();
  std::ifstream in(path);
  std::string header, line;
  std::getline(in, header);
  std::vector<std::string> names;
  std::stringstream hs(header);
  for (std::string cell; std::getline(hs, cell, ',');) names.push_back(cell);
  const auto col = static_cast<std::size_t>(std::find(names.begin(), names.end(), "safety") - names.begin());
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ls(line);
    for (std::string cell; std::getline(ls, cell, ',');) cells.push_back(cell);
    if (col < cells.size()) {
      s.last_safety = cells[col];
      if (s.last_safety == "ok") ++s.ok_rows;
    }
  }
  return s;
}

/// One column of a tick log (or a replay's output), by name, as numbers (InputError if absent).
inline std::vector<double> log_column(const std::filesystem::path& path, const std::string& name) {
  const CsvTable t = CsvTable::read(path);
  std::vector<double> out;
  for (std::size_t r = 0; r < t.rows(); ++r) out.push_back(t.number(r, name));
  return out;
}

/// The tick count deploy reports on stderr ("hrcscan deploy: N ticks"); -1 if absent.
inline long reported_ticks(const std::string& err) {
  const std::size_t at = err.find(" ticks (");
  if (at == std::string::npos) return -1;
  std::size_t begin = err.rfind(": ", at);
  if (begin == std::string::npos) return -1;
  return std::stol(err.substr(begin + 2, at - begin - 2));
}

}  // namespace hrcscan::emulator::testing
