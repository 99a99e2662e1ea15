// Serial-chain kinematics: urdfdom parses the URDF, this file builds the KDL
// chain itself (fixed joints become KDL::Joint::None segments), and KDL's
// recursive solvers give FK and the Jacobian; IK is damped least squares with
// joint-limit clamping.
//
// Allocation: the model (SerialChain::Model) is built once and never changes;
// a copy of the KDL chain, all KDL solvers and scratch (joint array, Jacobian, IK vectors) are built once
// per ChainWorkspace. fk(), fk_link(), jacobian() and ik() allocate nothing
// (KDL's ChainFkSolverPos_recursive::JntToCart and ChainJntToJacSolver::JntToJac
// work in place; the 6x6 DLS system is fixed size); ik() resizes `q` only if its
// size differs (tests/unit/alloc/kinematics_no_alloc_test.cpp).

#include "core/robot/kinematics.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <console_bridge/console.h>
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/frames.hpp>
#include <kdl/jacobian.hpp>
#include <kdl/jntarray.hpp>
#include <kdl/joint.hpp>
#include <kdl/segment.hpp>
#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

#include "core/io/input_error.hpp"
#include "core/io/input_file.hpp"

namespace hrcscan {
namespace {

/// Collects urdfdom's error messages (console_bridge) while a parse runs, so
/// the InputError can say what urdfdom objected to instead of it printing to stderr.
class CapturingOutputHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char* /*filename*/, int /*line*/) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) {
      if (!text_.empty()) text_ += "; ";
      text_ += text;
    }
  }
  const std::string& text() const { return text_; }

 private:
  std::string text_;
};

urdf::ModelInterfaceSharedPtr parse_urdf(const std::string& xml, const std::string& name) {
  // console_bridge's handler is process-global: serialise the swap.
  static std::mutex mutex;
  std::lock_guard<std::mutex> lock(mutex);
  CapturingOutputHandler capture;
  console_bridge::useOutputHandler(&capture);
  urdf::ModelInterfaceSharedPtr model;
  std::string exception_text;
  try {
    model = urdf::parseURDF(xml);
  } catch (const std::exception& e) {
    exception_text = e.what();
  }
  console_bridge::restorePreviousOutputHandler();
  if (!model) {
    std::string why = !exception_text.empty() ? exception_text : capture.text();
    if (why.empty()) why = "unknown parse failure";
    throw InputError(name, "malformed URDF (" + why + ")");
  }
  // urdfdom accepts joints that form a loop (a joint whose parent is its child, or a ring
  // of links off the root): a link is then its own ancestor, the walks along the chain
  // never end, and the model's child_links form a shared_ptr cycle that never frees
  // (found by fuzz_urdf). Refuse it, after breaking the cycle.
  for (const auto& [link_name, link] : model->links_) {
    std::size_t steps = 0;
    for (urdf::LinkConstSharedPtr up = link->getParent(); up; up = up->getParent()) {
      if (up == link || ++steps > model->links_.size()) {
        for (auto& entry : model->links_) entry.second->child_links.clear();
        throw InputError(name, "malformed URDF (link '" + link_name + "' is its own ancestor: the joints form a loop)");
      }
    }
  }
  return model;
}

KDL::Frame to_kdl(const urdf::Pose& pose) {
  const urdf::Rotation& r = pose.rotation;
  return KDL::Frame(KDL::Rotation::Quaternion(r.x, r.y, r.z, r.w),
                    KDL::Vector(pose.position.x, pose.position.y, pose.position.z));
}

Pose to_pose(const KDL::Frame& f) {
  Mat3 R;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) R(i, j) = f.M(i, j);
  Pose pose;
  pose.p = Vec3(f.p.x(), f.p.y(), f.p.z());
  pose.q = Quat(R).normalized();
  return pose;
}

const char* joint_type_name(int type) {
  switch (type) {
    case urdf::Joint::REVOLUTE:
      return "revolute";
    case urdf::Joint::CONTINUOUS:
      return "continuous";
    case urdf::Joint::PRISMATIC:
      return "prismatic";
    case urdf::Joint::FLOATING:
      return "floating";
    case urdf::Joint::PLANAR:
      return "planar";
    case urdf::Joint::FIXED:
      return "fixed";
    default:
      return "unknown";
  }
}

