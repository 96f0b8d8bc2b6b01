#include "aploop/exec/primitives.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <optional>

#include "aploop/core/error.hpp"
#include "aploop/core/text.hpp"
#include "aploop/core/validate.hpp"
#include "aploop/exec/inverse_kinematics.hpp"

namespace aploop::exec {
namespace {

constexpr double kControlPeriod = 0.01;        // servo targets are updated at 100 Hz
constexpr double kFingerLength = 0.12;         // tool point to palm [m]
constexpr double kCollisionDistance = 0.0005;  // closer than this is touching for the watch [m]

bool touching(const std::vector<ContactPair>& contacts, std::string_view a, std::string_view b) {
  return std::any_of(contacts.begin(), contacts.end(), [&](const ContactPair& c) {
    return (c.a == a && c.b == b) || (c.a == b && c.b == a);
  });
}

// Tool pointing down, turned about the vertical by `yaw`: the finger axis
// (tool y) is then (sin yaw, −cos yaw, 0).
Eigen::Matrix3d hand_down(double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Isometry3d pose_of(const Eigen::Matrix3d& R, const Eigen::Vector3d& p) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  T.translation() = p;
  return T;
}

// Runs one primitive: moves, watches, accumulates the time, remembers the
// first failure.
class Mover {
 public:
  Mover(PhysicsWorld& world, const PrimitiveOptions& options)
      : world_(world), o_(options), start_(world.time()) {}

  // The one object the hand may touch; touching any other is a collision.
  void target(std::string object) { target_ = std::move(object); }
  // What is checked at every control period; empty = nothing held.
  void hold(std::string object) { held_ = std::move(object); }
  void release() {
    held_.clear();
    setting_down_ = false;
  }
  // From now on the held object may come to stand on something.
  void setting_down() { setting_down_ = true; }

  bool failed() const { return result_.status != PrimitiveStatus::done; }
  PrimitiveResult finish() {
    result_.duration = world_.time() - start_;
    return result_;
  }
  bool fail(PrimitiveStatus status, std::string message) {
    if (!failed()) {
      result_.status = status;
      result_.message = std::move(message);
    }
    return false;
  }

  std::optional<Eigen::VectorXd> solve(const Eigen::Isometry3d& T_world_tool,
                                       const Eigen::VectorXd& seed) {
    const Eigen::Isometry3d T_base_tool = world_.options().T_world_base.inverse() * T_world_tool;
    IkResult r = solve_ik(world_.arm(), T_base_tool, seed);
    if (!r.ok()) return std::nullopt;
    return r.q;
  }

  bool joint_move(const Eigen::VectorXd& q_goal, std::string_view what) {
    if (failed()) return false;
    const Eigen::VectorXd q0 = world_.arm_q();
    const double largest = (q_goal - q0).cwiseAbs().maxCoeff();
    const int n =
        std::max(1, static_cast<int>(std::ceil(largest / o_.joint_speed / kControlPeriod)));
    for (int i = 1; i <= n; ++i) {
      world_.set_arm_target(q0 + (q_goal - q0) * (static_cast<double>(i) / n));
      if (!advance(kControlPeriod, what)) return false;
    }
    return advance(o_.settle_time, what);
  }

  // Ends the current line_move early (not a failure) once it holds.
  void stop_when(std::function<bool(const std::vector<ContactPair>&)> predicate) {
    stop_when_ = std::move(predicate);
    stopped_ = false;
  }
  [[nodiscard]] bool stopped() const { return stopped_; }

  bool line_move(const Eigen::Isometry3d& T_goal, std::string_view what, double speed = 0.0) {
    if (failed()) return false;
    if (speed <= 0.0) speed = o_.line_speed;
    const Eigen::Isometry3d T0 = world_.hand_pose();
    const double length = (T_goal.translation() - T0.translation()).norm();
    const int n = std::max(1, static_cast<int>(std::ceil(length / o_.cartesian_step)));
    const Eigen::Quaterniond q0(T0.linear());
    const Eigen::Quaterniond q1(T_goal.linear());
    Eigen::VectorXd seed = world_.arm_q();
    const double dt = std::max(kControlPeriod, length / n / speed);
    for (int i = 1; i <= n; ++i) {
      const double s = static_cast<double>(i) / n;
      const Eigen::Isometry3d T =
          pose_of(q0.slerp(s, q1).toRotationMatrix(),
                  T0.translation() + s * (T_goal.translation() - T0.translation()));
      const auto q = solve(T, seed);
      if (!q) {
        return fail(PrimitiveStatus::unreachable,
                    std::string(what) + ": no joint solution for the hand at " + format(T));
      }
      seed = *q;
      world_.set_arm_target(*q);
      if (!advance(dt, what)) return false;
      if (stopped_) {
        // Hold where the hand is now instead of finishing the line.
        world_.set_arm_target(world_.arm_q());
        stop_when_ = nullptr;
        break;
      }
    }
    return advance(o_.settle_time, what);
  }

