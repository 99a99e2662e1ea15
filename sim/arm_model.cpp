#include "sim/arm_model.hpp"

#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "core/io/input_error.hpp"

namespace hrcscan::sim {
namespace {

Pose to_pose(const urdf::Pose& p) {
  Pose out;
  out.p = Vec3(p.position.x, p.position.y, p.position.z);
  double x, y, z, w;
  p.rotation.getQuaternion(x, y, z, w);
  out.q = Quat(w, x, y, z).normalized();
  return out;
}

Pose compose(const Pose& a, const Pose& b) {
  Pose out;
  out.p = a.p + a.q * b.p;
  out.q = (a.q * b.q).normalized();
  return out;
}

/// One rigid piece folded into a body: mass, centre and inertia in the body frame.
struct Piece {
  double mass = 0.0;
  Vec3 com = Vec3::Zero();
  Mat3 inertia = Mat3::Zero();
};

void combine(ArmBody& body, const std::vector<Piece>& pieces) {
  double m = 0.0;
  Vec3 mc = Vec3::Zero();
  for (const auto& p : pieces) {
    m += p.mass;
    mc += p.mass * p.com;
  }
  if (m <= 0.0) {
    // Bullet needs a mass on every body; a massless one gets a token mass.
    body.mass_kg = 1e-4;
    body.com = Vec3::Zero();
    body.inertia = Mat3::Identity() * 1e-9;
    return;
  }
  const Vec3 c = mc / m;
  Mat3 inertia = Mat3::Zero();
  for (const auto& p : pieces) {
    const Vec3 d = p.com - c;
    inertia += p.inertia + p.mass * (d.squaredNorm() * Mat3::Identity() - d * d.transpose());
  }
  body.mass_kg = m;
  body.com = c;
  body.inertia = inertia;
}

bool parse_home_q(const std::string& xml, JointVector& q) {
  const std::string key = "hrcscan: home_q_rad:";
  const auto at = xml.find(key);
  if (at == std::string::npos) return false;
  const auto open = xml.find('[', at);
  const auto close = xml.find(']', at);
  if (open == std::string::npos || close == std::string::npos || close < open) return false;
  std::string list = xml.substr(open + 1, close - open - 1);
  for (char& ch : list)
    if (ch == ',') ch = ' ';
  std::istringstream in(list);
  for (int i = 0; i < 6; ++i)
    if (!(in >> q[i])) return false;
  return true;
}

}  // namespace

Vec3 ArmModel::load_com_SS() const { return R_probe_SS().transpose() * bodies.back().com; }

ArmModel parse_arm_model(const std::string& xml, const std::string& name, const std::string& tcp_link,
                         const std::string& ft_joint) {
  const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDF(xml);
  if (!urdf) throw InputError(name, "not a valid URDF (urdfdom could not parse it)");
  const urdf::LinkConstSharedPtr root = urdf->getRoot();
  if (!root) throw InputError(name, "URDF has no root link");

  ArmModel model;
  model.source = name;
  model.base_link = root->name;
  model.tcp_link = tcp_link;
  model.ft_joint = ft_joint;
  model.base.name = root->name;

  std::vector<std::vector<Piece>> pieces(1);  // [0]: base, then one per body
  ArmBody* current = &model.base;
  Pose link_in_body;  // the current URDF link's frame in the current body's frame
  int revolute = 0;
  bool below_sensor = false;
  bool tcp_found = false;

  auto add_link = [&](const urdf::Link& link) {
    if (link.inertial) {
      const Pose inertial = compose(link_in_body, to_pose(link.inertial->origin));
      const auto& in = *link.inertial;
      Mat3 I;
      I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
      const Mat3 R = inertial.q.toRotationMatrix();
      pieces.back().push_back(Piece{in.mass, inertial.p, R * I * R.transpose()});
    }
    if (below_sensor) {
      for (const auto& col : link.collision_array) {
        if (!col || !col->geometry || col->geometry->type != urdf::Geometry::SPHERE) continue;
        const double r = static_cast<const urdf::Sphere&>(*col->geometry).radius;
        if (r > model.tip_radius_m) {
          model.tip_radius_m = r;
          model.tip_center_in_probe = compose(link_in_body, to_pose(col->origin)).p;
        }
      }
    }
    if (link.name == tcp_link) {
      if (!below_sensor)
        throw InputError(name, "the tool link '" + tcp_link + "' is not below the F/T joint '" + ft_joint + "'");
      model.tcp_in_probe = link_in_body;
      tcp_found = true;
    }
  };

  add_link(*root);
  urdf::LinkConstSharedPtr link = root;
  while (!link->child_joints.empty()) {
    if (link->child_joints.size() > 1)
      throw InputError(name, "not a serial chain: link '" + link->name + "' has " +
                                 std::to_string(link->child_joints.size()) + " child joints");
    const urdf::Joint& joint = *link->child_joints.front();
    const urdf::LinkConstSharedPtr child = urdf->getLink(joint.child_link_name);
    if (!child) throw InputError(name, "joint '" + joint.name + "' names a missing child link");
    const Pose child_in_body = compose(link_in_body, to_pose(joint.parent_to_joint_origin_transform));
    if (joint.type == urdf::Joint::REVOLUTE) {
      if (below_sensor)
        throw InputError(name, "revolute joint '" + joint.name + "' below the F/T joint '" + ft_joint + "'");
      if (!joint.limits) throw InputError(name, "revolute joint '" + joint.name + "' has no <limit>");
      ArmBody body;
      body.name = child->name;
      body.joint_name = joint.name;
      body.revolute = true;
      body.joint_in_parent = child_in_body;
      const Vec3 axis(joint.axis.x, joint.axis.y, joint.axis.z);
      if (axis.norm() < 1e-9) throw InputError(name, "joint '" + joint.name + "' has a zero axis");
      body.axis = axis.normalized();
      body.lower_rad = joint.limits->lower;
      body.upper_rad = joint.limits->upper;
      body.velocity_rad_s = joint.limits->velocity;
      body.effort_nm = joint.limits->effort;
      if (body.velocity_rad_s <= 0.0 || body.effort_nm <= 0.0 || body.upper_rad <= body.lower_rad)
        throw InputError(name, "joint '" + joint.name + "': limits need lower < upper, velocity > 0, effort > 0");
      model.bodies.push_back(body);
      pieces.emplace_back();
      current = &model.bodies.back();
      link_in_body = Pose();
      ++revolute;
    } else if (joint.type == urdf::Joint::FIXED) {
      if (joint.name == ft_joint) {
        if (revolute != 6)
          throw InputError(name, "the F/T joint '" + ft_joint + "' must follow the six revolute joints (found " +
                                     std::to_string(revolute) + " before it)");
        ArmBody body;
        body.name = child->name;
        body.joint_name = joint.name;
        body.revolute = false;
        body.joint_in_parent = child_in_body;
        model.bodies.push_back(body);
        pieces.emplace_back();
        current = &model.bodies.back();
        link_in_body = Pose();
        below_sensor = true;
      } else {
        link_in_body = child_in_body;
      }
    } else {
      throw InputError(name, "joint '" + joint.name +
                                 "' is neither revolute nor fixed: not a serial chain of "
                                 "revolute joints");
    }
    add_link(*child);
    link = child;
  }
  (void)current;
  if (revolute != 6) throw InputError(name, "expected 6 revolute joints, found " + std::to_string(revolute));
  if (!below_sensor) throw InputError(name, "no fixed F/T joint named '" + ft_joint + "'");
  if (!tcp_found) throw InputError(name, "the chain does not end at the tool link '" + tcp_link + "'");
  if (link->name != tcp_link)
    throw InputError(name, "the chain ends at '" + link->name + "', not at the tool link '" + tcp_link + "'");
  if (model.tip_radius_m <= 0.0)
    throw InputError(name, "no sphere collider (the rounded probe tip) below the F/T joint '" + ft_joint + "'");

  combine(model.base, pieces[0]);
  for (std::size_t i = 0; i < model.bodies.size(); ++i) combine(model.bodies[i], pieces[i + 1]);
  model.has_home_q = parse_home_q(xml, model.home_q);
  return model;
}

ArmModel load_arm_model(const std::filesystem::path& urdf, const std::string& tcp_link, const std::string& ft_joint) {
  std::ifstream in(urdf);
  if (!in) throw InputError(urdf.string(), "cannot open file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_arm_model(ss.str(), urdf.string(), tcp_link, ft_joint);
}

}  // namespace hrcscan::sim
