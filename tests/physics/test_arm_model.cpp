// The URDF-to-multibody model: the shipped EC66 folds into six revolute
// bodies and the probe; anything that is not a serial chain of revolute joints
// ending at the tool is an InputError naming the file.

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "core/io/input_error.hpp"
#include "sim/arm_model.hpp"

namespace hrcscan::sim {
namespace {

std::string shipped_urdf() {
  std::ifstream in(std::string(HRCSCAN_DATA_DIR) + "/robots/elite_ec66.urdf");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string error_of(const std::string& xml) {
  try {
    parse_arm_model(xml, "arm.urdf");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

void replace(std::string& s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  s.replace(at, from.size(), to);
}

TEST(ArmModel, ShippedEc66) {
  const ArmModel m = load_arm_model(std::string(HRCSCAN_DATA_DIR) + "/robots/elite_ec66.urdf");
  ASSERT_EQ(m.bodies.size(), 7u);
  for (int i = 0; i < 6; ++i) EXPECT_TRUE(m.bodies[i].revolute);
  EXPECT_FALSE(m.bodies.back().revolute);
  EXPECT_EQ(m.bodies.back().joint_name, "probe_joint");
  // probe 0.5 kg at 0.05 m plus the 0.1 g tcp token at 0.12 m
  EXPECT_NEAR(m.load_mass_kg(), 0.5001, 1e-12);
  EXPECT_NEAR(m.load_com_SS().z(), (0.5 * 0.05 + 0.0001 * 0.12) / 0.5001, 1e-12);
  EXPECT_NEAR(m.tip_radius_m, 0.015, 1e-12);
  EXPECT_NEAR(m.tip_center_in_probe.z(), 0.105, 1e-12);
  EXPECT_NEAR(m.tcp_in_probe.p.z(), 0.12, 1e-12);
  EXPECT_TRUE(m.has_home_q);
  EXPECT_NEAR(m.home_q[1], -1.1850623, 1e-9);
  // link6 carries the flange (0.105 kg) and the ft_sensor token (0.1 g)
  EXPECT_NEAR(m.bodies[5].mass_kg, 0.165 + 0.105 + 0.0001, 1e-12);
  EXPECT_NEAR(m.bodies[0].velocity_rad_s, 2.62, 1e-12);
  EXPECT_NEAR(m.bodies[3].effort_nm, 28, 1e-12);
}

TEST(ArmModel, RejectsWhatIsNotASerialRevoluteChain) {
  const std::string good = shipped_urdf();
  EXPECT_EQ(error_of(good), "");

  std::string prismatic = good;
  replace(prismatic, R"(<joint name="j3" type="revolute">)", R"(<joint name="j3" type="prismatic">)");
  EXPECT_NE(error_of(prismatic).find("j3"), std::string::npos) << error_of(prismatic);

  std::string branched = good;
  replace(branched, "</robot>", R"(<link name="extra"/>
  <joint name="side" type="fixed"><parent link="link2"/><child link="extra"/></joint></robot>)");
  EXPECT_NE(error_of(branched).find("not a serial chain"), std::string::npos) << error_of(branched);

  std::string no_tip = good;
  replace(no_tip, R"(<geometry><sphere radius="0.015"/></geometry>
    </collision>)",
          R"(<geometry><box size="0.03 0.03 0.03"/></geometry>
    </collision>)");
  replace(no_tip, R"(<geometry><sphere radius="0.001"/></geometry>
    </collision>
  </link>

  <joint)",
          R"(<geometry><box size="0.001 0.001 0.001"/></geometry>
    </collision>
  </link>

  <joint)");
  EXPECT_NE(error_of(no_tip).find("sphere"), std::string::npos) << error_of(no_tip);

  EXPECT_NE(error_of("<robot name='x'><link name='a'/></robot>").find("6 revolute"), std::string::npos);
  EXPECT_NE(error_of("not xml").find("arm.urdf"), std::string::npos);
  EXPECT_THROW(parse_arm_model(good, "arm.urdf", "no_such_link"), InputError);
  EXPECT_THROW(parse_arm_model(good, "arm.urdf", "tcp", "j6"), InputError);  // not a fixed joint
  EXPECT_THROW(load_arm_model("/nonexistent.urdf"), InputError);
}

}  // namespace
}  // namespace hrcscan::sim