/// Parses `hrcscan: home_q_rad: [a, b, ...]` if present. Empty if absent.
Eigen::VectorXd parse_home_annotation(const std::string& xml, const std::string& name) {
  static const std::string key = "hrcscan: home_q_rad:";
  const auto at = xml.find(key);
  if (at == std::string::npos) return {};
  const auto open = xml.find('[', at + key.size());
  const auto eol = xml.find('\n', at);
  const auto close = xml.find(']', at + key.size());
  if (open == std::string::npos || close == std::string::npos || close < open ||
      (eol != std::string::npos && close > eol))
    throw InputError(name, "annotation `" + key + "`: expected a list [q1, ..., qn] on one line");
  std::string body = xml.substr(open + 1, close - open - 1);
  std::replace(body.begin(), body.end(), ',', ' ');
  std::istringstream in(body);
  std::vector<double> values;
  std::string token;
  while (in >> token) {
    std::size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(token, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != token.size() || !std::isfinite(v))
      throw InputError(name, "annotation `" + key + "`: '" + token + "' is not a finite number (rad)");
    values.push_back(v);
  }
  Eigen::VectorXd q(static_cast<Eigen::Index>(values.size()));
  for (std::size_t i = 0; i < values.size(); ++i) q(static_cast<Eigen::Index>(i)) = values[i];
  return q;
}

}  // namespace

/// The immutable part: what the URDF says. Shared by every copy of a SerialChain
/// and by its workspaces, which compute on copies of `chain`, never on it.
struct SerialChain::Model {
  std::string name;  ///< file name (or caller's name) for messages
  std::string base;
  std::string tip;
  KDL::Chain chain;
  std::vector<ChainJoint> joints;
  Eigen::VectorXd lower;
  Eigen::VectorXd upper;
  Eigen::VectorXd home;
  /// Link name -> number of chain segments up to and including that link (0 = base).
  std::map<std::string, int, std::less<>> segments_to_link;

  /// Builds the chain from `base_link` to `tip_link` of a parsed model (empty:
  /// root and single leaf); throws InputError naming `name`.
  void build_chain(const urdf::ModelInterface& model, std::string base_link, std::string tip_link);
};

/// One thread's solvers and scratch, sized once for `model`.
struct ChainWorkspace::Data {
  explicit Data(std::shared_ptr<const SerialChain::Model> m)
      : model(std::move(m)), chain(model->chain), fk_solver(chain), jac_solver(chain) {
    const unsigned n = chain.getNrOfJoints();
    q_kdl.resize(n);
    jac.resize(n);
    q_try.resize(n);
    dq.resize(n);
  }

  std::shared_ptr<const SerialChain::Model> model;
  /// This workspace's own copy of the model's chain, which the solvers reference: a
  /// KDL::Joint caches its last pose in mutable members, so even a const KDL::Chain cannot
  /// be computed on by two threads at once.
  KDL::Chain chain;
  KDL::ChainFkSolverPos_recursive fk_solver;
  KDL::ChainJntToJacSolver jac_solver;
  KDL::JntArray q_kdl;
  KDL::Frame frame;
  KDL::Jacobian jac;
  Eigen::VectorXd q_try;
  Eigen::VectorXd dq;

  const KDL::Frame& fk_frame(const Eigen::VectorXd& q, int segment_count) {
    q_kdl.data = q;
    if (segment_count == 0) {
      frame = KDL::Frame::Identity();
    } else if (fk_solver.JntToCart(q_kdl, frame, segment_count) < 0) {
      throw std::runtime_error("SerialChain: KDL forward kinematics failed");
    }
    return frame;
  }

  /// 6-vector error [p_target - p; rotation vector of R_target R^T], both in the base frame.
  Eigen::Matrix<double, 6, 1> pose_error(const Pose& target, const Eigen::VectorXd& q) {
    const KDL::Frame& f = fk_frame(q, -1);
    const Pose current = to_pose(f);
    Eigen::Matrix<double, 6, 1> e;
    e.head<3>() = target.p - current.p;
    // Eigen's AngleAxis of a quaternion takes the short way: angle in [0, π].
    const Eigen::AngleAxisd aa(target.q.normalized() * current.q.conjugate());
    e.tail<3>() = aa.angle() * aa.axis();
    return e;
  }
};

