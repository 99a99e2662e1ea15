// URDF loading: urdfdom parses, our code builds the serial chain; a chain that loads
// must answer forward kinematics and the Jacobian at its home (or zero) configuration.
#include <cstdint>

#include <Eigen/Core>

#include "core/robot/kinematics.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string xml = hrcscan::fuzz::text_of(data, size);
  hrcscan::fuzz::expect_only_input_error([&] {
    const hrcscan::SerialChain chain = hrcscan::SerialChain::from_urdf_string(xml, "fuzz.urdf");
    Eigen::VectorXd q = chain.home_q();
    if (q.size() != chain.dof()) q = Eigen::VectorXd::Zero(chain.dof());
    hrcscan::ChainWorkspace ws(chain);
    (void)chain.fk(ws, q);
    (void)chain.jacobian(ws, q);
    (void)chain.fk_link(ws, q, chain.tip_link());
  });
  return 0;
}