  bool grip(double opening, std::string_view what) {
    if (failed()) return false;
    world_.set_gripper(opening);
    return advance(o_.grip_time, what);
  }

  PhysicsWorld& world() { return world_; }

 private:
  static std::string format(const Eigen::Isometry3d& T) {
    const Eigen::Vector3d p = T.translation();
    char buf[96];
    std::snprintf(buf, sizeof buf, "(%.3f, %.3f, %.3f) m", p.x(), p.y(), p.z());
    return buf;
  }

  // Steps the world and checks the watch conditions once per control period.
  bool advance(double seconds, std::string_view what) {
    for (double t = 0.0; t < seconds - 1e-9; t += kControlPeriod) {
      world_.step(std::min(kControlPeriod, seconds - t));
      const auto contacts = world_.contacts();
      for (const auto& c : contacts) {
        if (c.a == "arm" || c.b == "arm") {
          return fail(PrimitiveStatus::collided,
                      std::string(what) + ": the arm touched '" + (c.a == "arm" ? c.b : c.a) + "'");
        }
        // Within the listing margin is not yet a collision: fingers pass a
        // bowl's rim a few millimetres away.
        if ((c.a == "hand" || c.b == "hand") && (c.a == "hand" ? c.b : c.a) != target_ &&
            c.distance < kCollisionDistance) {
          return fail(PrimitiveStatus::collided, std::string(what) + ": the hand touched '" +
                                                     (c.a == "hand" ? c.b : c.a) + "'");
        }
      }
      // Setting down, the object may lose the fingers once it stands on the
      // target; only an object touching nothing at all has slipped then.
      const bool standing =
          setting_down_ && std::any_of(contacts.begin(), contacts.end(), [&](const ContactPair& c) {
            return c.a == held_ || c.b == held_;
          });
      if (!held_.empty() && !touching(contacts, held_, "hand") && !standing) {
        return fail(PrimitiveStatus::slipped,
                    "'" + held_ + "' slipped out of the hand during " + std::string(what));
      }
      if (stop_when_ && stop_when_(contacts)) {
        stopped_ = true;
        return true;
      }
    }
    return true;
  }

  PhysicsWorld& world_;
  PrimitiveOptions o_;
  double start_;
  std::string target_;
  std::string held_;
  bool setting_down_ = false;
  std::function<bool(const std::vector<ContactPair>&)> stop_when_;
  bool stopped_ = false;
  PrimitiveResult result_;
};

const PhysicsBody& find_body(const PhysicsWorld& world, std::string_view name) {
  for (const auto& b : world.bodies()) {
    if (b.name == name) return b;
  }
  throw Error("primitive: unknown object '" + std::string(name) + "'");
}

// The grasp yaw whose joint solution is nearest the current joints, of the
// two that put the fingers across the object's narrower horizontal side.
double choose_yaw(const Eigen::Isometry3d& T_world_object, const BodyExtent& extent) {
  const int narrow = extent.half.x() <= extent.half.y() ? 0 : 1;
  const Eigen::Vector3d axis = T_world_object.linear().col(narrow);
  return std::atan2(axis.x(), -axis.y());
}

}  // namespace

std::string PrimitiveOptions::validate(std::string_view owner) const {
  Validator v(owner);
  v.in_range("approach_height", approach_height, 0.02, 0.5);
  v.in_range("cartesian_step", cartesian_step, 0.001, 0.05);
  v.positive("joint_speed", joint_speed);
  v.positive("line_speed", line_speed);
  v.positive("push_speed", push_speed);
  v.non_negative("settle_time", settle_time);
  v.positive("grip_time", grip_time);
  v.in_range("place_clearance", place_clearance, 0.0, 0.05);
  v.check(slip_fraction < 0.0 || slip_fraction <= 1.0, "slip_fraction", slip_fraction,
          "< 0 (none) or in [0, 1]");
  return v.message();
}

BodyExtent body_extent(const PhysicsBody& body) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (const auto& s : body.shapes) {
    Eigen::Vector3d e = s.size;
    switch (s.kind) {
      case ShapeKind::box:
        break;
      case ShapeKind::sphere:
        e = Eigen::Vector3d::Constant(s.size.x());
        break;
      case ShapeKind::cylinder:
        e = Eigen::Vector3d(s.size.x(), s.size.x(), s.size.y());
        break;
      case ShapeKind::capsule:
        e = Eigen::Vector3d(s.size.x(), s.size.x(), s.size.y() + s.size.x());
        break;
    }
    const Eigen::Vector3d c = s.T_body_shape.translation();
    const Eigen::Vector3d r = s.T_body_shape.linear().cwiseAbs() * e;
    lo = lo.cwiseMin(c - r);
    hi = hi.cwiseMax(c + r);
  }
  return {0.5 * (lo + hi), 0.5 * (hi - lo)};
}

