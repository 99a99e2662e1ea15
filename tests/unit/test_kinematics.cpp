// SerialChain (URDF -> KDL) against independent closed forms: FK against
// homogeneous transforms composed by hand from DESIGN.md's numbers (Eigen only),
// the Jacobian against finite differences of FK, IK round trips, joint limits,
// the InputErrors for URDFs that are not serial revolute chains, and the model
// shared by threads, each with a ChainWorkspace of its own.

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <unistd.h>

#include <Eigen/Geometry>

#include "core/io/input_error.hpp"
#include "core/robot/kinematics.hpp"

namespace hrcscan {
namespace {

constexpr double kPi = std::numbers::pi;
const std::string kUrdf = std::string(HRCSCAN_DATA_DIR) + "/robots/elite_ec66.urdf";

using Iso = Eigen::Isometry3d;

Iso trans(double x, double y, double z) { return Iso(Eigen::Translation3d(x, y, z)); }
Iso rot(const Vec3& axis, double angle) { return Iso(Eigen::AngleAxisd(angle, axis.normalized())); }
/// URDF rpy: fixed-axis roll about X, then pitch about Y, then yaw about Z.
Iso rpy(double r, double p, double y) { return rot(Vec3::UnitZ(), y) * rot(Vec3::UnitY(), p) * rot(Vec3::UnitX(), r); }

/// The EC66 of DESIGN.md ("Robot model"), composed by hand, plus the tool
/// offset of the shipped URDF (tcp 0.12 m out along the flange Z).
Iso ec66_closed_form(const Eigen::VectorXd& q, double tool_z) {
  Iso T = trans(0, 0, 0.096) * rot(Vec3::UnitZ(), q(0));
  T = T * trans(0, 0.122, 0) * rpy(0, kPi / 2, 0) * rot(Vec3::UnitY(), q(1));
  T = T * trans(0, -0.122, 0.418) * rot(Vec3::UnitY(), q(2));
  T = T * trans(0, 0, 0.398) * rpy(0, kPi / 2, 0) * rot(Vec3::UnitY(), q(3));
  T = T * trans(0, 0.122, 0) * rot(Vec3::UnitZ(), q(4));
  T = T * trans(0, 0, 0.098) * rot(-Vec3::UnitY(), q(5));
  T = T * trans(0, -0.089, -0.00047661) * rpy(-kPi / 2, 0, kPi);
  return T * trans(0, 0, tool_z);
}

double rotation_angle(const Quat& a, const Quat& b) { return a.angularDistance(b); }

Eigen::VectorXd random_q(const SerialChain& chain, std::mt19937& rng, double margin = 0.0) {
  Eigen::VectorXd q(chain.dof());
  for (int i = 0; i < chain.dof(); ++i) {
    const ChainJoint& j = chain.joints()[static_cast<std::size_t>(i)];
    std::uniform_real_distribution<double> u(j.lower_rad + margin, j.upper_rad - margin);
    q(i) = u(rng);
  }
  return q;
}

/// Writes `text` to a fresh file in the temp directory and returns its path.
std::filesystem::path write_temp(const std::string& stem, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("hrcscan_test_kinematics_" + stem + "_" + std::to_string(::getpid()) + ".urdf");
  std::ofstream(path) << text;
  return path;
}

std::string link(const std::string& name) { return "<link name=\"" + name + "\"/>"; }
std::string joint(const std::string& name, const std::string& type, const std::string& parent, const std::string& child,
                  const std::string& extra = "") {
  return "<joint name=\"" + name + "\" type=\"" + type + "\"><parent link=\"" + parent + "\"/><child link=\"" + child +
         "\"/><origin xyz=\"0 0 0.1\" rpy=\"0 0 0\"/><axis xyz=\"0 0 1\"/>" + extra + "</joint>";
}
const std::string kLimit = "<limit lower=\"-1\" upper=\"1\" velocity=\"1\" effort=\"1\"/>";
std::string robot(const std::string& body) { return "<?xml version=\"1.0\"?><robot name=\"r\">" + body + "</robot>"; }

/// Expects from_urdf_file to throw an InputError naming the file and containing `needle`.
void expect_file_error(const std::string& stem, const std::string& xml, const std::string& needle,
                       const std::string& tip = "") {
  const auto path = write_temp(stem, xml);
  try {
    (void)SerialChain::from_urdf_file(path, "", tip);
    ADD_FAILURE() << stem << ": no InputError";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path.string()), std::string::npos) << what;
    EXPECT_NE(what.find(needle), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << "one line: " << what;
  }
  std::filesystem::remove(path);
}

class Ec66 : public ::testing::Test {
 protected:
  const SerialChain chain = SerialChain::from_urdf_file(kUrdf);
  ChainWorkspace ws{chain};
};

TEST_F(Ec66, ReadsTheJointsOfDesignMd) {
  ASSERT_EQ(chain.dof(), 6);
  EXPECT_EQ(chain.base_link(), "base_link");
  EXPECT_EQ(chain.tip_link(), "tcp");
  const double velocity[] = {2.62, 2.62, 3.32, 4.54, 4.54, 4.54};
  const double effort[] = {150, 150, 150, 28, 28, 28};
  for (int i = 0; i < 6; ++i) {
    const ChainJoint& j = chain.joints()[static_cast<std::size_t>(i)];
    EXPECT_EQ(j.name, "j" + std::to_string(i + 1));
    const double limit = i == 2 ? 2.7925 : 2 * kPi;
    EXPECT_NEAR(j.lower_rad, -limit, 1e-12);
    EXPECT_NEAR(j.upper_rad, limit, 1e-12);
    EXPECT_DOUBLE_EQ(j.velocity_rad_s, velocity[i]);
    EXPECT_DOUBLE_EQ(j.effort_nm, effort[i]);
  }
  EXPECT_TRUE(chain.joints()[5].axis.isApprox(-Vec3::UnitY()));
  EXPECT_TRUE(chain.joints()[0].axis.isApprox(Vec3::UnitZ()));
}

TEST_F(Ec66, ForwardKinematicsMatchesHandComposedTransforms) {
  std::mt19937 rng(11);
  for (int k = 0; k < 200; ++k) {
    const Eigen::VectorXd q = random_q(chain, rng);
    const Iso expected = ec66_closed_form(q, 0.12);
    const Pose tcp = chain.fk(ws, q);
    EXPECT_LT((tcp.p - expected.translation()).norm(), 1e-12);
    EXPECT_LT(rotation_angle(tcp.q, Quat(expected.rotation())), 1e-9);
    const Iso flange = ec66_closed_form(q, 0.0);
    const Pose f = chain.fk_link(ws, q, "flange");
    EXPECT_LT((f.p - flange.translation()).norm(), 1e-12);
    EXPECT_LT(rotation_angle(f.q, Quat(flange.rotation())), 1e-9);
    // SS and the probe frame sit at the flange, aligned with it and with RE.
    const Pose ss = chain.fk_link(ws, q, "ft_sensor");
    EXPECT_LT((ss.p - flange.translation()).norm(), 1e-12);
    EXPECT_LT(rotation_angle(ss.q, tcp.q), 1e-9);
  }
  const Pose base = chain.fk_link(ws, Eigen::VectorXd::Zero(6), "base_link");
  EXPECT_LT(base.p.norm(), 1e-15);
  EXPECT_LT(rotation_angle(base.q, Quat::Identity()), 1e-15);
}

TEST_F(Ec66, HomeConfigurationPointsTheToolStraightDown) {
  ASSERT_EQ(chain.home_q().size(), 6);
  const Pose home = chain.fk(ws, chain.home_q());
  const Mat3 R = home.q.toRotationMatrix();
  EXPECT_LT((R.col(2) - Vec3(0, 0, -1)).norm(), 1e-6);  // tool Z = -Z of RB
  EXPECT_LT((R.col(0) - Vec3(1, 0, 0)).norm(), 1e-6);   // tool X = X of RB
  EXPECT_NEAR(home.p.x(), 0.45, 1e-6);
  EXPECT_NEAR(home.p.z(), 0.35, 1e-6);
  // The tcp is 0.12 m below the sensing plane along tool Z.
  const Pose ss = chain.fk_link(ws, chain.home_q(), "ft_sensor");
  EXPECT_LT((ss.p + 0.12 * R.col(2) - home.p).norm(), 1e-12);
}

TEST_F(Ec66, JacobianMatchesFiniteDifferencesOfFk) {
  std::mt19937 rng(12);
  const double h = 1e-6;
  for (int k = 0; k < 20; ++k) {
    const Eigen::VectorXd q = random_q(chain, rng, h);
    const Eigen::MatrixXd J = chain.jacobian(ws, q);
    ASSERT_EQ(J.rows(), 6);
    ASSERT_EQ(J.cols(), 6);
    for (int i = 0; i < 6; ++i) {
      Eigen::VectorXd qp = q, qm = q;
      qp(i) += h;
      qm(i) -= h;
      const Pose a = chain.fk(ws, qp), b = chain.fk(ws, qm);
      const Vec3 v = (a.p - b.p) / (2 * h);
      const Eigen::AngleAxisd d(a.q * b.q.conjugate());  // rotation over 2h, in the base frame
      const Vec3 w = d.angle() * d.axis() / (2 * h);
      EXPECT_LT((J.col(i).head<3>() - v).norm(), 1e-6) << "joint " << i;
      EXPECT_LT((J.col(i).tail<3>() - w).norm(), 1e-6) << "joint " << i;
    }
  }
}

TEST_F(Ec66, InverseKinematicsRoundTripsOverRandomReachablePoses) {
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> nudge(-0.1, 0.1);
  int converged = 0;
  for (int k = 0; k < 100; ++k) {
    const Eigen::VectorXd q_true = random_q(chain, rng);
    const Pose target = chain.fk(ws, q_true);
    Eigen::VectorXd seed = q_true;
    for (int i = 0; i < 6; ++i) seed(i) += nudge(rng);
    Eigen::VectorXd q;
    const bool ok = chain.ik(ws, target, seed, q);
    converged += ok ? 1 : 0;
    EXPECT_TRUE(ok) << "pose " << k;
    const Pose reached = chain.fk(ws, q);
    EXPECT_LT((reached.p - target.p).norm(), 1e-4) << "pose " << k;                     // 0.1 mm
    EXPECT_LT(rotation_angle(reached.q, target.q), 0.1 * kPi / 180.0) << "pose " << k;  // 0.1°
    for (int i = 0; i < 6; ++i) {
      EXPECT_GE(q(i), chain.joints()[static_cast<std::size_t>(i)].lower_rad);
      EXPECT_LE(q(i), chain.joints()[static_cast<std::size_t>(i)].upper_rad);
    }
  }
  EXPECT_EQ(converged, 100);
}

TEST_F(Ec66, InverseKinematicsFollowsSmallStepsFromHome) {
  // The simulator's use: each tick's target a few millimetres from the last solution.
  Eigen::VectorXd q = chain.home_q();
  Pose target = chain.fk(ws, q);
  for (int k = 0; k < 50; ++k) {
    target.p += Vec3(0.002, -0.001, -0.001);
    target.q = (target.q * Quat(Eigen::AngleAxisd(0.002, Vec3::UnitX()))).normalized();
    Eigen::VectorXd next;
    ASSERT_TRUE(chain.ik(ws, target, q, next)) << "step " << k;
    EXPECT_LT((next - q).cwiseAbs().maxCoeff(), 0.05) << "no branch jump at step " << k;
    q = next;
  }
}

TEST_F(Ec66, InverseKinematicsRespectsJointLimitsAndReportsFailure) {
  // j3's limit is ±2.7925: a pose that needs j3 = 3.0 cannot be reached.
  Eigen::VectorXd q_beyond = chain.home_q();
  q_beyond(2) = 3.0;
  const Pose target = chain.fk(ws, q_beyond);
  Eigen::VectorXd seed = q_beyond;
  seed(2) = 2.7;
  Eigen::VectorXd q;
  IkOptions options;
  options.max_iterations = 30;
  EXPECT_FALSE(chain.ik(ws, target, seed, q, options));
  for (int i = 0; i < 6; ++i) {
    EXPECT_GE(q(i), chain.joints()[static_cast<std::size_t>(i)].lower_rad);
    EXPECT_LE(q(i), chain.joints()[static_cast<std::size_t>(i)].upper_rad);
  }
  // Out of reach (2 m away): false, within limits.
  Pose far;
  far.p = Vec3(2.0, 0.0, 0.5);
  EXPECT_FALSE(chain.ik(ws, far, chain.home_q(), q, options));
  EXPECT_LE(std::abs(q(2)), 2.7925);
  // A seed outside the limits is clamped first.
  Eigen::VectorXd wild = chain.home_q();
  wild(2) = 10.0;
  chain.ik(ws, chain.fk(ws, chain.home_q()), wild, q, options);
  EXPECT_LE(std::abs(q(2)), 2.7925);
}

TEST_F(Ec66, CopiesShareTheModelAndWorkspacesKeepItAlive) {
  auto copy = std::make_unique<SerialChain>(chain);
  SerialChain assigned = SerialChain::from_urdf_file(kUrdf, "base_link", "flange");
  assigned = *copy;
  ChainWorkspace copy_ws(*copy);
  copy.reset();  // the workspace and `assigned` still hold the model
  const Eigen::VectorXd q = chain.home_q();
  EXPECT_EQ(assigned.fk(copy_ws, q).p, chain.fk(ws, q).p);  // a copy's workspace serves every copy
  EXPECT_EQ(assigned.tip_link(), "tcp");
  SerialChain moved = std::move(assigned);
  ChainWorkspace ws_copy = ws;  // a new workspace for the same chain
  EXPECT_EQ(moved.fk(ws_copy, q).p, chain.fk(ws, q).p);
  ChainKinematics kin(moved);
  EXPECT_EQ(kin.fk(q).p, chain.fk(ws, q).p);
  ChainKinematics kin_copy = kin;
  EXPECT_EQ(kin_copy.jacobian(q), chain.jacobian(ws, q));
}

TEST_F(Ec66, AnotherChainsWorkspaceIsRefused) {
  const SerialChain other = SerialChain::from_urdf_file(kUrdf);  // the same file, another model
  ChainWorkspace other_ws(other);
  const Eigen::VectorXd q = chain.home_q();
  EXPECT_THROW((void)chain.fk(other_ws, q), std::invalid_argument);
  EXPECT_THROW((void)chain.jacobian(other_ws, q), std::invalid_argument);
  Eigen::VectorXd out;
  EXPECT_THROW((void)chain.ik(other_ws, chain.fk(ws, q), q, out), std::invalid_argument);
  ChainWorkspace moved_from(chain);
  ChainWorkspace taken = std::move(moved_from);
  EXPECT_THROW((void)chain.fk(moved_from, q), std::invalid_argument);  // NOLINT(bugprone-use-after-move)
  EXPECT_NO_THROW((void)chain.fk(taken, q));
}

TEST_F(Ec66, ThreadsShareOneChainEachWithItsOwnWorkspace) {
  // What one thread computes alone, bit for bit, while three others use the same chain (KDL
  // caches each joint's last pose inside its chain: shared, the threads' results would mix).
  std::mt19937 rng(15);
  std::vector<Eigen::VectorXd> qs;
  for (int k = 0; k < 50; ++k) qs.push_back(random_q(chain, rng));
  std::vector<Pose> alone;
  std::vector<Eigen::VectorXd> alone_ik;
  for (const auto& q : qs) {
    alone.push_back(chain.fk(ws, q));
    Eigen::VectorXd out;
    chain.ik(ws, chain.fk(ws, q), chain.home_q(), out);
    alone_ik.push_back(out);
  }
  std::atomic<int> mismatches{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&] {
      ChainWorkspace mine(chain);
      Eigen::VectorXd out;
      for (int round = 0; round < 20; ++round)
        for (std::size_t k = 0; k < qs.size(); ++k) {
          const Pose p = chain.fk(mine, qs[k]);
          chain.ik(mine, p, chain.home_q(), out);
          if (p.p != alone[k].p || p.q.coeffs() != alone[k].q.coeffs() || out != alone_ik[k]) ++mismatches;
        }
    });
  }
  for (auto& t : threads) t.join();
  EXPECT_EQ(mismatches.load(), 0);
}

