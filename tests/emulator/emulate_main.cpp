// hrcscan_emulate: the three protocol emulators on their standard loopback
// ports, so `hrcscan deploy --config data/deploy/loopback.yaml` runs without
// hardware (a test tool; it is not installed).
//
//   EC controller  127.0.0.1:8055 (JSON-RPC) and :8056 (monitor), the arm at the URDF's home
//   Net F/T        127.0.0.1:49152, reading a spring surface 5 mm under the start TCP (500 N/m);
//                  its configuration page on 127.0.0.1:80 where this process may bind it
//                  (else none: deploy then notes that it could not check the counts per unit)
//   haptic master  packets to 127.0.0.1:49200 at 1 kHz, stylus still, clutch released
//
// Ctrl-C stops.

#include <csignal>
#include <memory>
#include <cstdio>
#include <string>
#include <thread>

#include "core/robot/kinematics.hpp"
#include "tests/emulator/ec_controller_emulator.hpp"
#include "tests/emulator/haptic_emulator.hpp"
#include "tests/emulator/netft_emulator.hpp"

namespace {
std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop = true; }
}  // namespace

int main() {
  using namespace hrcscan;
  using namespace hrcscan::emulator;
  try {
    const std::string urdf = std::string(HRCSCAN_DATA_DIR) + "/robots/elite_ec66.urdf";
    JointVector home;
    home << 0, -1.1850623, 0.9936606, 1.7621980, -1.5707963, 1.5707963;
    EcEmulatorOptions eo;
    eo.urdf = urdf;
    eo.q0_rad = home;
    eo.command_port = 8055;
    eo.monitor_port = 8056;
    EcControllerEmulator ec(eo);
    ChainKinematics chain(SerialChain::from_urdf_file(urdf));
    const double surface_z = chain.fk(Eigen::VectorXd(home)).p.z() - 0.005;
    NetFtEmulatorOptions fo;
    fo.port = 49152;
    fo.wrench = [&ec, chain, surface_z](double) mutable {
      const Pose tcp = chain.fk(Eigen::VectorXd(ec.joints_rad()));
      Wrench w;  // the surface pushes the tool up (+Z in RB): negative Fz in SS
      w.force = tcp.q.conjugate() * Vec3(0, 0, 500.0 * std::max(0.0, surface_z - tcp.p.z()));
      return w;
    };
    fo.config_port = 80;
    std::unique_ptr<NetFtEmulator> ft_ptr;
    try {
      ft_ptr = std::make_unique<NetFtEmulator>(fo);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "hrcscan_emulate: no Net F/T configuration page on :80 (%s)\n", e.what());
      fo.serve_config = false;
      ft_ptr = std::make_unique<NetFtEmulator>(fo);
    }
    HapticEmulatorOptions ho;
    ho.port = 49200;
    HapticEmulator haptic(ho);
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    std::fprintf(stderr,
                 "hrcscan_emulate: EC on 127.0.0.1:8055/8056, Net F/T on :49152, haptic -> :49200 "
                 "(Ctrl-C stops)\n");
    while (!g_stop) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hrcscan_emulate: %s\n", e.what());
    return 1;
  }
}
