#pragma once
// The arm as the physics engine needs it, read from a URDF with urdfdom: one
// rigid body per revolute joint, plus one body for everything below the F/T
// sensor joint (the probe: what the sensor carries). Fixed links are folded
// into the body they hang from, their masses and inertias combined, so the
// multibody has exactly the joints that move plus the one fixed joint across
// which the sensor's wrench is read.
//
// Bullet needs a diagonal inertia in each body frame (the URDF link frame);
// off-diagonal terms of the combined inertia are dropped (the arm links are
// light and the probe's inertia is diagonal in its frame).

#include <filesystem>
#include <string>
#include <vector>

#include "core/control/types.hpp"
#include "core/robot/interfaces.hpp"

namespace hrcscan::sim {

/// One rigid body of the multibody.
struct ArmBody {
  std::string name;           ///< the URDF link whose frame is this body's frame
  std::string joint_name;     ///< the joint that connects it to its parent
  bool revolute = true;       ///< false: the fixed F/T sensor joint
  Pose joint_in_parent;       ///< this body's frame in the parent body's frame at q = 0
  Vec3 axis = Vec3::UnitZ();  ///< joint axis in this body's frame (unit)
  double lower_rad = 0.0, upper_rad = 0.0;
  double velocity_rad_s = 0.0, effort_nm = 0.0;
  double mass_kg = 0.0;
  Vec3 com = Vec3::Zero();      ///< centre of mass in this body's frame
  Mat3 inertia = Mat3::Zero();  ///< about the centre of mass, in this body's frame
};

struct ArmModel {
  std::string source;  ///< the file (or name) it was read from
  std::string base_link;
  std::string tcp_link;
  std::string ft_joint;
  ArmBody base;                 ///< the fixed base (joint fields unused)
  std::vector<ArmBody> bodies;  ///< the six revolute bodies, then the probe body
  // Below the sensor (all in the probe body's frame, whose origin is the sensor joint).
  Pose tcp_in_probe;          ///< RE in the probe body frame
  double tip_radius_m = 0.0;  ///< the rounded tip: the largest sphere collider below the sensor
  Vec3 tip_center_in_probe = Vec3::Zero();
  /// The home configuration (a `hrcscan: home_q_rad: [...]` line in the URDF), zeros if absent.
  JointVector home_q = JointVector::Zero();
  bool has_home_q = false;

  int probe_index() const { return static_cast<int>(bodies.size()) - 1; }
  /// The load the sensor carries: mass (kg) and centre of gravity in SS (SS: the
  /// sensor joint's origin with RE's orientation).
  double load_mass_kg() const { return bodies.back().mass_kg; }
  Vec3 load_com_SS() const;
  /// R_probe_SS: SS has RE's axes.
  Mat3 R_probe_SS() const { return tcp_in_probe.q.toRotationMatrix(); }
};

/// Reads the arm. Throws InputError naming the file if the URDF is malformed or
/// is not a serial chain of six revolute joints ending at `tcp_link`, if
/// `ft_joint` is not a fixed joint below the last revolute joint, or if no
/// sphere collider (the rounded tip) hangs below the sensor.
ArmModel load_arm_model(const std::filesystem::path& urdf, const std::string& tcp_link = "tcp",
                        const std::string& ft_joint = "probe_joint");
ArmModel parse_arm_model(const std::string& xml, const std::string& name, const std::string& tcp_link = "tcp",
                         const std::string& ft_joint = "probe_joint");

}  // namespace hrcscan::sim
