#include "aploop/exec/primitives.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <optional>
#include <utility>

#include "aploop/core/error.hpp"
#include "aploop/core/text.hpp"
#include "aploop/core/validate.hpp"
#include "aploop/exec/holder_slot.hpp"
#include "aploop/exec/inverse_kinematics.hpp"
#include "aploop/exec/observe.hpp"

namespace aploop::exec {
namespace {

constexpr double kControlPeriod = 0.01;        // servo targets are updated at 100 Hz
constexpr double kFingerLength = 0.12;         // tool point to palm [m]
constexpr double kCollisionDistance = 0.0005;  // closer than this is touching for the watch [m]
constexpr double kRampLength = 0.02;  // straight lines speed up and slow down over this [m]
// A push toward a touch goes at full speed up to this short of the expected
// touch, then creeps at this fraction of the push speed [m, 1].
constexpr double kPushStandOff = 0.03;
constexpr double kCreepFraction = 0.25;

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
    stopped_ = false;  // stopped() tells about this line only
    const Eigen::Isometry3d T0 = world_.hand_pose();
    const double length = (T_goal.translation() - T0.translation()).norm();
    const int n = std::max(1, static_cast<int>(std::ceil(length / o_.cartesian_step)));
    const Eigen::Quaterniond q0(T0.linear());
    const Eigen::Quaterniond q1(T_goal.linear());
    Eigen::VectorXd seed = world_.arm_q();
    const double segment = length / n;
    for (int i = 1; i <= n; ++i) {
      const double s = static_cast<double>(i) / n;
      // Slower over the first and last 2 cm (down to a quarter of the
      // speed): stopped from full speed, the servoed arm overshot by ~3 mm
      // (measured: fingertips 1 mm above the table, aimed at 4 mm).
      const double from_ends = std::min(s - 0.5 / n, 1.0 - s + 0.5 / n) * length;
      const double v = speed * std::clamp(from_ends / kRampLength, 0.25, 1.0);
      const double dt = std::max(kControlPeriod, segment / v);
      const Eigen::Isometry3d T =
          pose_of(q0.slerp(s, q1).toRotationMatrix(),
                  T0.translation() + s * (T_goal.translation() - T0.translation()));
      const auto q = solve(T, seed);
      if (!q) {
        return fail(PrimitiveStatus::unreachable,
                    std::string(what) + ": no joint solution for the hand at " + format(T));
      }
      // The servo target moves on every control period, from one waypoint's
      // joints to the next: jumped a waypoint (1 cm) at a time, a slow line
      // was a staircase, and the arm rang ±5 mm after every step (measured
      // putting the knife into its holder at 0.03 m/s).
      const int sub = std::max(1, static_cast<int>(std::lround(dt / kControlPeriod)));
      for (int k = 1; k <= sub && !stopped_; ++k) {
        world_.set_arm_target(seed + (*q - seed) * (static_cast<double>(k) / sub));
        if (!advance(dt / sub, what)) return false;
      }
      seed = *q;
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
  v.positive("insert_speed", insert_speed);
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

// The lowest and highest coordinate along the world unit direction `d` of
// a body at pose T, shape by shape: a tilted capsule is its axis's
// coordinate plus its radius, not the box around its body-frame extent
// turned (a cucumber leaning on the board's edge, 11° up, came out 9 mm
// lower than it is, and the fingers went down into the table).
std::pair<double, double> span_along(const PhysicsBody& body, const Eigen::Isometry3d& T,
                                     const Eigen::Vector3d& d) {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  for (const auto& s : body.shapes) {
    const Eigen::Isometry3d Ts = T * s.T_body_shape;
    const Eigen::Vector3d d_shape = Ts.linear().transpose() * d;
    const double along_axis = std::abs(d_shape.z());
    double h = 0.0;
    switch (s.kind) {
      case ShapeKind::box:
        h = d_shape.cwiseAbs().dot(s.size);
        break;
      case ShapeKind::sphere:
        h = s.size.x();
        break;
      case ShapeKind::cylinder:
        h = along_axis * s.size.y() +
            s.size.x() * std::sqrt(std::max(0.0, 1.0 - along_axis * along_axis));
        break;
      case ShapeKind::capsule:
        h = along_axis * s.size.y() + s.size.x();
        break;
    }
    const double c = d.dot(Ts.translation());
    lo = std::min(lo, c - h);
    hi = std::max(hi, c + h);
  }
  return {lo, hi};
}

std::pair<double, double> vertical_span(const PhysicsBody& body, const Eigen::Isometry3d& T) {
  return span_along(body, T, Eigen::Vector3d::UnitZ());
}

// What a grasp from above leaves behind: how wide the fingers were opened
// (to open as wide again on release) and the object's extent.
struct Grasp {
  double pre_grasp = 0.0;
  BodyExtent extent;
};

// Opens the fingers just wider than `name`, approaches it from above, descends
// and closes; fails with the reason unless the fingers hold it.
// How deep and where a grasp from above takes an object.
struct GraspSpec {
  double depth = 0.8;  ///< the fingers' length over the object, as a fraction
  /// The grasp's centre on a part (a knife's handle), body frame; default
  /// the extent's centre.
  std::optional<Eigen::Vector3d> at_body;
  /// The fingertips at least this far above the object's bottom: a knife
  /// lying flat is 1.6 cm high, held 1 cm above the table only by its top
  /// 6 mm [m].
  double floor_gap = 0.01;
  /// Opened this much wider than the object per finger [m].
  double opening_margin = 0.02;
};

Grasp grasp_from_above(Mover& m, PhysicsWorld& world, const std::string& name,
                       const PrimitiveOptions& options, const char* what,
                       const GraspSpec& spec = {}) {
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
  if (spec.at_body) {
    const Eigen::Vector3d c = T_world_object * *spec.at_body;
    center.x() = c.x();
    center.y() = c.y();
  }
  // Heights from the extent turned into the world: a body lying on its side
  // (a cucumber, its long axis z horizontal) is low, not long.
  const auto [bottom, top] = vertical_span(body, T_world_object);
  const double grasp_z = std::max(bottom + spec.floor_gap, top - spec.depth * kFingerLength);
  const Eigen::Matrix3d R = hand_down(choose_yaw(T_world_object, extent));
  const Eigen::Vector3d above(center.x(), center.y(), top + options.approach_height);

  // Open just wider than the object: fully open fingers would hit the walls
  // of a bowl the object lies in, or its neighbours.
  g.pre_grasp = std::min(world.options().finger_range,
                         std::min(extent.half.x(), extent.half.y()) + spec.opening_margin);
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
  Eigen::Vector3d bottom_offset = T_world_object.linear() * extent.center_body;
  bottom_offset.z() = vertical_span(find_body(world, name), T_world_object).first -
                      T_world_object.translation().z();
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
  const Grasp g =
      grasp_from_above(m, world, name, options, "pour", {0.62, std::nullopt, 0.01, 0.02});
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

// Opens the fingers on a tool set down and takes the hand straight up, also
// a hand that came from the side (a knife picked up lying): the open
// fingers slide up off the handle's top. Leaving it, the tool may lean on
// the fingers or the last link as they go: no collision.
void let_go_of_tool(Mover& m, PhysicsWorld& world, const std::string& tool, double opening,
                    const PrimitiveOptions& options) {
  m.release();
  m.grip(opening, "the release of '" + tool + "'");
  m.allow(tool);
  Eigen::Isometry3d up = world.hand_pose();
  up.translation().z() += options.approach_height;
  m.line_move(up, "the retreat from '" + tool + "'");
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
  let_go_of_tool(m, world, tool, opening, options);
  return m.finish();
}

// A tool's blade as the insertion needs it, in the tool's frame: the centre
// of its tip (the end away from the handle), the direction toward the tip,
// and its wide side.
struct BladeGeometry {
  Eigen::Vector3d tip = Eigen::Vector3d::Zero();
  Eigen::Vector3d to_tip = -Eigen::Vector3d::UnitZ();
  Eigen::Vector3d wide = Eigen::Vector3d::UnitX();
};

BladeGeometry blade_geometry(const PhysicsBody& tool, const Shape& blade) {
  std::array<int, 3> axes = {0, 1, 2};
  std::sort(axes.begin(), axes.end(), [&](int a, int b) { return blade.size[a] < blade.size[b]; });
  const Eigen::Matrix3d R = blade.T_body_shape.linear();
  const Eigen::Vector3d c = blade.T_body_shape.translation();
  Eigen::Vector3d along = R.col(axes[2]);
  // The tip is the end away from the rest of the tool (the handle).
  if (along.dot(c - body_extent(tool).center_body) < 0.0) along = -along;
  BladeGeometry g;
  g.to_tip = along;
  g.tip = c + blade.size[axes[2]] * along;
  g.wide = R.col(axes[1]);
  return g;
}

// The tool's pose with its blade's tip `h` above the slot's floor centre,
// pointing down the slot, its wide side along the slot's long side (`side`
// = ±1: the two ways round).
Eigen::Isometry3d tool_in_slot(const HolderSlot& slot, const BladeGeometry& b, double side,
                               double h) {
  Eigen::Matrix3d U, V;
  U.col(0) = b.wide;
  U.col(1) = -b.to_tip;
  U.col(2) = U.col(0).cross(U.col(1));
  const Eigen::Matrix3d S = slot.T_world_slot.linear();
  V.col(0) = side * S.col(0);
  V.col(1) = S.col(2);
  V.col(2) = V.col(0).cross(V.col(1));
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = V * U.transpose();
  T.translation() = slot.T_world_slot * Eigen::Vector3d(0, 0, h) - T.linear() * b.tip;
  return T;
}

// The world position of the held tool's blade tip.
Eigen::Vector3d tip_now(const PhysicsWorld& world, const std::string& tool,
                        const BladeGeometry& b) {
  return world.pose(tool) * b.tip;
}

// The blade's tip in the slot's frame.
Eigen::Vector3d tip_in_slot(const PhysicsWorld& world, const std::string& tool,
                            const BladeGeometry& b, const HolderSlot& slot) {
  return slot.T_world_slot.inverse() * tip_now(world, tool, b);
}

// Puts the held `tool` into `holder`'s slot (the hand above at `travel_z`
// or lower): turned blade-down over the slot in the air, lowered to just
// above the holder's top, its pose in the fingers measured and the hand
// corrected, then down the slot's axis at insert_speed. A blade that stops
// above the slot's mouth (on a wall's top: the tool slides up in the
// fingers) is lifted, corrected from where it now sits, and tried again
// (three tries); inside the slot the fingers open and the tool slides the
// rest of the way on its own, and the hand goes straight up.
void insert_held(Mover& m, PhysicsWorld& world, const std::string& tool, const std::string& holder,
                 double opening, const PrimitiveOptions& options) {
  if (m.failed()) return;
  const PhysicsBody& tool_body = find_body(world, tool);
  const auto first = holder_slot(world, holder);
  require(first.has_value(), [&] { return "insert: '" + holder + "' has no slot"; });
  const Shape* blade = blade_for(tool_body, *first);
  require(blade != nullptr,
          [&] { return "insert: no blade of '" + tool + "' fits the slot of '" + holder + "'"; });
  const BladeGeometry b = blade_geometry(tool_body, *blade);
  m.hold(tool);
  const auto hand_for = [&](const HolderSlot& slot, double side, double h) {
    const Eigen::Isometry3d T_tool_object = world.hand_pose().inverse() * world.pose(tool);
    return Eigen::Isometry3d(tool_in_slot(slot, b, side, h) * T_tool_object.inverse());
  };
  constexpr double kMouth = 0.015;  // the tip above the holder's top before going in [m]
  // Of the two ways round, the one whose pose over the slot the arm reaches
  // nearer its present joints.
  const double h_over = first->depth + options.approach_height;
  double side = 0.0;
  Eigen::VectorXd q_over;
  for (double s : {1.0, -1.0}) {
    const auto q = m.solve(hand_for(*first, s, h_over), world.arm_q());
    const auto q_in = m.solve(hand_for(*first, s, 0.0), world.arm_q());
    if (!q || !q_in) continue;
    if (side == 0.0 || (*q - world.arm_q()).norm() < (q_over - world.arm_q()).norm()) {
      side = s;
      q_over = *q;
    }
  }
  if (side == 0.0) {
    m.fail(PrimitiveStatus::unreachable,
           "no joint solution for '" + tool + "' over the slot of '" + holder + "'");
    return;
  }
  m.joint_move(q_over, "the carry of '" + tool + "' over '" + holder + "'");
  m.setting_down();
  for (int attempt = 0; attempt < 3 && !m.failed(); ++attempt) {
    // Measured again each time: the tool turns and slides in the fingers,
    // and the loose holder may have moved.
    HolderSlot slot = *holder_slot(world, holder);
    m.line_move(hand_for(slot, side, slot.depth + kMouth), "aligning '" + tool + "' over the slot");
    slot = *holder_slot(world, holder);
    m.line_move(hand_for(slot, side, slot.depth + kMouth), "aligning '" + tool + "' over the slot");
    if (m.failed()) return;
    // Down the slot's axis; stopped when the tip lags the hand (blocked) by
    // more than 3 mm: the tool would be pushed up through the fingers.
    const Eigen::Isometry3d T_tool_object = world.hand_pose().inverse() * world.pose(tool);
    const Eigen::Vector3d tip_tool = T_tool_object * b.tip;
    m.stop_when([&](const std::vector<ContactPair>&) {
      const Eigen::Vector3d expected = world.hand_pose() * tip_tool;
      return (tip_now(world, tool, b) - expected).norm() > 0.003;
    });
    m.line_move(hand_for(slot, side, 0.003), "putting '" + tool + "' into '" + holder + "'",
                options.insert_speed);
    const bool blocked = m.stopped();
    m.stop_when(nullptr);
    if (m.failed()) return;
    const Eigen::Vector3d tip = tip_in_slot(world, tool, b, slot);
    const bool inside = tip.z() < slot.depth - 0.01 && std::abs(tip.x()) < slot.half_long &&
                        std::abs(tip.y()) < slot.half_narrow;
    if (!blocked || inside) break;
    if (attempt == 2) {
      m.fail(PrimitiveStatus::collided,
             "the blade of '" + tool + "' meets the top of '" + holder + "' beside its slot");
      return;
    }
    // Up out of the contact, and again from a fresh measurement.
    Eigen::Isometry3d up = world.hand_pose();
    up.translation() += 0.02 * slot.T_world_slot.linear().col(2);
    m.line_move(up, "lifting '" + tool + "' off the holder");
  }
  let_go_of_tool(m, world, tool, opening, options);
}

// Where the fingers take a tool (body frame): on its biggest shape (a
// knife's handle), the point along it nearest the shape's middle that
// leaves the open fingers 1 cm clear of every other object seen from above,
// else the clearest one: a knife dropped beside its holder was taken by the
// handle's end, and a finger hit the holder.
Eigen::Vector3d tool_grasp_point(const PhysicsWorld& world, const std::string& tool) {
  const PhysicsBody& body = find_body(world, tool);
  const Shape* handle = nullptr;
  for (const auto& s : body.shapes) {
    if (handle == nullptr || s.size.prod() > handle->size.prod()) handle = &s;
  }
  if (handle == nullptr) return Eigen::Vector3d::Zero();
  PhysicsBody one;
  one.shapes = {*handle};
  const BodyExtent he = body_extent(one);
  int along = 0;
  he.half.maxCoeff(&along);
  const Eigen::Isometry3d T = world.pose(tool);
  const double reach = he.half.minCoeff() + 0.012 + 0.016;    // the open finger's outer face [m]
  const double room = std::max(0.0, he.half[along] - 0.012);  // fingers 2.4 cm wide
  Eigen::Vector3d best = he.center_body;
  double best_clear = -std::numeric_limits<double>::infinity();
  for (double t = 0.0; t <= room + 1e-9; t += 0.005) {
    for (double sign : {1.0, -1.0}) {
      Eigen::Vector3d p = he.center_body;
      p[along] += sign * t;
      const Eigen::Vector2d pw = (T * p).head<2>();
      double clear = std::numeric_limits<double>::infinity();
      for (const auto& other : world.bodies()) {
        if (other.fixed || other.name == tool || !other.content.empty()) continue;
        const BodyExtent e = body_extent(other);
        const Eigen::Isometry3d To = world.pose(other.name);
        const Eigen::Vector2d c = (To * e.center_body).head<2>();
        const Eigen::Vector2d h = (To.linear().cwiseAbs() * e.half).head<2>();
        const Eigen::Vector2d d = ((pw - c).cwiseAbs() - h).cwiseMax(0.0);
        clear = std::min(clear, d.norm() - reach);
      }
      if (clear >= 0.01) return p;
      if (clear > best_clear) {
        best_clear = clear;
        best = p;
      }
    }
  }
  return best;
}

// The body (other than `tool`) whose slot holds the tool's blade tip now:
// the holder a knife stands in, or "".
std::string holder_of(const PhysicsWorld& world, const std::string& tool) {
  const PhysicsBody& t = find_body(world, tool);
  for (const auto& b : world.bodies()) {
    if (b.name == t.name || !b.content.empty()) continue;
    if (!fits_into_slot(world, tool, b.name)) continue;
    const auto slot = holder_slot(world, b.name);
    const Shape* blade = blade_for(t, *slot);
    const Eigen::Vector3d tip = tip_in_slot(world, tool, blade_geometry(t, *blade), *slot);
    if (tip.z() < slot->depth && std::abs(tip.x()) < slot->half_long + 0.002 &&
        std::abs(tip.y()) < slot->half_narrow + 0.002) {
      return b.name;
    }
  }
  return "";
}
}  // namespace

PrimitiveResult insert_into_holder(PhysicsWorld& world, std::string_view tool,
                                   std::string_view holder, const PrimitiveOptions& options) {
  require_valid(options.validate());
  const std::string name(tool);
  const std::string into(holder);
  const PhysicsBody& body = find_body(world, name);
  const auto slot = holder_slot(world, into);
  require(slot.has_value() && blade_for(body, *slot) != nullptr,
          [&] { return "insert: '" + into + "' has no slot that a blade of '" + name + "' fits"; });
  PrimitiveOptions o = options;
  o.slip_fraction = -1.0;  // the slip fault strikes pick and place and the cut's carry
  Mover m(world, o);
  // By the handle, the fingertips just above what the tool lies on: a knife
  // lying flat is 1.6 cm high.
  const Grasp g = grasp_from_above(m, world, name, o, "insert",
                                   {0.8, tool_grasp_point(world, name), 0.005, 0.012});
  if (m.failed()) return m.finish();
  // Up high enough for the tool to turn blade-down above the holder.
  m.hold(name);
  Eigen::Isometry3d lifted = world.hand_pose();
  lifted.translation().z() =
      std::max(lifted.translation().z() + o.approach_height,
               slot->T_world_slot.translation().z() + slot->depth + o.approach_height +
                   2.0 * body_extent(body).half.maxCoeff());
  m.line_move(lifted, "the lift of '" + name + "'");
  insert_held(m, world, name, into, g.pre_grasp, o);
  return m.finish();
}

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
  // The holder it stands in, if any: it goes back into its slot.
  const std::string holder = holder_of(world, tool);
  // A shallower grasp than for objects: the handle's top would otherwise
  // reach into the last link's housing (6 cm past the flange).
  const Grasp g = grasp_from_above(m, world, tool, options, "cut",
                                   {0.6, tool_grasp_point(world, tool), 0.01, 0.02});
  if (m.failed()) return m.finish();
  if (!holder.empty()) {
    // Out of the slot along its axis, slowly: pulled straight up at speed,
    // the leaning blade dragged the loose holder ~1 cm and turned it ~3°.
    const HolderSlot slot = *holder_slot(world, holder);
    const PhysicsBody& kb = find_body(world, tool);
    const BladeGeometry bg = blade_geometry(kb, *blade_for(kb, slot));
    const double out = slot.depth + 0.01 - tip_in_slot(world, tool, bg, slot).z();
    m.hold(tool);
    Eigen::Isometry3d up = world.hand_pose();
    up.translation() += std::max(0.0, out) * slot.T_world_slot.linear().col(2);
    m.line_move(up, "taking '" + tool + "' out of '" + holder + "'", options.insert_speed);
  }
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
  // Heights per shape, as the grasp's: the box around the body-frame extent,
  // turned, put a cucumber rolled on the board 3 mm below its true bottom,
  // so the edge, stopped by the board, never came within 2 mm of that
  // bottom and a full stroke did not split it.
  const auto [bottom, top] = vertical_span(obj, T_obj);
  const Eigen::Vector3d across = Eigen::Vector3d::UnitZ().cross(n);
  // The stroke's half-length across, per shape too, from the plane point:
  // the turned box of a cucumber re-placed 5° off and rolled on its axis
  // came out 4.5 cm wide for a 2 cm radius, and the start and the lift out
  // of the stroke's far end were beyond the arm's reach in every way.
  const auto [across_lo, across_hi] = span_along(obj, T_obj, across);
  const double width =
      std::max(across_hi - across.dot(stroke_plane), across.dot(stroke_plane) - across_lo);

  // Turn the hand about the vertical so the blade's normal lies along n.
  Eigen::Vector3d nb = T_world_knife.linear() * T_knife_blade.linear().col(thin);
  nb.z() = 0.0;
  double phi = std::atan2(nb.cross(n).z(), nb.dot(n));
  if (phi > std::numbers::pi / 2) phi -= std::numbers::pi;
  if (phi < -std::numbers::pi / 2) phi += std::numbers::pi;
  const Eigen::Matrix3d R_held = world.hand_pose().linear();
  Eigen::Matrix3d R;
  const auto hand_for_edge = [&](const Eigen::Vector3d& p) {
    return pose_of(R, p - R * edge_tool);
  };
  const auto stroke_edge = [&](double way, double z) {
    return Eigen::Vector3d(stroke_plane + way * width * across +
                           Eigen::Vector3d(0, 0, z - stroke_plane.z()));
  };
  const double lift_z = world.hand_pose().translation().z() + (lowest < top ? top - lowest : 0.0);
  // Four ways to make the same stroke: the blade turned by phi or half a
  // turn more (its normal reversed, the same plane), the edge sliding across
  // either way. The first whose carry, start and end the arm reaches; the
  // first one as before when none does (its failure is reported). After
  // re-plans, a cucumber on a pushed board left the one way's carry
  // without a joint solution ("no joint solution above the goal").
  double way = -1.0;
  double travel_z = 0.0;
  bool found = false;
  const double hand_z = world.hand_pose().translation().z();
  for (int low = 0; low < 2 && !found; ++low) {
    for (const auto& [turn, w] :
         std::array<std::pair<double, double>, 4>{{{phi, -1.0},
                                                   {phi, 1.0},
                                                   {phi + std::numbers::pi, -1.0},
                                                   {phi + std::numbers::pi, 1.0}}}) {
      R = Eigen::AngleAxisd(turn, Eigen::Vector3d::UnitZ()).toRotationMatrix() * R_held;
      const Eigen::Isometry3d start = hand_for_edge(stroke_edge(w, top + 0.01));
      // Carried high (clear of everything by the knife's own length), or,
      // when that is out of reach, no higher than the hand is now and the
      // approach height above the stroke's start.
      Eigen::Isometry3d over = start;
      over.translation().z() =
          low == 0 ? std::max(lift_z, start.translation().z()) + options.approach_height
                   : std::max(hand_z, start.translation().z() + options.approach_height);
      const auto q_over = m.solve(over, world.arm_q());
      const auto q_start = q_over ? m.solve(start, *q_over) : std::nullopt;
      const Eigen::Isometry3d end = hand_for_edge(stroke_edge(-w, bottom + 0.001));
      const auto q_end = q_start ? m.solve(end, *q_start) : std::nullopt;
      Eigen::Isometry3d up = end;
      up.translation().z() = over.translation().z();
      if (q_end && m.solve(up, *q_end)) {
        way = w;
        travel_z = over.translation().z();
        found = true;
        break;
      }
    }
  }
  if (!found) R = Eigen::AngleAxisd(phi, Eigen::Vector3d::UnitZ()).toRotationMatrix() * R_held;
  const Eigen::Vector3d edge_start = stroke_edge(way, top + 0.01);
  const Eigen::Vector3d edge_end = stroke_edge(-way, bottom + 0.001);
  const Eigen::Isometry3d T_start = hand_for_edge(edge_start);
  if (!found) travel_z = std::max(lift_z, T_start.translation().z()) + options.approach_height;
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
  if (!m.failed() && !m.solve(up, world.arm_q())) {
    // Out of the arm's reach that high (a cucumber on a pushed board):
    // only as high as the carry to the stroke came down from the start.
    up.translation().z() = T_start.translation().z() + options.approach_height;
  }
  m.line_move(up, "the lift of '" + tool + "' out of '" + name + "'");

  // The knife back where it was, also when the cut stopped part-way with
  // the knife still in the fingers (backing off would drop it anywhere).
  if (touching(world.contacts(), tool, "hand")) {
    PrimitiveResult back;
    if (!holder.empty()) {
      PrimitiveOptions o = options;
      o.slip_fraction = -1.0;
      Mover back_mover(world, o);
      back_mover.target(tool);
      insert_held(back_mover, world, tool, holder, g.pre_grasp, o);
      back = back_mover.finish();
    } else {
      back = put_back_tool(world, tool, T_world_knife_start, travel_z, g.pre_grasp, options);
    }
    if (!back.ok()) m.fail(back.status, back.message);
  }
  PrimitiveResult r = m.finish();
  r.separated = separated;
  r.stroked = stroked;
  return r;
}

namespace {

// Where a push puts the open fingers (a fork across the push direction d):
// behind the object at `start`, the fingertips at `push_z`, each finger's
// inner face `opening` from the middle.
struct PushGeometry {
  Eigen::Vector3d d;
  Eigen::Vector3d start;
  double push_z = 0.0;
  double top = 0.0;
  double opening = 0.0;
  Eigen::Matrix3d R;
};

PushGeometry push_geometry(const PhysicsWorld& world, const std::string& name,
                           const Eigen::Vector3d& direction) {
  PushGeometry g;
  g.d = Eigen::Vector3d(direction.x(), direction.y(), 0.0).normalized();
  const Eigen::Vector3d& d = g.d;
  const PhysicsBody& body = find_body(world, name);
  const BodyExtent extent = body_extent(body);
  const Eigen::Isometry3d T_world_object = world.pose(name);
  const Eigen::Vector3d center = T_world_object * extent.center_body;
  // Heights in the world, as for grasps: from the body-frame extent, a
  // cucumber lying on its side (long axis z horizontal) had its "bottom"
  // 8 cm below the table, and the fork went down into the board or the
  // table behind it.
  const auto [bottom, top] = vertical_span(body, T_world_object);
  g.top = top;
  // Half the object's width along d, plus the finger's half-thickness and a
  // gap to descend in. Widths per shape, from the centre (as the heights):
  // the box of an apple turned by a first push came out up to 2.2 times its
  // radius across, so the re-planned push opened the fork 5.2 cm per finger
  // around a 4 cm apple, which passed between the fingers (scenario 1).
  const auto half_along = [&](const Eigen::Vector3d& u) {
    const auto [lo, hi] = span_along(body, T_world_object, u);
    return std::max(hi - u.dot(center), u.dot(center) - lo);
  };
  const double reach_back = half_along(d) + 0.012 + 0.02;
  // Fingers across the push direction, so their broad faces push.
  g.R = hand_down(std::atan2(d.y(), d.x()));
  g.start = center - reach_back * d;
  g.push_z = bottom + std::min(0.015, 0.5 * (top - bottom));
  // The open fingers make a fork across the push direction that cradles the
  // object between two contacts: a single fingertip lets a round object
  // slip sideways off it and miss what it is pushed toward.
  const Eigen::Vector3d across(-d.y(), d.x(), 0.0);
  const double half_across = half_along(across);
  g.opening = std::min(world.options().finger_range, 0.6 * half_across);
  return g;
}

}  // namespace

std::string push_blocked_by(const PhysicsWorld& world, std::string_view object,
                            const Eigen::Vector3d& direction) {
  const std::string name(object);
  const PushGeometry g = push_geometry(world, name, direction);
  // The fork's box at the start, in the world's axes (conservative): the
  // fingers 2.4 cm wide along d, 1.6 cm thick outside the opening, from the
  // fingertips up to the palm.
  const Eigen::Vector3d across(-g.d.y(), g.d.x(), 0.0);
  const Eigen::Vector2d fork_half =
      (0.012 * g.d.cwiseAbs() + (g.opening + 0.016) * across.cwiseAbs()).head<2>();
  constexpr double kGap = 0.003;  // closer than this counts as in the way [m]
  for (const auto& b : world.bodies()) {
    if (b.name == name || !b.content.empty()) continue;
    const BodyExtent e = body_extent(b);
    const Eigen::Isometry3d T = b.fixed ? b.T_world_body : world.pose(b.name);
    const Eigen::Vector3d c = T * e.center_body;
    const Eigen::Vector3d h = T.linear().cwiseAbs() * e.half;
    if (c.z() + h.z() + kGap <= g.push_z || c.z() - h.z() - kGap >= g.push_z + kFingerLength) {
      continue;
    }
    const Eigen::Vector2d gap =
        (c.head<2>() - g.start.head<2>()).cwiseAbs() - h.head<2>() - fork_half;
    if (gap.maxCoeff() < kGap) return b.name;
  }
  return "";
}

PrimitiveResult push(PhysicsWorld& world, std::string_view object, const Eigen::Vector3d& direction,
                     double distance, const PrimitiveOptions& options, std::string_view until) {
  require_valid(options.validate());
  require(Eigen::Vector2d(direction.x(), direction.y()).norm() > 1e-9 && direction.allFinite(),
          "push: direction must have a horizontal part");
  require(std::isfinite(distance) && distance > 0.0 && distance <= 1.0,
          [&] { return "push: distance " + format_number(distance) + " m must be in (0, 1] m"; });
  const PhysicsBody& body = find_body(world, object);
  require(!body.fixed, [&] { return "push: '" + body.name + "' is fixed"; });
  Mover m(world, options);
  const std::string name(object);
  m.target(name);
  const PushGeometry g = push_geometry(world, name, direction);
  const Eigen::Vector3d& d = g.d;
  const Eigen::Vector3d& start = g.start;
  const Eigen::Matrix3d& R = g.R;
  const double push_z = g.push_z;
  const double top = g.top;
  m.grip(g.opening, "opening the fork");
  if (const auto q = m.solve(pose_of(R, {start.x(), start.y(), top + options.approach_height}),
                             world.arm_q())) {
    m.joint_move(*q, "the approach behind '" + name + "'");
  } else {
    m.fail(PrimitiveStatus::unreachable, "no joint solution behind '" + name + "'");
  }
  m.line_move(pose_of(R, {start.x(), start.y(), push_z}), "the descent behind '" + name + "'");
  const Eigen::Vector3d end = start + (distance + 0.02) * d;
  // How close the two must come for the push to stop [m]; set per phase.
  double touch_at = 0.0;
  if (!until.empty()) {
    const std::string other(until);
    // Stopped at a real touch, not at the first listing within MuJoCo's
    // 4 mm margin: two box faces left ~1 mm apart inside the margin blew
    // apart a few tenths of a second later (MuJoCo 2.2 reported them 6 cm
    // deep in each other and shot the lighter one 6 cm away).
    m.stop_when([name, other, &touch_at](const std::vector<ContactPair>& contacts) {
      return std::any_of(contacts.begin(), contacts.end(), [&](const ContactPair& c) {
        return ((c.a == name && c.b == other) || (c.a == other && c.b == name)) &&
               c.distance <= touch_at;
      });
    });
    // Up to a stand-off before the expected touch at full speed, then a
    // creep: stopped at the touch from full speed, the fork ran on and shoved
    // what it pushed against 4 mm on (scenario 1's pedestal, off the green
    // apple it stood against: apart to the simulator, touching to the
    // camera). The touch is expected at `distance` along the line (the
    // fork's 2 cm gap to the object, then the object's way), the end 2 cm on.
    // A touch already at full speed stops only at zero distance: stopped
    // 0.45 mm apart, the cube in PushTogetherMakesTheCubesTouch was shot
    // 6 cm off. Creeping, the watch's touching distance: stopped at zero,
    // scenario 1's red apple came to rest just off the pedestal, which the
    // camera saw as apart.
    const double creep_from = std::max(0.0, distance - kPushStandOff);
    const Eigen::Vector3d near = start + creep_from * d;
    m.line_move(pose_of(R, {near.x(), near.y(), push_z}), "the push of '" + name + "'",
                options.push_speed);
    touch_at = kCollisionDistance;
  }
  if (!m.stopped()) {
    m.line_move(pose_of(R, {end.x(), end.y(), push_z}), "the push of '" + name + "'",
                until.empty() ? options.push_speed : kCreepFraction * options.push_speed);
  }
  if (!until.empty() && !m.failed() && !m.stopped()) {
    m.fail(PrimitiveStatus::missed_contact, "'" + name + "' was pushed " + format_number(distance) +
                                                " m without touching '" + std::string(until) + "'");
  }
  // Off the object first, then straight up from wherever the push ended
  // (it may have stopped early): lifted while still pressing, the fingers
  // dragged the cube up by friction and tipped it into its neighbour
  // (measured: MuJoCo then reported the two boxes 6 cm deep in each other
  // and shot the neighbour 6 cm away).
  Eigen::Isometry3d off = world.hand_pose();
  off.translation() -= 0.01 * d;
  m.line_move(off, "backing off '" + name + "'");
  Eigen::Isometry3d retreat = world.hand_pose();
  retreat.translation().z() = top + options.approach_height;
  m.line_move(retreat, "the retreat from '" + name + "'", options.push_speed);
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