TEST_F(Ec66, SubChainToTheFlange) {
  const SerialChain flange = SerialChain::from_urdf_file(kUrdf, "", "flange");
  ChainWorkspace flange_ws(flange);
  EXPECT_EQ(flange.tip_link(), "flange");
  std::mt19937 rng(14);
  const Eigen::VectorXd q = random_q(flange, rng);
  EXPECT_LT((flange.fk(flange_ws, q).p - ec66_closed_form(q, 0.0).translation()).norm(), 1e-12);
  EXPECT_THROW((void)flange.fk_link(flange_ws, q, "tcp"), std::invalid_argument);
  EXPECT_THROW((void)flange.fk(flange_ws, Eigen::VectorXd::Zero(5)), std::invalid_argument);
}

TEST(SerialChainUrdf, RpyAndAxisOfAnyOriginMatchTheUrdfConvention) {
  // One revolute joint with a general origin and a skew axis, then a fixed offset.
  const std::string xml = robot(link("a") + link("b") + link("c") +
                                "<joint name=\"q\" type=\"revolute\"><parent link=\"a\"/><child link=\"b\"/>"
                                "<origin xyz=\"0.1 -0.2 0.3\" rpy=\"0.3 -0.7 1.1\"/><axis xyz=\"1 2 -2\"/>" +
                                kLimit +
                                "</joint><joint name=\"f\" type=\"fixed\"><parent link=\"b\"/><child link=\"c\"/>"
                                "<origin xyz=\"0 0.05 0\" rpy=\"-1.2 0.4 2.5\"/></joint>");
  ChainKinematics chain(SerialChain::from_urdf_string(xml, "skew.urdf"));
  EXPECT_EQ(chain.chain().tip_link(), "c");
  for (const double angle : {-0.9, 0.0, 0.4}) {
    const Iso expected = trans(0.1, -0.2, 0.3) * rpy(0.3, -0.7, 1.1) * rot(Vec3(1, 2, -2), angle) * trans(0, 0.05, 0) *
                         rpy(-1.2, 0.4, 2.5);
    const Pose p = chain.fk(Eigen::VectorXd::Constant(1, angle));
    EXPECT_LT((p.p - expected.translation()).norm(), 1e-12);
    EXPECT_LT(rotation_angle(p.q, Quat(expected.rotation())), 1e-9);
  }
}