namespace {

/// The workspace's data after checking it was built for `model` and `q` has one entry per joint.
ChainWorkspace::Data& checked(ChainWorkspace::Data* ws, const SerialChain::Model& model, const Eigen::VectorXd& q,
                              const char* what) {
  if (!ws || ws->model.get() != &model)
    throw std::invalid_argument(std::string("SerialChain::") + what + ": the workspace was built for another chain");
  if (q.size() != static_cast<Eigen::Index>(model.joints.size()))
    throw std::invalid_argument(std::string("SerialChain::") + what + ": q has " + std::to_string(q.size()) +
                                " entries, the chain has " + std::to_string(model.joints.size()) + " joints");
  return *ws;
}

}  // namespace

SerialChain::SerialChain(std::shared_ptr<const Model> model) : model_(std::move(model)) {}

ChainWorkspace::ChainWorkspace(const SerialChain& chain) : data_(std::make_unique<Data>(chain.model_)) {}
ChainWorkspace::ChainWorkspace(const ChainWorkspace& other)
    : data_(other.data_ ? std::make_unique<Data>(other.data_->model) : nullptr) {}
ChainWorkspace& ChainWorkspace::operator=(const ChainWorkspace& other) {
  if (this != &other) data_ = other.data_ ? std::make_unique<Data>(other.data_->model) : nullptr;
  return *this;
}
ChainWorkspace::ChainWorkspace(ChainWorkspace&&) noexcept = default;
ChainWorkspace& ChainWorkspace::operator=(ChainWorkspace&&) noexcept = default;
ChainWorkspace::~ChainWorkspace() = default;

SerialChain SerialChain::from_urdf_file(const std::filesystem::path& path, const std::string& base_link,
                                        const std::string& tip_link) {
  return from_urdf_string(read_input_file(path, "URDF file"), path.string(), base_link, tip_link);
}

SerialChain SerialChain::from_urdf_string(const std::string& xml, const std::string& name, const std::string& base_link,
                                          const std::string& tip_link) {
  const urdf::ModelInterfaceSharedPtr model = parse_urdf(xml, name);
  auto built = std::make_shared<Model>();
  Model& impl = *built;
  impl.name = name;
  impl.build_chain(*model, base_link, tip_link);

  Eigen::VectorXd home = parse_home_annotation(xml, name);
  const bool full_chain = impl.base == model->getRoot()->name;
  const int dof = static_cast<int>(impl.joints.size());
  if (home.size() == dof && full_chain) {
    for (int i = 0; i < dof; ++i) {
      if (home(i) < impl.lower(i) || home(i) > impl.upper(i))
        throw InputError(name, "annotation `hrcscan: home_q_rad:`: entry " + std::to_string(i + 1) + " (" +
                                   std::to_string(home(i)) + " rad) is outside the limits of joint '" +
                                   impl.joints[static_cast<std::size_t>(i)].name + "'");
    }
    impl.home = home;
  }
  return SerialChain(std::move(built));
}

