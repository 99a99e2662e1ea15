#pragma once
// Forward kinematics, Jacobian and inverse kinematics of a serial chain read
// from a URDF: urdfdom parses, and our own code builds the KDL chain (not
// kdl_parser, which drags in ROS). Used by the simulator and by any robot
// driver that takes joint targets.
//
// Model and data, as Pinocchio splits them: a SerialChain is the immutable model
// (joints, limits, the KDL chain), cheap to copy (copies share it) and safe to
// share between threads; a ChainWorkspace is one thread's KDL solvers and
// scratch, built once from the chain and passed to fk/ik/jacobian, which then
// allocate nothing. ChainKinematics bundles a chain with a workspace of its own
// for single-threaded callers.
//
//   const SerialChain chain = SerialChain::from_urdf_file(urdf, "", "tcp");  // shared
//   ChainWorkspace ws(chain);                                                // per thread
//   const Pose tcp = chain.fk(ws, q);
//   chain.ik(ws, target, seed, q_out);

#include <filesystem>
#include <memory>
#include <string>
#include <utility>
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

/// The tip's geometric Jacobian: rows [v; ω] in the base frame, one column per joint.
using ChainJacobian = Eigen::Matrix<double, 6, Eigen::Dynamic>;

class ChainWorkspace;

/// The chain as a model: immutable once loaded. Copies share one model; every
/// const member may be called from any number of threads at once, each with its
/// own ChainWorkspace.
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

  int dof() const;
  const std::vector<ChainJoint>& joints() const;
  /// Home joint configuration (rad) from the URDF annotation line
  /// `hrcscan: home_q_rad: [q1, ..., qn]` (in an XML comment), or empty if the
  /// URDF has none or it is for a different number of joints than this chain.
  /// A malformed or out-of-limits annotation throws InputError at load.
  const Eigen::VectorXd& home_q() const;
  const std::string& base_link() const;
  const std::string& tip_link() const;

  // fk, fk_link, jacobian and ik take a workspace built from this chain (or a copy
  // of it) and q with dof() entries (rad); another size or another chain's
  // workspace throws std::invalid_argument (a programming error, not bad input).
  // With such arguments they allocate nothing.

  /// Pose of the tip link in the base link for joint positions q (rad).
  Pose fk(ChainWorkspace& ws, const Eigen::VectorXd& q) const;
  /// Pose of the frame of link `link` (any link on the chain, including fixed ones).
  Pose fk_link(ChainWorkspace& ws, const Eigen::VectorXd& q, const std::string& link) const;
  /// Geometric Jacobian (6 x dof) of the tip, rows [v; ω] in the base frame. The
  /// reference is into `ws`: valid until its next use.
  const ChainJacobian& jacobian(ChainWorkspace& ws, const Eigen::VectorXd& q) const;
  /// Solves fk(q) = target starting from `seed`, within the joint limits:
  /// damped least squares (Levenberg–Marquardt), each step clamped to the
  /// limits; the seed picks the solution branch (seed from the last solution).
  /// Returns false (q holds the best iterate) if it did not converge. `q` is
  /// resized (an allocation) only if its size is not dof().
  /// \param[in] target  tip pose in the base frame (m, unit quaternion)
  bool ik(ChainWorkspace& ws, const Pose& target, const Eigen::VectorXd& seed, Eigen::VectorXd& q,
          const IkOptions& options = IkOptions()) const;

  struct Model;  ///< opaque (kinematics.cpp)

 private:
  friend class ChainWorkspace;
  explicit SerialChain(std::shared_ptr<const Model> model);
  std::shared_ptr<const Model> model_;  ///< null only once moved from
};

/// One thread's KDL chain, solvers and scratch for a chain, all allocated here (KDL
/// caches each joint's last pose inside the chain: a workspace computes on a copy of
/// its own). It keeps the chain's model alive. Copying gives a new workspace for the
/// same chain.
class ChainWorkspace {
 public:
  explicit ChainWorkspace(const SerialChain& chain);
  ChainWorkspace(const ChainWorkspace& other);
  ChainWorkspace& operator=(const ChainWorkspace& other);
  ChainWorkspace(ChainWorkspace&&) noexcept;
  ChainWorkspace& operator=(ChainWorkspace&&) noexcept;
  ~ChainWorkspace();

  struct Data;  ///< opaque (kinematics.cpp)

 private:
  friend class SerialChain;
  std::unique_ptr<Data> data_;  ///< null only once moved from
};

/// A chain with a workspace of its own, for callers on one thread: the chain's
/// fk/ik/jacobian without the workspace argument (not thread-safe; a copy has its
/// own workspace and shares the model).
class ChainKinematics {
 public:
  explicit ChainKinematics(SerialChain chain) : chain_(std::move(chain)), ws_(chain_) {}

  const SerialChain& chain() const { return chain_; }
  Pose fk(const Eigen::VectorXd& q) { return chain_.fk(ws_, q); }
  Pose fk_link(const Eigen::VectorXd& q, const std::string& link) { return chain_.fk_link(ws_, q, link); }
  const ChainJacobian& jacobian(const Eigen::VectorXd& q) { return chain_.jacobian(ws_, q); }
  bool ik(const Pose& target, const Eigen::VectorXd& seed, Eigen::VectorXd& q, const IkOptions& options = IkOptions()) {
    return chain_.ik(ws_, target, seed, q, options);
  }

 private:
  SerialChain chain_;
  ChainWorkspace ws_;
};

}  // namespace hrcscan
