#pragma once
// Forward kinematics, Jacobian and inverse kinematics of a serial chain read
// from a URDF: urdfdom parses, and our own code builds the KDL chain (not
// kdl_parser, which drags in ROS). Used by the simulator and by any robot
// driver that takes joint targets.
//
// Not thread-safe: solvers and scratch are preallocated members, so fk/ik
// allocate nothing after construction. Give each thread its own copy.

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/control/types.hpp"

namespace hrcscan {

/// One movable joint of the chain, as read from the URDF.
struct ChainJoint {
  std::string name;
  std::string child_link;
  Vec3 axis = Vec3::UnitZ();  ///< in the joint frame
  double lower_rad = 0.0;
  double upper_rad = 0.0;
  double velocity_rad_s = 0.0;  ///< URDF velocity limit
  double effort_nm = 0.0;       ///< URDF effort limit
};

struct IkOptions {
  int max_iterations = 100;
  double position_tolerance_m = 1e-6;
  double orientation_tolerance_rad = 1e-6;
  double damping = 1e-3;  ///< initial damped-least-squares λ (adapted by the gain ratio)
};

class SerialChain {
 public:
  /// Reads a URDF and extracts the chain from `base_link` to `tip_link`
  /// (empty: the root link and the single leaf). Throws InputError, naming the
  /// file, if the URDF is malformed, is not a serial chain of revolute joints
  /// (fixed joints are folded in), or the links are missing.
  static SerialChain from_urdf_file(const std::filesystem::path& path, const std::string& base_link = "",
                                    const std::string& tip_link = "");
  static SerialChain from_urdf_string(const std::string& xml, const std::string& name,
                                      const std::string& base_link = "", const std::string& tip_link = "");

  SerialChain(const SerialChain& other);
  SerialChain& operator=(const SerialChain& other);
  SerialChain(SerialChain&&) noexcept;
  SerialChain& operator=(SerialChain&&) noexcept;
  ~SerialChain();

  int dof() const;
  const std::vector<ChainJoint>& joints() const;
  /// Home joint configuration (rad) from the URDF annotation line
  /// `hrcscan: home_q_rad: [q1, ..., qn]` (in an XML comment), or empty if the
  /// URDF has none or it is for a different number of joints than this chain.
  /// A malformed or out-of-limits annotation throws InputError at load.
  const Eigen::VectorXd& home_q() const;
  const std::string& base_link() const;
  const std::string& tip_link() const;

  // fk, fk_link, jacobian and ik take q with dof() entries (rad); another size
  // throws std::invalid_argument (a programming error, not bad input).

  /// Pose of the tip link in the base link for joint positions q (rad).
  Pose fk(const Eigen::VectorXd& q) const;
  /// Pose of the frame of link `link` (any link on the chain, including fixed ones).
  Pose fk_link(const Eigen::VectorXd& q, const std::string& link) const;
  /// Geometric Jacobian (6 x dof) of the tip, rows [v; ω] in the base frame.
  Eigen::MatrixXd jacobian(const Eigen::VectorXd& q) const;
  /// Solves fk(q) = target starting from `seed`, within the joint limits:
  /// damped least squares (Levenberg–Marquardt), each step clamped to the
  /// limits; the seed picks the solution branch (seed from the last solution).
  /// Returns false (q holds the best iterate) if it did not converge.
  /// \param[in] target  tip pose in the base frame (m, unit quaternion)
  bool ik(const Pose& target, const Eigen::VectorXd& seed, Eigen::VectorXd& q,
          const IkOptions& options = IkOptions()) const;

 private:
  SerialChain();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hrcscan
