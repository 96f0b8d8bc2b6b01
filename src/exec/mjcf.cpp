#include "mjcf.hpp"

#include <array>
#include <cmath>
#include <numbers>
#include <sstream>

#include "aploop/core/text.hpp"

namespace aploop::exec::detail {
namespace {

// Link radius of the LWR's aluminium segments, roughly (its housing is
// ~0.12 m across); mass per moving link, the arm weighing ~16 kg.
constexpr double kLinkRadius = 0.06;
constexpr double kLinkMass = 2.0;
// The LWR 4+'s joint torque limits (A1–A7) [N·m]: a servo pressing the hand
// against something that does not give stops there instead of launching it.
constexpr std::array<double, 7> kJointTorque = {176, 176, 100, 100, 100, 30, 30};

std::string num(double v) { return format_number(v); }

std::string vec(const Eigen::Vector3d& v) {
  return num(v.x()) + " " + num(v.y()) + " " + num(v.z());
}

// MJCF quaternions are w x y z.
std::string quat(const Eigen::Matrix3d& R) {
  const Eigen::Quaterniond q(R);
  return num(q.w()) + " " + num(q.x()) + " " + num(q.y()) + " " + num(q.z());
}

std::string pose_attributes(const Eigen::Isometry3d& T) {
  return "pos=\"" + vec(T.translation()) + "\" quat=\"" + quat(T.linear()) + "\"";
}

double volume(const Shape& s) {
  constexpr double kPi = std::numbers::pi;
  switch (s.kind) {
    case ShapeKind::box:
      return 8.0 * s.size.x() * s.size.y() * s.size.z();
    case ShapeKind::cylinder:
      return kPi * s.size.x() * s.size.x() * 2.0 * s.size.y();
    case ShapeKind::sphere:
      return 4.0 / 3.0 * kPi * std::pow(s.size.x(), 3);
    case ShapeKind::capsule:
      return kPi * s.size.x() * s.size.x() * (2.0 * s.size.y() + 4.0 / 3.0 * s.size.x());
  }
  return 0.0;
}

std::string size_attribute(const Shape& s) {
  switch (s.kind) {
    case ShapeKind::box:
      return vec(s.size);
    case ShapeKind::cylinder:
    case ShapeKind::capsule:
      return num(s.size.x()) + " " + num(s.size.y());
    case ShapeKind::sphere:
      return num(s.size.x());
  }
  return "";
}

void write_geoms(std::ostringstream& out, const PhysicsBody& body, const std::vector<Shape>& shapes,
                 double mass) {
  double total = 0.0;
  for (const auto& s : shapes) total += volume(s);
  const double density = total > 0.0 ? mass / total : 1000.0;
  for (const auto& s : shapes) {
    out << "      <geom type=\"" << to_string(s.kind) << "\" size=\"" << size_attribute(s) << "\" "
        << pose_attributes(s.T_body_shape) << " friction=\"" << num(body.friction)
        << " 0.01 0.002\" rgba=\"" << vec(body.rgb) << " 1\"";
    if (!body.content.empty()) {
      // A particle of a liquid: frictionless (one constraint row per
      // contact, and it flows instead of piling up).
      out << " condim=\"1\"";
    } else if (s.kind == ShapeKind::sphere || s.kind == ShapeKind::capsule) {
      // Round shapes get rolling friction (condim 6): fruit is not a perfect
      // sphere, and a frictionless ball pushed once rolls off the table.
      out << " condim=\"6\"";
    }
    if (!body.fixed) out << " density=\"" << num(density) << "\"";
    out << "/>\n";
  }
}

void write_body(std::ostringstream& out, const PhysicsBody& body) {
  out << "    <body name=\"" << body.name << "\" " << pose_attributes(body.T_world_body) << ">\n";
  if (!body.fixed) out << "      <freejoint/>\n";
  if (body.split) {
    // The first half now; the second is a body of its own, welded to it.
    write_geoms(out, body, body.split->kept, 0.5 * body.mass);
  } else {
    write_geoms(out, body, body.shapes, body.mass);
  }
  out << "    </body>\n";
  if (body.split) {
    out << "    <body name=\"" << body.split->piece << "\" " << pose_attributes(body.T_world_body)
        << ">\n      <freejoint/>\n";
    write_geoms(out, body, body.split->piece_shapes, 0.5 * body.mass);
    out << "    </body>\n";
  }
}

void write_hand(std::ostringstream& out, const PhysicsOptions& o, const std::string& indent) {
  // Palm at the flange, fingers from 0.04 m to the tool point at 0.16 m;
  // each finger slides along ±y, its inner face at y = ±opening. The slides
  // are heavily damped (terminal speed finger_force / 100 N·s/m, 0.4 m/s at
  // 40 N): a finger driven at full force otherwise moves centimetres per
  // step and tunnels into the object it should stop at.
  out << indent << "<body name=\"" << kHandBody << "\" pos=\"0 0 0\">\n"
      << indent << "  <geom class=\"arm\" type=\"box\" size=\"0.03 0.13 0.02\" pos=\"0 0 0.02\""
      << " mass=\"0.6\"/>\n";
  for (int side : {+1, -1}) {
    const char* name = side > 0 ? kFingerLeft : kFingerRight;
    out << indent << "  <body name=\"" << name << "\" pos=\"0 0 0.04\">\n"
        << indent << "    <joint name=\"" << name << "\" type=\"slide\" axis=\"0 " << side
        << " 0\" range=\"0 " << num(o.finger_range) << "\" damping=\"100\" armature=\"0.05\"/>\n"
        << indent << "    <geom class=\"finger\" type=\"box\" size=\"0.012 0.008 0.06\" pos=\"0 "
        << num(side * 0.008) << " 0.06\" friction=\"" << num(o.finger_friction)
        << " 0.02 0.001\" mass=\"0.1\"/>\n"
        << indent << "  </body>\n";
  }
  out << indent << "</body>\n";
}

}  // namespace

std::string build_mjcf(const std::vector<PhysicsBody>& bodies, const ArmKinematics& arm,
                       const PhysicsOptions& o) {
  std::ostringstream out;
  // A particle touches a few others and the walls: room for their contacts.
  int particles = 0;
  for (const auto& body : bodies) particles += body.content.empty() ? 0 : 1;
  // Objects collide with everything (contype 1, conaffinity 3); the arm's
  // links collide with objects but not with each other (contype 2,
  // conaffinity 1). Contacts are stiffer than MuJoCo's default (time
  // constant 0.02 s): resting objects would sink millimetres into each other
  // and blur the touching threshold. Five time steps: at two (the
  // theoretical limit) stacks and pushes explode now and then.
  // margin = gap lists pairs closer than the margin as
  // contacts without making them push (MuJoCo: a contact is active only when
  // its distance is below margin − gap).
  out << "<mujoco model=\"aploop_tabletop\">\n"
      << "  <compiler angle=\"radian\" autolimits=\"true\"/>\n"
      // Shells of 32 wall boxes touching several objects make more contacts
      // than the default buffer of 100 (MuJoCo 2.2 drops the rest); the
      // constraint rows are dense in 2.2 (njmax² doubles), so not too many.
      << "  <size nconmax=\"" << 300 + 8 * particles << "\" njmax=\"" << 1500 + 20 * particles
      << "\"/>\n"
      << "  <option timestep=\"" << num(o.timestep)
      << "\" integrator=\"Euler\" cone=\"elliptic\"/>\n"
      << "  <default>\n"
      << "    <geom contype=\"1\" conaffinity=\"3\" condim=\"4\" solref=\""
      << num(std::max(0.01, 5.0 * o.timestep)) << " 1\" margin=\"" << num(o.contact_margin)
      << "\" gap=\"" << num(o.contact_margin) << "\"/>\n"
      << "    <default class=\"arm\"><geom contype=\"2\" conaffinity=\"1\" rgba=\"1 0.55 0.1 1\"/>"
      << "</default>\n"
      << "    <default class=\"finger\"><geom contype=\"2\" conaffinity=\"1\" condim=\"6\""
      << " rgba=\"0.2 0.2 0.2 1\"/></default>\n"
      << "  </default>\n"
      << "  <worldbody>\n"
      << "    <light pos=\"0 0 3\" dir=\"0 0 -1\" directional=\"true\"/>\n";
  for (const auto& body : bodies) write_body(out, body);

  out << "    <body name=\"" << kArmBaseBody << "\" " << pose_attributes(o.T_world_base) << ">\n"
      << "      <geom class=\"arm\" type=\"cylinder\" size=\"0.08 0.05\" pos=\"0 0 0.05\""
      << " mass=\"3\"/>\n";
  std::string indent = "      ";
  Eigen::Isometry3d T_parent_child = Eigen::Isometry3d::Identity();
  for (int i = 0; i < arm.dof(); ++i) {
    const DhLink& link = arm.links()[static_cast<std::size_t>(i)];
    const std::string n = std::to_string(i + 1);
    out << indent << "<body name=\"" << kLinkPrefix << n << "\" " << pose_attributes(T_parent_child)
        << ">\n"
        << indent << "  <joint name=\"" << kArmJointPrefix << n << "\" axis=\"0 0 1\" range=\""
        << num(link.q_min) << " " << num(link.q_max) << "\" damping=\"" << num(o.joint_damping)
        << "\" armature=\"0.1\"/>\n";
    const Eigen::Vector3d to_next(link.a, 0.0, link.d);
    // The first segment rises out of the base housing (0.10 m tall): its
    // capsule starts above it, or it would sit inside whatever the base
    // stands on.
    const Eigen::Vector3d from = i == 0 ? Eigen::Vector3d(0.0, 0.0, 0.17) : Eigen::Vector3d::Zero();
    if (to_next.norm() > 1e-9) {
      out << indent << "  <geom class=\"arm\" type=\"capsule\" fromto=\"" << vec(from) << " "
          << vec(to_next) << "\" size=\"" << num(kLinkRadius) << "\" mass=\"" << num(kLinkMass)
          << "\"/>\n";
    } else {
      out << indent << "  <geom class=\"arm\" type=\"sphere\" size=\"" << num(kLinkRadius)
          << "\" mass=\"" << num(kLinkMass) << "\"/>\n";
    }
    // The next body sits at Tz(d) Tx(a) Rx(alpha) of this one (the joint's
    // own rotation Rz(q) is the hinge).
    T_parent_child = Eigen::Isometry3d::Identity();
    T_parent_child.translate(to_next);
    T_parent_child.rotate(Eigen::AngleAxisd(link.alpha, Eigen::Vector3d::UnitX()));
    indent += "  ";
  }
  // The flange: the last link's frame after its own DH transform.
  out << indent << "<body name=\"flange\" " << pose_attributes(T_parent_child) << ">\n";
  write_hand(out, o, indent + "  ");
  out << indent << "</body>\n";
  for (int i = arm.dof(); i > 0; --i) {
    indent.resize(indent.size() - 2);
    out << indent << "</body>\n";
  }
  out << "    </body>\n  </worldbody>\n";

  out << "  <contact>\n";
  for (const auto& body : bodies) {
    if (body.fixed) {
      out << "    <exclude body1=\"" << kArmBaseBody << "\" body2=\"" << body.name << "\"/>\n";
    }
  }
  for (const auto& body : bodies) {
    if (!body.split) continue;
    for (const auto& tool : body.split->passes) {
      for (const std::string& half : {body.name, body.split->piece}) {
        out << "    <exclude body1=\"" << tool << "\" body2=\"" << half << "\"/>\n";
      }
    }
  }
  out << "  </contact>\n";
  // The halves of a body to be cut, held as one until the cut separates them
  // (PhysicsWorld::separate switches the weld off). Both bodies start at the
  // same pose, so the relative pose to hold is the identity.
  bool any_split = false;
  for (const auto& body : bodies) any_split = any_split || body.split.has_value();
  if (any_split) {
    out << "  <equality>\n";
    for (const auto& body : bodies) {
      if (!body.split) continue;
      out << "    <weld name=\"cut:" << body.name << "\" body1=\"" << body.name << "\" body2=\""
          << body.split->piece << "\" relpose=\"0 0 0 1 0 0 0\"/>\n";
    }
    out << "  </equality>\n";
  }
  out << "  <actuator>\n";
  for (int i = 0; i < arm.dof(); ++i) {
    const DhLink& link = arm.links()[static_cast<std::size_t>(i)];
    const std::string n = std::to_string(i + 1);
    out << "    <position name=\"" << kArmJointPrefix << n << "\" joint=\"" << kArmJointPrefix << n
        << "\" kp=\"" << num(o.joint_kp) << "\" ctrlrange=\"" << num(link.q_min) << " "
        << num(link.q_max) << "\"";
    if (static_cast<std::size_t>(i) < kJointTorque.size()) {
      const double tau = kJointTorque[static_cast<std::size_t>(i)];
      out << " forcerange=\"" << num(-tau) << " " << num(tau) << "\"";
    }
    out << "/>\n";
  }
  for (const char* finger : {kFingerLeft, kFingerRight}) {
    out << "    <position name=\"" << finger << "\" joint=\"" << finger
        << "\" kp=\"2000\" ctrlrange=\"0 " << num(o.finger_range) << "\" forcerange=\""
        << num(-o.finger_force) << " " << num(o.finger_force) << "\"/>\n";
  }
  out << "  </actuator>\n</mujoco>\n";
  return out.str();
}

}  // namespace aploop::exec::detail