TEST(SerialChainUrdf, ContinuousJointsAreUnlimited) {
  ChainKinematics chain(
      SerialChain::from_urdf_string(robot(link("a") + link("b") + joint("q", "continuous", "a", "b")), "c.urdf"));
  ASSERT_EQ(chain.chain().dof(), 1);
  EXPECT_TRUE(std::isinf(chain.chain().joints()[0].upper_rad));
  Eigen::VectorXd q;
  Pose target;
  target.p = Vec3(0, 0, 0.1);
  target.q = Quat(Eigen::AngleAxisd(3.0, Vec3::UnitZ()));
  EXPECT_TRUE(chain.ik(target, Eigen::VectorXd::Constant(1, 2.5), q));
  EXPECT_NEAR(q(0), 3.0, 1e-6);
}

TEST(SerialChainUrdf, BranchingTreeIsRejected) {
  expect_file_error("branch",
                    robot(link("a") + link("b") + link("c") + link("d") + joint("j1", "revolute", "a", "b", kLimit) +
                          joint("j2", "revolute", "b", "c", kLimit) + joint("j3", "revolute", "b", "d", kLimit)),
                    "not a serial chain: link 'b' branches");
  // Naming the tip does not help when the branch is on the way to it.
  expect_file_error("branch_tip",
                    robot(link("a") + link("b") + link("c") + link("d") + joint("j1", "revolute", "a", "b", kLimit) +
                          joint("j2", "revolute", "a", "c", kLimit) + joint("j3", "revolute", "b", "d", kLimit)),
                    "branches", "d");
}

