#include "sim/mujoco_scene.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace hrcscan::sim {
namespace {

std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}
std::string vec(const Vec3& v) { return num(v.x()) + " " + num(v.y()) + " " + num(v.z()); }
std::string quat(const Quat& q) { return num(q.w()) + " " + num(q.x()) + " " + num(q.y()) + " " + num(q.z()); }

// Bullet's floor for a diagonal inertia entry (arm_physics.cpp), so both engines get the same bodies.
std::string diag_inertia(const Mat3& I) {
  return num(std::max(I(0, 0), 1e-9)) + " " + num(std::max(I(1, 1), 1e-9)) + " " + num(std::max(I(2, 2), 1e-9));
}

void inertial(std::ostringstream& x, const ArmBody& b) {
  x << "<inertial pos=\"" << vec(b.com) << "\" mass=\"" << num(b.mass_kg) << "\" diaginertia=\""
    << diag_inertia(b.inertia) << "\"/>\n";
}

}  // namespace

double mujoco_contact_impedance(double damping_ns_per_m, double inv_weight, double dt_s) {
  // B·dt = c·(1 − d)·Â·dt/d <= 0.5  <=>  d >= x/(0.5 + x), x = c·Â·dt.
  const double x = std::max(0.0, damping_ns_per_m) * inv_weight * dt_s;
  return std::clamp(x / (0.5 + x), 0.05, 0.9);
}

SoftContactParams mujoco_soft_contact(double stiffness_n_per_m, double damping_ns_per_m, double inv_weight,
                                      double impedance) {
  SoftContactParams p;
  const double scale = (1.0 - impedance) * inv_weight;
  p.solref[0] = -stiffness_n_per_m * scale;
  p.solref[1] = -damping_ns_per_m * scale;
  p.solimp[0] = impedance;
  p.solimp[1] = impedance;
  return p;
}

SkinHeightField sample_skin(const Phantom& phantom, double cell_m) {
  const PhantomSpec& s = phantom.spec();
  SkinHeightField f;
  f.half_u_m = s.half_length_u_m;
  f.half_v_m = s.half_length_v_m;
  f.ncol = std::max(2, static_cast<int>(std::lround(2.0 * f.half_u_m / cell_m)) + 1);
  f.nrow = std::max(2, static_cast<int>(std::lround(2.0 * f.half_v_m / cell_m)) + 1);
  std::vector<double> h(static_cast<std::size_t>(f.nrow) * f.ncol);
  f.z_min_m = 1e30;
  f.z_max_m = -1e30;
  for (int r = 0; r < f.nrow; ++r)
    for (int c = 0; c < f.ncol; ++c) {
      const double u = (2.0 * c / (f.ncol - 1) - 1.0) * f.half_u_m;
      const double v = (2.0 * r / (f.nrow - 1) - 1.0) * f.half_v_m;
      const double z = phantom.height_PH(u, v);
      h[static_cast<std::size_t>(r) * f.ncol + c] = z;
      f.z_min_m = std::min(f.z_min_m, z);
      f.z_max_m = std::max(f.z_max_m, z);
    }
  if (f.z_max_m - f.z_min_m < 1e-6) f.z_max_m = f.z_min_m + 1e-6;  // a flat skin: MuJoCo needs a height range
  f.elevation.resize(h.size());
  for (std::size_t i = 0; i < h.size(); ++i)
    f.elevation[i] = static_cast<float>((h[i] - f.z_min_m) / (f.z_max_m - f.z_min_m));
  return f;
}

std::string make_mujoco_mjcf(const ArmModel& model, const Phantom* phantom, const SkinHeightField* skin,
                             const MujocoSceneOptions& options) {
  std::ostringstream x;
  x << "<mujoco model=\"hrcscan " << model.source << "\">\n"
    << "<compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n"
    // Euler as Bullet's semi-implicit step; the friction from the no-slip pass (mujoco_scene.hpp).
    << "<option timestep=\"" << num(options.dt_s) << "\" gravity=\"0 0 " << num(-options.gravity_m_s2)
    << "\" integrator=\"Euler\" cone=\"elliptic\" impratio=\"" << num(kMujocoImpratio) << "\" noslip_iterations=\""
    << kMujocoNoslipIterations << "\"/>\n"
    << "<size nconmax=\"120\" njmax=\"600\"/>\n";
  if (phantom && skin) {
    x << "<asset><hfield name=\"skin\" nrow=\"" << skin->nrow << "\" ncol=\"" << skin->ncol << "\" size=\""
      << num(skin->half_u_m) << " " << num(skin->half_v_m) << " " << num(skin->z_max_m - skin->z_min_m)
      << " 0.15\"/></asset>\n";
  }
  x << "<worldbody>\n";
  if (phantom && skin) {
    // The height field's z = 0 is the lowest skin sample: PH's origin lowered by z_min, in PH's axes.
    const Vec3 origin = phantom->to_RB(Vec3(0, 0, skin->z_min_m));
    x << "<geom name=\"" << kMjSkinGeom << "\" type=\"hfield\" hfield=\"skin\" pos=\"" << vec(origin) << "\" quat=\""
      << quat(Quat(phantom->R_RB_PH())) << "\" contype=\"0\" conaffinity=\"1\" condim=\"3\"/>\n";
  }
  // The serial chain: each body's frame is its URDF link frame, placed by its joint origin.
  int open = 0;
  for (std::size_t i = 0; i < model.bodies.size(); ++i) {
    const ArmBody& b = model.bodies[i];
    const bool probe = static_cast<int>(i) == model.probe_index();
    x << "<body name=\"" << (probe ? std::string(kMjProbeBody) : b.name) << "\" pos=\"" << vec(b.joint_in_parent.p)
      << "\" quat=\"" << quat(b.joint_in_parent.q) << "\">\n";
    ++open;
    inertial(x, b);
    if (b.revolute)
      x << "<joint name=\"" << b.joint_name << "\" type=\"hinge\" axis=\"" << vec(b.axis)
        << "\" limited=\"false\" damping=\"0\" armature=\"0\"/>\n";
    if (probe) {
      x << "<site name=\"" << kMjSensorSite << "\" pos=\"0 0 0\" quat=\"" << quat(model.tcp_in_probe.q) << "\"/>\n"
        << "<geom name=\"" << kMjTipGeom << "\" type=\"sphere\" size=\"" << num(model.tip_radius_m) << "\" pos=\""
        << vec(model.tip_center_in_probe) << "\" contype=\"1\" conaffinity=\"0\" condim=\"3\" friction=\"0 0 0\"/>\n";
    }
  }
  for (; open > 0; --open) x << "</body>\n";
  x << "</worldbody>\n<actuator>\n";
  for (const ArmBody& b : model.bodies)
    if (b.revolute)
      x << "<motor joint=\"" << b.joint_name << "\" gear=\"1\" ctrllimited=\"true\" ctrlrange=\"" << num(-b.effort_nm)
        << " " << num(b.effort_nm) << "\"/>\n";
  x << "</actuator>\n<sensor>\n"
    << "<force name=\"" << kMjForceSensor << "\" site=\"" << kMjSensorSite << "\"/>\n"
    << "<torque name=\"" << kMjTorqueSensor << "\" site=\"" << kMjSensorSite << "\"/>\n"
    << "</sensor>\n</mujoco>\n";
  return x.str();
}

}  // namespace hrcscan::sim
