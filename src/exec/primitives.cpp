#include "aploop/exec/primitives.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <optional>

#include "aploop/core/error.hpp"
#include "aploop/core/text.hpp"
#include "aploop/core/validate.hpp"
#include "aploop/exec/inverse_kinematics.hpp"
#include "aploop/exec/observe.hpp"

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
  // Also harmless to touch: a content's particles (a poured sauce).
  void allow(std::string name) { allowed_.push_back(std::move(name)); }
  // Called once per control period while moving (the cut watches the blade).
  void each_period(std::function<void()> f) { each_period_ = std::move(f); }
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
      if (each_period_) each_period_();
      const auto contacts = world_.contacts();
      for (const auto& c : contacts) {
        if (std::find(allowed_.begin(), allowed_.end(), c.a) != allowed_.end() ||
            std::find(allowed_.begin(), allowed_.end(), c.b) != allowed_.end()) {
          continue;
        }
        if ((c.a == "arm" || c.b == "arm") && c.distance < kCollisionDistance) {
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
  std::vector<std::string> allowed_;
  std::function<void()> each_period_;
  std::string held_;
  bool setting_down_ = false;
  std::function<bool(const std::vector<ContactPair>&)> stop_when_;
  bool stopped_ = false;
  PrimitiveResult result_;
};

const PhysicsBody& find_body(const PhysicsWorld& world, std::string_view name) {
  const PhysicsBody* b = world.find_body(name);
  if (b == nullptr) throw Error("primitive: unknown object '" + std::string(name) + "'");
  return *b;
}

// The grasp yaw whose joint solution is nearest the current joints, of the
// two that put the fingers across the object's narrower horizontal side.
double choose_yaw(const Eigen::Isometry3d& T_world_object, const BodyExtent& extent) {
  // Of the body's two most horizontal axes, the narrower: a body lying on
  // its side (a cucumber) has a vertical axis that no finger can be across.
  std::array<int, 3> axes = {0, 1, 2};
  std::sort(axes.begin(), axes.end(), [&](int a, int b) {
    return std::abs(T_world_object.linear()(2, a)) < std::abs(T_world_object.linear()(2, b));
  });
  const int narrow = extent.half[axes[0]] <= extent.half[axes[1]] ? axes[0] : axes[1];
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
  v.in_range("pour_angle", pour_angle, 0.5, 2.8);
  v.in_range("pour_height", pour_height, 0.0, 0.3);
  v.non_negative("pour_hold", pour_hold);
  v.positive("pour_speed", pour_speed);
  v.positive("cut_speed", cut_speed);
  v.in_range("cut_offset", cut_offset, -0.5, 0.5);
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
                       const PrimitiveOptions& options, const char* what, double depth = 0.8) {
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
  Eigen::Vector3d center = T_world_object * extent.center_body;
  if (body.split) {
    // Not across the gap between two welded halves: on the middle of the
    // first one, where the fingers meet full width.
    PhysicsBody half;
    half.shapes = body.split->kept;
    const Eigen::Vector3d c = T_world_object * body_extent(half).center_body;
    center.x() = c.x();
    center.y() = c.y();
  }
  // Heights from the extent turned into the world: a body lying on its side
  // (a cucumber, its long axis z horizontal) is low, not long.
  const double half_height = (T_world_object.linear().cwiseAbs() * extent.half).z();
  const double top = center.z() + half_height;
  const double bottom = center.z() - half_height;
  const double grasp_z = std::max(bottom + 0.01, top - depth * kFingerLength);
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
      T_world_object.linear() * extent.center_body -
      Eigen::Vector3d(0, 0, (T_world_object.linear().cwiseAbs() * extent.half).z());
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

namespace {

// The world position of a body's top centre (its extent's), e.g. a rim.
Eigen::Vector3d top_centre(const PhysicsWorld& world, const PhysicsBody& body) {
  const BodyExtent e = body_extent(body);
  const Eigen::Isometry3d T = body.fixed ? body.T_world_body : world.pose(body.name);
  const Eigen::Vector3d c = T * e.center_body;
  return {c.x(), c.y(), c.z() + (T.linear().cwiseAbs() * e.half).z()};
}

// Radius of a body's extent seen from above, turned as it is now.
double footprint_radius(const PhysicsWorld& world, const PhysicsBody& body) {
  const BodyExtent e = body_extent(body);
  const Eigen::Isometry3d T = body.fixed ? body.T_world_body : world.pose(body.name);
  return (T.linear().cwiseAbs() * e.half).head<2>().maxCoeff();
}

// The contents whose particles a container holds now (inside its cavity).
std::vector<std::string> contents_in(const PhysicsWorld& world, const PhysicsBody& container) {
  std::vector<std::string> out;
  const Eigen::Isometry3d T_body_world = world.pose(container.name).inverse();
  for (const auto& b : world.bodies()) {
    if (b.content.empty() || std::find(out.begin(), out.end(), b.content) != out.end()) continue;
    if (container.cavity.contains(T_body_world * world.pose(b.name).translation())) {
      out.push_back(b.content);
    }
  }
  return out;
}

}  // namespace

PrimitiveResult pour(PhysicsWorld& world, std::string_view container, std::string_view target,
                     const PrimitiveOptions& options) {
  require_valid(options.validate());
  const std::string name(container);
  const std::string into(target);
  const PhysicsBody source = find_body(world, name);
  require(source.cavity.valid(),
          [&] { return "pour: '" + name + "' is no open container (it has no inside)"; });
  const PhysicsBody target_body = find_body(world, into);
  const std::vector<std::string> contents = contents_in(world, source);
  Mover m(world, options);
  if (contents.empty()) {
    // Spilled before (a push, a slip): nothing to pour, which the loop must
    // see rather than stop on.
    m.fail(PrimitiveStatus::empty, "'" + name + "' holds no content to pour");
    return m.finish();
  }
  for (const auto& c : contents) m.allow(c);
  const Eigen::Isometry3d T_world_start = world.pose(name);
  // Not as deep as other grasps: tilted, the mouth would swing into the
  // last link, whose housing reaches 6 cm past the flange.
  const Grasp g = grasp_from_above(m, world, name, options, "pour", 0.62);
  if (m.failed()) return m.finish();
  const Eigen::Vector3d start_bottom =
      T_world_start * (g.extent.center_body - Eigen::Vector3d(0, 0, g.extent.half.z()));

  // The pour point: above the centre of the target's rim, pour_height
  // above it. The container tilts about the fingers' own axis (see
  // hand_at_v): tilted across the fingers, the palm swung 0.14 m below the
  // mouth, the mouth had to stay 0.25 m above the rim, and the particles,
  // falling that far, splashed out of the bowl (62-71 % stayed in it).
  const Eigen::Vector3d rim = top_centre(world, target_body);
  const Eigen::Vector3d goal = rim + Eigen::Vector3d(0, 0, options.pour_height);
  Eigen::Vector3d radial = goal - world.options().T_world_base.translation();
  radial.z() = 0.0;
  radial = radial.norm() > 1e-6 ? Eigen::Vector3d(radial.normalized()) : Eigen::Vector3d::UnitX();
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  // The mouth in the tool frame, and the container's length below it.
  const Eigen::Isometry3d T_world_tool = world.hand_pose();
  const Eigen::Isometry3d T_tool_object = T_world_tool.inverse() * world.pose(name);
  const Eigen::Vector3d mouth_tool =
      T_tool_object * (g.extent.center_body + Eigen::Vector3d(0, 0, g.extent.half.z()));
  const double length = 2.0 * g.extent.half.z();
  const double beside =
      footprint_radius(world, target_body) + std::max(g.extent.half.x(), g.extent.half.y()) + 0.02;
  const int steps = std::max(2, static_cast<int>(std::ceil(options.pour_angle / 0.087)));
  // The mouth moves toward the target along v; the hand keeps tool y (the
  // finger axis) on the tilt axis up × v. Of four directions (away from the
  // arm, sideways both ways, toward it), the first whose whole tilt has joint
  // solutions.
  Eigen::Vector3d v = radial;
  const Eigen::Vector3d finger_at_grasp = world.hand_pose().linear().col(1);
  const auto hand_at_v = [&](const Eigen::Vector3d& dir, double theta) {
    const Eigen::Vector3d ax = up.cross(dir);
    // The finger axis (tool y) along the tilt axis: the palm's long side
    // (0.26 m, along the fingers' stroke) then stays horizontal instead of
    // swinging down 0.14 m below the mouth, and the mouth can come down to
    // pour_height above the rim. Measured: the container turns ~15° in the
    // fingers (the pads' torsional friction) but is held.
    // Of the two hand yaws that do so (the fingers are symmetric), the one
    // nearer the grasp's: measured, the joint-space carry to the farther one
    // turned the container upside down and spilled it all.
    const Eigen::Vector3d finger = ax.dot(finger_at_grasp) < 0.0 ? Eigen::Vector3d(-ax) : ax;
    const Eigen::Matrix3d Rc = hand_down(std::atan2(finger.x(), -finger.y()));
    // Mouth path: from beside and above the target (the container upright,
    // its bottom above the rim) over the rim centre within the first 10° (a
    // full container spilled a particle onto the table at 14° while its mouth
    // was still outside the rim), down to the pour point while tilting to
    // 90°, then on the spot to the full pour angle.
    const double s_over = std::max(0.0, 1.0 - theta / (10.0 * std::numbers::pi / 180.0));
    const double s_down = std::max(0.0, 1.0 - theta / (0.5 * std::numbers::pi));
    const Eigen::Vector3d mouth = goal - s_over * beside * dir + s_down * (length + 0.01) * up;
    const Eigen::Matrix3d R = Eigen::AngleAxisd(theta, ax).toRotationMatrix() * Rc;
    return pose_of(R, mouth - R * mouth_tool);
  };
  bool found = false;
  for (const Eigen::Vector3d& dir :
       {radial, Eigen::Vector3d(up.cross(radial)), Eigen::Vector3d(-up.cross(radial)),
        Eigen::Vector3d(-radial)}) {
    Eigen::VectorXd seed = world.arm_q();
    bool ok = true;
    for (int k = 0; k <= steps && ok; ++k) {
      const auto q = m.solve(hand_at_v(dir, options.pour_angle * k / steps), seed);
      ok = q.has_value();
      if (ok) seed = *q;
    }
    if (ok) {
      v = dir;
      found = true;
      break;
    }
  }
  if (!found) {
    m.fail(PrimitiveStatus::unreachable,
           "no joint solutions for tilting '" + name + "' over '" + into + "'");
    return m.finish();
  }
  const auto hand_at = [&](double theta) { return hand_at_v(v, theta); };
  const Eigen::Isometry3d T_pre = hand_at(0.0);
  const double travel_z = std::max(world.hand_pose().translation().z(), T_pre.translation().z()) +
                          options.approach_height;
  lift_and_carry(m, world, name, T_pre, travel_z, options);
  m.line_move(T_pre, "the descent to the pour of '" + name + "'");
  const bool slip = options.slip_fraction >= 0.0;
  for (int k = 1; k <= steps && !m.failed(); ++k) {
    if (slip && k == std::max(1, static_cast<int>(std::lround(options.slip_fraction * steps)))) {
      // The injected slip: the container slides out of the opening fingers.
      world.set_gripper(world.options().finger_range);
    }
    m.line_move(
        hand_at(options.pour_angle * k / steps),
        "the pour of '" + name + "' (tilted " +
            format_number(std::round(options.pour_angle * k / steps * 180.0 / std::numbers::pi)) +
            "°)",
        options.pour_speed);
  }
  m.grip(0.0, "holding '" + name + "' tilted");
  if (!m.failed()) m.line_move(world.hand_pose(), "the pour of '" + name + "'");  // hold
  for (double t = 0.0; t < options.pour_hold && !m.failed(); t += 0.25) {
    m.line_move(hand_at(options.pour_angle), "the pour of '" + name + "'");
  }
  for (int k = steps - 1; k >= 0 && !m.failed(); --k) {
    m.line_move(hand_at(options.pour_angle * k / steps), "the return upright of '" + name + "'",
                options.pour_speed);
  }
  // Back where it stood (turned about its axis by the carry's yaw).
  if (!m.failed()) {
    // Upright: tilted, the container turned in the fingers (measured ~15°),
    // and set down so it toppled. The hand goes where the container stands
    // upright, from where it sits in the fingers now.
    const Eigen::Isometry3d T_world_object = world.pose(name);
    const Eigen::Isometry3d T_tool_object_now = world.hand_pose().inverse() * T_world_object;
    Eigen::Isometry3d T_object_back = T_world_object;
    T_object_back.linear() =
        Eigen::Quaterniond::FromTwoVectors(T_world_object.linear().col(2), up).toRotationMatrix() *
        T_world_object.linear();
    const Eigen::Vector3d bottom_body =
        g.extent.center_body - Eigen::Vector3d(0, 0, g.extent.half.z());
    T_object_back.translation() = start_bottom + Eigen::Vector3d(0, 0, options.place_clearance) -
                                  T_object_back.linear() * bottom_body;
    const Eigen::Isometry3d T_back = T_object_back * T_tool_object_now.inverse();
    PrimitiveOptions no_slip = options;
    no_slip.slip_fraction = -1.0;
    lift_and_carry(m, world, name, T_back, travel_z, no_slip);
    m.setting_down();
    m.line_move(T_back, "the descent with '" + name + "'");
  }
  m.release();
  m.grip(g.pre_grasp, "the release of '" + name + "'");
  Eigen::Isometry3d retreat = world.hand_pose();
  retreat.translation().z() += options.approach_height;
  m.line_move(retreat, "the retreat from '" + name + "'");
  PrimitiveResult r = m.finish();
  r.content_in_target = content_fraction_in(world, contents.front(), into);
  return r;
}

namespace {

// The hand pose that puts the held tool at `T_world_place` (plus the
// clearance), from where the tool sits in the fingers now: it turns and
// slides in them while it cuts and travels.
Eigen::Isometry3d hand_for_tool_at(PhysicsWorld& world, const std::string& tool,
                                   const Eigen::Isometry3d& T_world_place, double clearance) {
  Eigen::Isometry3d T = T_world_place * (world.hand_pose().inverse() * world.pose(tool)).inverse();
  T.translation().z() += clearance;
  return T;
}

// Puts the held `tool` back at `T_world_place` as the cut found it (the
// knife into its holder's slot): carried over its place at `travel_z`, the
// hand pose measured again from where the tool sits in the fingers (it turns
// in them) 3 cm above the place, then down until it presses on something
// (the slot's floor, or a wall's top when it missed the slot: then it
// topples, and the loop sees it), opened, and the hand backs away.
PrimitiveResult put_back_tool(PhysicsWorld& world, const std::string& tool,
                              const Eigen::Isometry3d& T_world_place, double travel_z,
                              double opening, const PrimitiveOptions& options) {
  PrimitiveOptions o = options;
  o.slip_fraction = -1.0;  // the slip fault strikes on the way to the cut
  Mover m(world, o);
  m.target(tool);
  const auto back_pose = [&] {
    return hand_for_tool_at(world, tool, T_world_place, options.place_clearance);
  };
  lift_and_carry(m, world, tool, back_pose(), travel_z, o);
  Eigen::Isometry3d above = back_pose();
  above.translation().z() += 0.03;
  m.line_move(above, "putting back '" + tool + "'");
  const Eigen::Isometry3d T_back = back_pose();
  m.setting_down();
  m.stop_when([&tool](const std::vector<ContactPair>& contacts) {
    return std::any_of(contacts.begin(), contacts.end(), [&](const ContactPair& c) {
      return (c.a == tool || c.b == tool) && c.a != "hand" && c.b != "hand" && c.distance < -0.001;
    });
  });
  m.line_move(T_back, "putting back '" + tool + "'");
  m.release();
  m.grip(opening, "the release of '" + tool + "'");
  // Leaving it: the tool may lean on the fingers or the last link as they go.
  m.allow(tool);
  Eigen::Isometry3d retreat = world.hand_pose();
  retreat.translation().z() += options.approach_height;
  m.line_move(retreat, "the retreat from '" + tool + "'");
  return m.finish();
}

}  // namespace

PrimitiveResult cut(PhysicsWorld& world, std::string_view object, std::string_view knife,
                    const PrimitiveOptions& options) {
  require_valid(options.validate());
  const std::string name(object);
  const std::string tool(knife);
  const PhysicsBody obj = find_body(world, name);
  require(obj.split.has_value() || world.separated(name),
          [&] { return "cut: '" + name + "' was not built to be cut (in two welded halves)"; });
  const PhysicsBody knife_body = find_body(world, tool);
  Mover m(world, options);
  const Eigen::Isometry3d T_world_knife_start = world.pose(tool);
  // A shallower grasp than for objects: the handle's top would otherwise
  // reach into the last link's housing (6 cm past the flange).
  const Grasp g = grasp_from_above(m, world, tool, options, "cut", 0.6);
  if (m.failed()) return m.finish();
  const Eigen::Isometry3d T_tool_knife = world.hand_pose().inverse() * world.pose(tool);

  // The blade: the knife's lowest shape; its thinnest axis is the normal of
  // the blade's plane, its edge the shape's lowest line.
  const Eigen::Isometry3d T_world_knife = world.pose(tool);
  const Shape* blade = nullptr;
  double lowest = std::numeric_limits<double>::infinity();
  for (const auto& sh : knife_body.shapes) {
    PhysicsBody one;
    one.shapes = {sh};
    const BodyExtent e = body_extent(one);
    const Eigen::Isometry3d T = T_world_knife * sh.T_body_shape;
    const double bottom =
        (T_world_knife * e.center_body).z() - (T_world_knife.linear().cwiseAbs() * e.half).z();
    (void)T;
    if (bottom < lowest) {
      lowest = bottom;
      blade = &sh;
    }
  }
  require(blade != nullptr && blade->kind == ShapeKind::box,
          [&] { return "cut: the tool '" + tool + "' has no box-shaped blade at its bottom"; });
  int thin = 0;
  blade->size.minCoeff(&thin);
  const Eigen::Isometry3d T_knife_blade = blade->T_body_shape;
  // The edge's centre in the knife frame: the blade's centre less its
  // extent toward the knife's present down direction.
  const Eigen::Vector3d down_knife = T_world_knife.linear().transpose() * -Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d down_blade = T_knife_blade.linear().transpose() * down_knife;
  const Eigen::Vector3d edge_blade = blade->size.cwiseProduct(down_blade.cwiseSign());
  Eigen::Vector3d edge_blade_z = Eigen::Vector3d::Zero();
  int tall = 0;
  down_blade.cwiseAbs().maxCoeff(&tall);
  edge_blade_z[tall] = edge_blade[tall];
  const Eigen::Vector3d edge_knife = T_knife_blade * edge_blade_z;
  const Eigen::Vector3d edge_tool = T_tool_knife * edge_knife;
  const auto edge_world = [&] { return Eigen::Vector3d(world.pose(tool) * edge_knife); };

  // The cut plane, in the world, vertical through the plane point.
  const Eigen::Isometry3d T_obj = world.pose(name);
  const CutSplit& split = obj.split ? *obj.split : CutSplit{};
  Eigen::Vector3d n = T_obj.linear() * split.plane_normal;
  n.z() = 0.0;
  n = n.norm() > 1e-6 ? Eigen::Vector3d(n.normalized()) : Eigen::Vector3d::UnitX();
  const Eigen::Vector3d plane = T_obj * split.plane_point;
  const Eigen::Vector3d stroke_plane = plane + options.cut_offset * n;
  const BodyExtent oe = body_extent(obj);
  const Eigen::Vector3d oc = T_obj * oe.center_body;
  const Eigen::Vector3d oh = T_obj.linear().cwiseAbs() * oe.half;
  const double top = oc.z() + oh.z();
  const double bottom = oc.z() - oh.z();
  const Eigen::Vector3d across = Eigen::Vector3d::UnitZ().cross(n);
  const double width = oh.cwiseProduct(across.cwiseAbs()).sum();

  // Turn the hand about the vertical so the blade's normal lies along n.
  Eigen::Vector3d nb = T_world_knife.linear() * T_knife_blade.linear().col(thin);
  nb.z() = 0.0;
  double phi = std::atan2(nb.cross(n).z(), nb.dot(n));
  if (phi > std::numbers::pi / 2) phi -= std::numbers::pi;
  if (phi < -std::numbers::pi / 2) phi += std::numbers::pi;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(phi, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
                            world.hand_pose().linear();
  const auto hand_for_edge = [&](const Eigen::Vector3d& p) {
    return pose_of(R, p - R * edge_tool);
  };
  const Eigen::Vector3d edge_start =
      stroke_plane - width * across + Eigen::Vector3d(0, 0, top + 0.01 - stroke_plane.z());
  const Eigen::Vector3d edge_end =
      stroke_plane + width * across + Eigen::Vector3d(0, 0, bottom + 0.001 - stroke_plane.z());
  const Eigen::Isometry3d T_start = hand_for_edge(edge_start);
  const double travel_z =
      std::max(world.hand_pose().translation().z() + (lowest < top ? top - lowest : 0.0),
               T_start.translation().z()) +
      options.approach_height;
  lift_and_carry(m, world, tool, T_start, travel_z, options);
  m.line_move(T_start, "the descent of '" + tool + "' to '" + name + "'");

  // The stroke: the blade edge goes down through the object along the cut
  // plane; reaching its bottom there cuts it.
  bool separated = false;
  const bool stroked = !m.failed();
  m.each_period([&] {
    if (separated || options.cut_fails || world.separated(name)) return;
    const Eigen::Vector3d e = edge_world();
    if (e.z() <= bottom + 0.002 && std::abs(n.dot(e - plane)) <= 0.005) {
      separated = world.separate(name);
    }
  });
  m.line_move(hand_for_edge(edge_end), "the cut of '" + name + "'", options.cut_speed);
  m.each_period(nullptr);
  Eigen::Isometry3d up = world.hand_pose();
  up.translation().z() = travel_z;
  m.line_move(up, "the lift of '" + tool + "' out of '" + name + "'");

  // The knife back where it was, also when the cut stopped part-way with
  // the knife still in the fingers (backing off would drop it anywhere).
  if (touching(world.contacts(), tool, "hand")) {
    const PrimitiveResult back =
        put_back_tool(world, tool, T_world_knife_start, travel_z, g.pre_grasp, options);
    if (!back.ok()) m.fail(back.status, back.message);
  }
  PrimitiveResult r = m.finish();
  r.separated = separated;
  r.stroked = stroked;
  return r;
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

PrimitiveResult back_off(PhysicsWorld& world, const PrimitiveOptions& options) {
  require_valid(options.validate());
  Mover m(world, options);
  // Whatever the hand touches now is what it is leaving: no target to
  // protect, only the arm's links are watched.
  m.grip(world.options().finger_range, "opening to back off");
  for (const auto& c : world.contacts()) {
    if (c.a == "hand") m.allow(c.b);
    if (c.b == "hand") m.allow(c.a);
    if (c.a == "arm") m.allow(c.b);
    if (c.b == "arm") m.allow(c.a);
  }
  Eigen::Isometry3d up = world.hand_pose();
  up.translation().z() += options.approach_height;
  m.line_move(up, "backing off");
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

PrimitiveResult stand_up(PhysicsWorld& world, const PrimitiveOptions& options) {
  require_valid(options.validate());
  Mover m(world, options);
  // Straight up first, well above every object: the joint move from a
  // hand reaching forward and down unfolds the elbow, and the hand dips on
  // the way (from 0.12 m above scenario 1's apples it swept through them).
  Eigen::Isometry3d up = world.hand_pose();
  up.translation().z() =
      std::max(up.translation().z(), world.options().T_world_base.translation().z() + 0.45);
  m.line_move(up, "lifting the hand to stand up");
  m.joint_move(Eigen::VectorXd::Zero(world.arm().dof()), "standing up");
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
    case PrimitiveStatus::empty:
      return "empty";
  }
  return "?";
}

}  // namespace aploop::exec