namespace {

// What a grasp from above leaves behind: how wide the fingers were opened
// (to open as wide again on release) and the object's extent.
struct Grasp {
  double pre_grasp = 0.0;
  BodyExtent extent;
};

// Opens the fingers just wider than `name`, approaches it from above, descends
// and closes; fails with the reason unless the fingers hold it.
Grasp grasp_from_above(Mover& m, PhysicsWorld& world, const std::string& name,
                       const PrimitiveOptions& options, const char* what) {
  const PhysicsBody& body = find_body(world, name);
  require(!body.fixed, [&] { return std::string(what) + ": '" + body.name + "' is fixed"; });
  Grasp g;
  g.extent = body_extent(body);
  const BodyExtent& extent = g.extent;
  require(std::min(extent.half.x(), extent.half.y()) < world.options().finger_range, [&] {
    return std::string(what) + ": '" + body.name + "' is wider than the open gripper";
  });
  m.target(name);
  const Eigen::Isometry3d T_world_object = world.pose(name);
  const Eigen::Vector3d center = T_world_object * extent.center_body;
  const double top = center.z() + extent.half.z();
  const double bottom = center.z() - extent.half.z();
  const double grasp_z = std::max(bottom + 0.01, top - 0.8 * kFingerLength);
  const Eigen::Matrix3d R = hand_down(choose_yaw(T_world_object, extent));
  const Eigen::Vector3d above(center.x(), center.y(), top + options.approach_height);

  // Open just wider than the object: fully open fingers would hit the walls
  // of a bowl the object lies in, or its neighbours.
  g.pre_grasp =
      std::min(world.options().finger_range, std::min(extent.half.x(), extent.half.y()) + 0.02);
  m.grip(g.pre_grasp, "opening");
  if (const auto q = m.solve(pose_of(R, above), world.arm_q())) {
    m.joint_move(*q, "the approach to '" + name + "'");
  } else {
    m.fail(PrimitiveStatus::unreachable, "no joint solution above '" + name + "'");
  }
  m.line_move(pose_of(R, {center.x(), center.y(), grasp_z}), "the descent to '" + name + "'");
  m.grip(0.0, "the grasp of '" + name + "'");
  if (!m.failed() &&
      (!touching(world.contacts(), name, "hand") || world.gripper_opening() < 0.002)) {
    m.fail(PrimitiveStatus::grasp_missed, "the fingers closed without holding '" + name + "'");
  }
  return g;
}

// Where the hand must be for the held object's bottom centre to be at
// `p_world_bottom`, the object keeping its present orientation.
Eigen::Isometry3d hand_for_bottom_at(const PhysicsWorld& world, const std::string& name,
                                     const BodyExtent& extent,
                                     const Eigen::Vector3d& p_world_bottom) {
  const Eigen::Isometry3d T_world_object = world.pose(name);
  const Eigen::Isometry3d T_tool_object = world.hand_pose().inverse() * T_world_object;
  const Eigen::Vector3d bottom_offset =
      T_world_object.linear() * (extent.center_body - Eigen::Vector3d(0, 0, extent.half.z()));
  Eigen::Isometry3d T_object_goal = T_world_object;
  T_object_goal.translation() = p_world_bottom - bottom_offset;
  return T_object_goal * T_tool_object.inverse();
}

// Lifts the held object straight up to `travel_z` and carries it, in joint
// space, to `over` (the hand's pose above where it goes); the injected slip
// opens the fingers part of the way.
void lift_and_carry(Mover& m, PhysicsWorld& world, const std::string& name, Eigen::Isometry3d over,
                    double travel_z, const PrimitiveOptions& options) {
  m.hold(name);
  Eigen::Isometry3d lifted = world.hand_pose();
  lifted.translation().z() = travel_z;
  m.line_move(lifted, "the lift of '" + name + "'");
  over.translation().z() = travel_z;
  if (const auto q = m.solve(over, world.arm_q())) {
    if (options.slip_fraction >= 0.0) {
      // The injected slip: part of the way, the grasp gives.
      const Eigen::VectorXd q0 = world.arm_q();
      m.joint_move(q0 + std::min(options.slip_fraction, 1.0) * (*q - q0),
                   "the transport of '" + name + "'");
      if (!m.failed()) world.set_gripper(world.options().finger_range);
    }
    m.joint_move(*q, "the transport of '" + name + "'");
  } else if (!m.failed()) {
    m.fail(PrimitiveStatus::unreachable, "no joint solution above the goal for '" + name + "'");
  }
}

}  // namespace