void SerialChain::Model::build_chain(const urdf::ModelInterface& model, std::string base_link, std::string tip_link) {
  const urdf::LinkConstSharedPtr root = model.getRoot();
  if (!root) throw InputError(name, "URDF has no root link");
  if (base_link.empty()) base_link = root->name;
  const urdf::LinkConstSharedPtr base_ptr = model.getLink(base_link);
  if (!base_ptr) throw InputError(name, "base link '" + base_link + "' not found in the URDF");

  if (tip_link.empty()) {
    // The single leaf below the base; more than one leaf is a branching tree.
    urdf::LinkConstSharedPtr link = base_ptr;
    while (!link->child_links.empty()) {
      if (link->child_links.size() > 1)
        throw InputError(name, "not a serial chain: link '" + link->name + "' branches into '" +
                                   link->child_links[0]->name + "' and '" + link->child_links[1]->name + "'");
      link = link->child_links[0];
    }
    tip_link = link->name;
  }
  const urdf::LinkConstSharedPtr tip_ptr = model.getLink(tip_link);
  if (!tip_ptr) throw InputError(name, "tip link '" + tip_link + "' not found in the URDF");

  // Walk up from the tip to the base.
  std::vector<urdf::LinkConstSharedPtr> path;  // tip ... first link below the base
  for (urdf::LinkConstSharedPtr link = tip_ptr; link->name != base_link;) {
    path.push_back(link);
    const urdf::LinkConstSharedPtr parent = link->getParent();
    if (!parent) throw InputError(name, "tip link '" + tip_link + "' is not below base link '" + base_link + "'");
    link = parent;
  }
  std::reverse(path.begin(), path.end());

  // Every link from the base to the tip (tip excluded) must have exactly one child.
  std::vector<urdf::LinkConstSharedPtr> upper_links{base_ptr};
  upper_links.insert(upper_links.end(), path.begin(), path.end());
  upper_links.pop_back();
  for (const auto& link : upper_links) {
    if (link->child_links.size() > 1) {
      std::string children;
      for (const auto& c : link->child_links) children += (children.empty() ? "'" : ", '") + c->name + "'";
      throw InputError(name, "not a serial chain: link '" + link->name + "' branches into " + children);
    }
  }

  this->base = base_link;
  this->tip = tip_link;
  this->segments_to_link.emplace(base_link, 0);
  std::vector<double> lower_limits;
  std::vector<double> upper_limits;
  int segment = 0;
  for (const auto& link : path) {
    const urdf::JointConstSharedPtr joint = link->parent_joint;
    if (!joint) throw InputError(name, "link '" + link->name + "' has no parent joint");
    const KDL::Frame origin = to_kdl(joint->parent_to_joint_origin_transform);
    KDL::Joint kdl_joint(joint->name, KDL::Joint::None);
    if (joint->type == urdf::Joint::REVOLUTE || joint->type == urdf::Joint::CONTINUOUS) {
      Vec3 axis(joint->axis.x, joint->axis.y, joint->axis.z);
      if (!(axis.norm() > 1e-12) || !axis.allFinite())
        throw InputError(name, "joint '" + joint->name + "': axis must be a non-zero vector");
      axis.normalize();
      // KDL wants the axis and its origin in the parent segment's frame: the
      // segment pose is then origin * Rot(axis_joint, q), exactly URDF's convention.
      const KDL::Vector axis_parent = origin.M * KDL::Vector(axis.x(), axis.y(), axis.z());
      kdl_joint = KDL::Joint(joint->name, origin.p, axis_parent, KDL::Joint::RotAxis);
      ChainJoint cj;
      cj.name = joint->name;
      cj.child_link = link->name;
      cj.axis = axis;
      if (joint->type == urdf::Joint::REVOLUTE) {
        if (!joint->limits) throw InputError(name, "revolute joint '" + joint->name + "' has no <limit>");
        cj.lower_rad = joint->limits->lower;
        cj.upper_rad = joint->limits->upper;
        if (!(cj.lower_rad <= cj.upper_rad)) throw InputError(name, "joint '" + joint->name + "': limit lower > upper");
      } else {
        cj.lower_rad = -std::numeric_limits<double>::infinity();
        cj.upper_rad = std::numeric_limits<double>::infinity();
      }
      if (joint->limits) {
        cj.velocity_rad_s = joint->limits->velocity;
        cj.effort_nm = joint->limits->effort;
      }
      lower_limits.push_back(cj.lower_rad);
      upper_limits.push_back(cj.upper_rad);
      this->joints.push_back(cj);
    } else if (joint->type != urdf::Joint::FIXED) {
      throw InputError(name, "joint '" + joint->name + "' is " + joint_type_name(joint->type) +
                                 ": only revolute, continuous and fixed joints are supported");
    }
    this->chain.addSegment(KDL::Segment(link->name, kdl_joint, origin));
    this->segments_to_link.emplace(link->name, ++segment);
  }
  if (this->joints.empty())
    throw InputError(name, "chain from '" + base_link + "' to '" + tip_link + "' has no revolute joint");
  this->lower = Eigen::Map<const Eigen::VectorXd>(lower_limits.data(), static_cast<Eigen::Index>(lower_limits.size()));
  this->upper = Eigen::Map<const Eigen::VectorXd>(upper_limits.data(), static_cast<Eigen::Index>(upper_limits.size()));
}

int SerialChain::dof() const { return static_cast<int>(model_->joints.size()); }
const std::vector<ChainJoint>& SerialChain::joints() const { return model_->joints; }
const std::string& SerialChain::base_link() const { return model_->base; }
const std::string& SerialChain::tip_link() const { return model_->tip; }
const Eigen::VectorXd& SerialChain::home_q() const { return model_->home; }

Pose SerialChain::fk(ChainWorkspace& ws, const Eigen::VectorXd& q) const {
  return to_pose(checked(ws.data_.get(), *model_, q, "fk").fk_frame(q, -1));
}