TEST(SerialChainUrdf, PrismaticAndFloatingJointsAreRejected) {
  expect_file_error("prismatic",
                    robot(link("a") + link("b") + link("c") + joint("j1", "revolute", "a", "b", kLimit) +
                          joint("slide", "prismatic", "b", "c", kLimit)),
                    "joint 'slide' is prismatic");
  expect_file_error("floating", robot(link("a") + link("b") + joint("free", "floating", "a", "b")),
                    "joint 'free' is floating");
}

TEST(SerialChainUrdf, MissingTipOrNoJointsIsRejected) {
  const std::string two = robot(link("a") + link("b") + joint("j1", "revolute", "a", "b", kLimit));
  expect_file_error("missing_tip", two, "tip link 'tool0' not found", "tool0");
  expect_file_error("only_fixed", robot(link("a") + link("b") + joint("j1", "fixed", "a", "b")), "no revolute joint");
  try {
    (void)SerialChain::from_urdf_string(two, "inline.urdf", "nowhere");
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("inline.urdf: base link 'nowhere' not found"), std::string::npos) << e.what();
  }
}

TEST(SerialChainUrdf, MalformedXmlNamesTheFile) {
  expect_file_error("malformed", "<robot name=\"r\"><link name=\"a\"></robot", "malformed URDF");
  expect_file_error("undefined_parent", robot(link("b") + joint("j1", "revolute", "ghost", "b", kLimit)),
                    "malformed URDF");
  const std::filesystem::path missing = std::filesystem::temp_directory_path() / "hrcscan_no_such_robot.urdf";
  try {
    (void)SerialChain::from_urdf_file(missing);
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(missing.string() + ": cannot open"), std::string::npos) << e.what();
  }
}