PrimitiveResult pick_and_place(PhysicsWorld& world, std::string_view object,
                               const Eigen::Vector3d& p_world_place,
                               const PrimitiveOptions& options) {
  require_valid(options.validate());
  require(p_world_place.allFinite(), "pick and place: target position not finite");
  Mover m(world, options);
  const std::string name(object);
  const Grasp g = grasp_from_above(m, world, name, options, "pick and place");
  if (m.failed()) return m.finish();

  const Eigen::Isometry3d T_tool_goal = hand_for_bottom_at(
      world, name, g.extent, p_world_place + Eigen::Vector3d(0, 0, options.place_clearance));
  const double travel_z =
      std::max(world.hand_pose().translation().z(), T_tool_goal.translation().z()) +
      options.approach_height;
  lift_and_carry(m, world, name, T_tool_goal, travel_z, options);
  m.setting_down();
  m.line_move(T_tool_goal, "the descent with '" + name + "'");
  m.release();
  m.grip(g.pre_grasp, "the release of '" + name + "'");
  Eigen::Isometry3d retreat = world.hand_pose();
  retreat.translation().z() += options.approach_height;
  m.line_move(retreat, "the retreat from '" + name + "'");
  return m.finish();
}

PrimitiveResult drop(PhysicsWorld& world, std::string_view object,
                     const Eigen::Vector3d& p_world_over, double drop_height,
                     const PrimitiveOptions& options) {
  require_valid(options.validate());
  require(p_world_over.allFinite(), "drop: target position not finite");
  require(std::isfinite(drop_height) && drop_height >= 0.0 && drop_height <= 0.5, [&] {
    return "drop: height " + format_number(drop_height) + " m must be in [0, 0.5] m";
  });
  Mover m(world, options);
  const std::string name(object);
  const Grasp g = grasp_from_above(m, world, name, options, "drop");
  if (m.failed()) return m.finish();

  // Carried high enough for the bottom to pass over the target's rim, then
  // lowered to `drop_height` above the target point and let go.
  const Eigen::Isometry3d T_tool_release =
      hand_for_bottom_at(world, name, g.extent, p_world_over + Eigen::Vector3d(0, 0, drop_height));
  const double travel_z =
      std::max(world.hand_pose().translation().z(), T_tool_release.translation().z()) +
      options.approach_height;
  lift_and_carry(m, world, name, T_tool_release, travel_z, options);
  m.line_move(T_tool_release, "the descent with '" + name + "'");
  // Open wide at once: the object falls under gravity, not guided down.
  m.release();
  m.grip(std::min(world.options().finger_range, g.pre_grasp + 0.02),
         "the release of '" + name + "'");
  Eigen::Isometry3d retreat = world.hand_pose();
  retreat.translation().z() += options.approach_height;
  m.line_move(retreat, "the retreat from '" + name + "'");
  return m.finish();
}