Pose SerialChain::fk_link(ChainWorkspace& ws, const Eigen::VectorXd& q, const std::string& link) const {
  ChainWorkspace::Data& m = checked(ws.data_.get(), *model_, q, "fk_link");
  const auto it = model_->segments_to_link.find(link);
  if (it == model_->segments_to_link.end())
    throw std::invalid_argument("SerialChain::fk_link: link '" + link + "' is not on the chain from '" + model_->base +
                                "' to '" + model_->tip + "'");
  return to_pose(m.fk_frame(q, it->second));
}

const ChainJacobian& SerialChain::jacobian(ChainWorkspace& ws, const Eigen::VectorXd& q) const {
  ChainWorkspace::Data& m = checked(ws.data_.get(), *model_, q, "jacobian");
  m.q_kdl.data = q;
  if (m.jac_solver.JntToJac(m.q_kdl, m.jac) < 0) throw std::runtime_error("SerialChain: KDL Jacobian failed");
  return m.jac.data;  // rows [v; ω], reference point at the tip, base-frame axes
}

bool SerialChain::ik(ChainWorkspace& ws, const Pose& target, const Eigen::VectorXd& seed, Eigen::VectorXd& q,
                     const IkOptions& options) const {
  ChainWorkspace::Data& m = checked(ws.data_.get(), *model_, seed, "ik");
  const Model& model = *model_;
  constexpr double kMaxJointStep = 0.5;  // rad per iteration: keeps far seeds from jumping branches
  constexpr double kMinDamping = 1e-9;   // near convergence: Gauss-Newton, quadratic even near singularities
  constexpr double kMaxDamping = 1e6;
  if (q.size() != seed.size()) q.resize(seed.size());
  q = seed.cwiseMax(model.lower).cwiseMin(model.upper);

  const auto converged = [&](const Eigen::Matrix<double, 6, 1>& e) {
    return e.head<3>().norm() <= options.position_tolerance_m &&
           e.tail<3>().norm() <= options.orientation_tolerance_rad;
  };
  Eigen::Matrix<double, 6, 1> e = m.pose_error(target, q);
  double cost = e.squaredNorm();
  double lambda = options.damping;
  double nu = 2.0;
  for (int it = 0; it < options.max_iterations; ++it) {
    if (converged(e)) return true;
    m.q_kdl.data = q;
    if (m.jac_solver.JntToJac(m.q_kdl, m.jac) < 0) return false;
    // Damped least squares: dq = Jᵀ (J Jᵀ + λ² I)⁻¹ e.
    Eigen::Matrix<double, 6, 6> A;
    A.noalias() = m.jac.data * m.jac.data.transpose();
    A.diagonal().array() += lambda * lambda;
    const Eigen::Matrix<double, 6, 1> y = A.ldlt().solve(e);
    m.dq.noalias() = m.jac.data.transpose() * y;
    const double largest = m.dq.cwiseAbs().maxCoeff();
    if (largest > kMaxJointStep) m.dq *= kMaxJointStep / largest;
    m.q_try = (q + m.dq).cwiseMax(model.lower).cwiseMin(model.upper);
    m.dq = m.q_try - q;  // the step actually taken, after clamping
    const Eigen::Matrix<double, 6, 1> e_try = m.pose_error(target, m.q_try);
    const double cost_try = e_try.squaredNorm();
    // λ follows the gain ratio ρ = actual / predicted decrease (Nielsen's rule):
    // this keeps the damping where it makes progress instead of oscillating.
    Eigen::Matrix<double, 6, 1> e_pred;
    e_pred.noalias() = e - m.jac.data * m.dq;
    const double predicted = cost - e_pred.squaredNorm();
    const double rho = predicted > 0.0 ? (cost - cost_try) / predicted : -1.0;
    if (rho > 0.0 && cost_try < cost) {
      q = m.q_try;
      e = e_try;
      cost = cost_try;
      const double t = 2.0 * rho - 1.0;
      lambda = std::max(lambda * std::max(1.0 / 3.0, std::sqrt(std::max(0.0, 1.0 - t * t * t))), kMinDamping);
      nu = 2.0;
    } else {
      lambda *= std::sqrt(nu);  // λ² grows by ν
      nu *= 2.0;
      if (lambda > kMaxDamping) break;  // no descent left: stuck at a limit or a local minimum
    }
  }
  return converged(e);
}

}  // namespace hrcscan