TEST(SerialChainUrdf, MalformedHomeAnnotationIsRejected) {
  const std::string body = link("a") + link("b") + joint("j1", "revolute", "a", "b", kLimit);
  const SerialChain ok = SerialChain::from_urdf_string(
      "<?xml version=\"1.0\"?><!-- hrcscan: home_q_rad: [0.25] --><robot name=\"r\">" + body + "</robot>", "h.urdf");
  ASSERT_EQ(ok.home_q().size(), 1);
  EXPECT_DOUBLE_EQ(ok.home_q()(0), 0.25);
  EXPECT_EQ(SerialChain::from_urdf_string(robot(body), "h.urdf").home_q().size(), 0);
  EXPECT_THROW(
      (void)SerialChain::from_urdf_string(
          "<?xml version=\"1.0\"?><!-- hrcscan: home_q_rad: [x] --><robot name=\"r\">" + body + "</robot>", "h.urdf"),
      InputError);
  EXPECT_THROW(
      (void)SerialChain::from_urdf_string(
          "<?xml version=\"1.0\"?><!-- hrcscan: home_q_rad: [2.0] --><robot name=\"r\">" + body + "</robot>", "h.urdf"),
      InputError);  // outside [-1, 1]
}

}  // namespace
}  // namespace hrcscan