PrimitiveResult push(PhysicsWorld& world, std::string_view object, const Eigen::Vector3d& direction,
                     double distance, const PrimitiveOptions& options, std::string_view until) {
  require_valid(options.validate());
  Eigen::Vector3d d(direction.x(), direction.y(), 0.0);
  require(d.norm() > 1e-9 && direction.allFinite(), "push: direction must have a horizontal part");
  require(std::isfinite(distance) && distance > 0.0 && distance <= 1.0,
          [&] { return "push: distance " + format_number(distance) + " m must be in (0, 1] m"; });
  d.normalize();
  const PhysicsBody& body = find_body(world, object);
  require(!body.fixed, [&] { return "push: '" + body.name + "' is fixed"; });
  const BodyExtent extent = body_extent(body);
  Mover m(world, options);
  const std::string name(object);
  m.target(name);

  const Eigen::Isometry3d T_world_object = world.pose(object);
  const Eigen::Vector3d center = T_world_object * extent.center_body;
  const double bottom = center.z() - extent.half.z();
  const double top = center.z() + extent.half.z();
  // Half the object's width along d (its box turned into the world), plus the
  // finger's half-thickness and a gap to descend in.
  const Eigen::Vector3d half_world = T_world_object.linear().cwiseAbs() * extent.half;
  const double reach_back = half_world.cwiseProduct(d.cwiseAbs()).sum() + 0.012 + 0.02;
  // Fingers across the push direction, so their broad faces push.
  const double yaw = std::atan2(d.y(), d.x());
  const Eigen::Matrix3d R = hand_down(yaw);
  const Eigen::Vector3d start = center - reach_back * d;
  const double push_z = bottom + std::min(0.015, 0.5 * (top - bottom));

  // The open fingers make a fork across the push direction that cradles the
  // object between two contacts: a single fingertip lets a round object
  // slip sideways off it and miss what it is pushed toward.
  const Eigen::Vector3d across(-d.y(), d.x(), 0.0);
  const double half_across = half_world.cwiseProduct(across.cwiseAbs()).sum();
  m.grip(std::min(world.options().finger_range, 0.6 * half_across), "opening the fork");
  if (const auto q = m.solve(pose_of(R, {start.x(), start.y(), top + options.approach_height}),
                             world.arm_q())) {
    m.joint_move(*q, "the approach behind '" + name + "'");
  } else {
    m.fail(PrimitiveStatus::unreachable, "no joint solution behind '" + name + "'");
  }
  m.line_move(pose_of(R, {start.x(), start.y(), push_z}), "the descent behind '" + name + "'");
  const Eigen::Vector3d end = start + (distance + 0.02) * d;
  if (!until.empty()) {
    const std::string other(until);
    m.stop_when([name, other](const std::vector<ContactPair>& contacts) {
      return touching(contacts, name, other);
    });
  }
  m.line_move(pose_of(R, {end.x(), end.y(), push_z}), "the push of '" + name + "'",
              options.push_speed);
  if (!until.empty() && !m.failed() && !m.stopped()) {
    m.fail(PrimitiveStatus::missed_contact, "'" + name + "' was pushed " + format_number(distance) +
                                                " m without touching '" + std::string(until) + "'");
  }
  // Straight up from wherever the push ended (it may have stopped early).
  Eigen::Isometry3d retreat = world.hand_pose();
  retreat.translation().z() = top + options.approach_height;
  m.line_move(retreat, "the retreat from '" + name + "'");
  return m.finish();
}

PrimitiveResult retreat_home(PhysicsWorld& world, const PrimitiveOptions& options) {
  require_valid(options.validate());
  Mover m(world, options);
  Eigen::VectorXd home = Eigen::VectorXd::Zero(world.arm().dof());
  home[1] = 0.5;
  home[3] = -1.6;
  home[5] = 1.0;
  m.joint_move(home, "the move home");
  return m.finish();
}

std::string_view to_string(PrimitiveStatus status) {
  switch (status) {
    case PrimitiveStatus::done:
      return "done";
    case PrimitiveStatus::unreachable:
      return "unreachable";
    case PrimitiveStatus::grasp_missed:
      return "grasp missed";
    case PrimitiveStatus::slipped:
      return "slipped";
    case PrimitiveStatus::collided:
      return "collided";
    case PrimitiveStatus::missed_contact:
      return "missed contact";
  }
  return "?";
}

}  // namespace aploop::exec
