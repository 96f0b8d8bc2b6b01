#include "aploop/exec/executor.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>

#include "aploop/core/error.hpp"
#include "aploop/core/stopwatch.hpp"
#include "aploop/core/validate.hpp"
#include "aploop/exec/holder_slot.hpp"
#include "aploop/sec/replan.hpp"
#include "aploop/sec/scene_json.hpp"
#include "aploop/sec/task.hpp"

namespace aploop::exec {
namespace {

const PhysicsBody& body_named(const PhysicsWorld& world, const std::string& name) {
  const PhysicsBody* b = world.find_body(name);
  if (b == nullptr) throw Error("execute: '" + name + "' is not a body of the world");
  return *b;
}

// Centre and horizontal radius of a body's footprint, in the world.
struct Footprint {
  Eigen::Vector3d center;
  double radius = 0.0;
  double top = 0.0;
};

Footprint footprint(const PhysicsWorld& world, const PhysicsBody& body) {
  const BodyExtent e = body_extent(body);
  const Eigen::Isometry3d T = body.fixed ? body.T_world_body : world.pose(body.name);
  const Eigen::Vector3d half_world = T.linear().cwiseAbs() * e.half;
  Footprint f;
  f.center = T * e.center_body;
  f.top = f.center.z() + half_world.z();
  // The radius of a circle about the centre that holds the body seen from
  // above: round shapes standing upright count with their true radius (an
  // apple is not the diagonal of its bounding box).
  for (const auto& s : body.shapes) {
    const Eigen::Isometry3d Ts = T * s.T_body_shape;
    const double offset = (Ts.translation() - f.center).head<2>().norm();
    const bool upright = std::abs(Ts.linear()(2, 2)) > 0.99;
    double r = 0.0;
    if (s.kind == ShapeKind::sphere || (upright && s.kind != ShapeKind::box)) {
      r = s.size.x();
    } else {
      Eigen::Vector3d half = s.size;
      if (s.kind != ShapeKind::box)
        half = Eigen::Vector3d(s.size.x(), s.size.x(), s.size.y() + s.size.x());
      r = (Ts.linear().cwiseAbs() * half).head<2>().norm();
    }
    f.radius = std::max(f.radius, offset + r);
  }
  return f;
}

// Footprints of the free bodies other than `a` and `b`, computed once per
// search instead of once per candidate.
std::vector<Footprint> obstacles(const PhysicsWorld& world, const std::string& a,
                                 const std::string& b = {}) {
  std::vector<Footprint> out;
  for (const auto& other : world.bodies()) {
    if (other.fixed || other.name == a || other.name == b) continue;
    out.push_back(footprint(world, other));
  }
  return out;
}

// A free spot on the global support for `object`: inside the table and the
// arm's comfortable reach, clear of every other object by `clearance`,
// nearest to where the object is now. Deterministic (a fixed grid).
std::optional<Eigen::Vector3d> free_spot(const PhysicsWorld& world, const std::string& object,
                                         const std::string& table, double clearance) {
  const PhysicsBody& table_body = body_named(world, table);
  const Footprint t = footprint(world, table_body);
  const BodyExtent te = body_extent(table_body);
  const Footprint self = footprint(world, body_named(world, object));
  const std::vector<Footprint> others = obstacles(world, object);
  const Eigen::Vector2d base = world.options().T_world_base.translation().head<2>();
  std::optional<Eigen::Vector3d> best;
  double best_distance = std::numeric_limits<double>::infinity();
  for (double x = t.center.x() - te.half.x(); x <= t.center.x() + te.half.x(); x += 0.02) {
    for (double y = t.center.y() - te.half.y(); y <= t.center.y() + te.half.y(); y += 0.02) {
      const Eigen::Vector2d p(x, y);
      if (std::abs(x - t.center.x()) > te.half.x() - self.radius - 0.01 ||
          std::abs(y - t.center.y()) > te.half.y() - self.radius - 0.01) {
        continue;
      }
      const double r = (p - base).norm();
      if (r < 0.44 || r > 0.72) continue;
      bool clear = true;
      for (const Footprint& f : others) {
        if ((f.center.head<2>() - p).norm() < f.radius + self.radius + clearance) {
          clear = false;
          break;
        }
      }
      if (!clear) continue;
      const double d = (p - self.center.head<2>()).norm();
      if (d < best_distance) {
        best_distance = d;
        best = Eigen::Vector3d(x, y, t.top);
      }
    }
  }
  return best;
}

// Distance from point p to the segment a–b (2-D).
double segment_distance(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                        const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double t =
      ab.squaredNorm() > 0 ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

// Where `main` should end up against `secondary` when pushed together: the
// side of `secondary` reachable on a straight path that passes no other
// object and ends touching no other object, the shortest such path. The
// planner knows only that the two must touch; which side is geometry.
std::optional<Eigen::Vector3d> push_goal(const PhysicsWorld& world, const std::string& main,
                                         const std::string& secondary) {
  const Footprint m = footprint(world, body_named(world, main));
  const Footprint s = footprint(world, body_named(world, secondary));
  const std::vector<Footprint> others = obstacles(world, main, secondary);
  constexpr double kMargin = 0.01;
  std::optional<Eigen::Vector3d> best;
  double best_length = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 36; ++k) {
    const double angle = k * std::numbers::pi / 18.0;
    const Eigen::Vector2d u(std::cos(angle), std::sin(angle));
    const Eigen::Vector2d end = s.center.head<2>() + (s.radius + m.radius) * u;
    bool clear = true;
    for (const Footprint& f : others) {
      if (segment_distance(f.center.head<2>(), m.center.head<2>(), end) <
          f.radius + m.radius + kMargin) {
        clear = false;
        break;
      }
    }
    const double length = (end - m.center.head<2>()).norm();
    if (clear && length < best_length) {
      best_length = length;
      best = Eigen::Vector3d(end.x(), end.y(), m.center.z());
    }
  }
  return best;
}

PrimitiveResult unsupported(const std::string& action) {
  PrimitiveResult r;
  r.status = PrimitiveStatus::unreachable;
  r.message = "no movement primitive for '" + action + "' yet";
  return r;
}

// Carries out one plan step with the primitive its action needs.
PrimitiveResult run_step(PhysicsWorld& world, const sec::PlanStep& step, const sec::Scene& scene,
                         const ExecuteOptions& o, bool& supported) {
  supported = true;
  const std::string& action = step.action->name;
  // A content (particles, the poured sauce) is no body an arm can take.
  for (const std::string* role : {&step.main, &step.primary, &step.secondary}) {
    if (role->empty()) continue;
    const bool body = std::any_of(world.bodies().begin(), world.bodies().end(),
                                  [&](const PhysicsBody& b) { return b.name == *role; });
    if (!body) {
      supported = false;
      PrimitiveResult r;
      r.status = PrimitiveStatus::unreachable;
      r.message = "no movement primitive for '" + action + "' with '" + *role +
                  "', which is no rigid body (a content's particles)";
      return r;
    }
  }
  std::string table;
  for (std::size_t i = 0; i < scene.size(); ++i) {
    if (scene.is_global_support(i)) table = scene.name(i);
  }
  const auto place_on_table = [&](const std::string& object) {
    const auto spot = free_spot(world, object, table, o.free_spot_clearance);
    if (!spot) {
      PrimitiveResult r;
      r.status = PrimitiveStatus::unreachable;
      r.message = "no free spot on '" + table + "' within reach for '" + object + "'";
      return r;
    }
    return pick_and_place(world, object, *spot, o.primitive);
  };
  if (action == "put on top") {
    const auto target = scene.find(step.secondary);
    if (target && scene.is_global_support(*target)) return place_on_table(step.main);
    // A knife onto its holder (the kitchen rule's error routine): into the
    // slot, not onto the walls' top.
    if (fits_into_slot(world, step.main, step.secondary)) {
      return insert_into_holder(world, step.main, step.secondary, o.primitive);
    }
    const Footprint f = footprint(world, body_named(world, step.secondary));
    return pick_and_place(world, step.main, {f.center.x(), f.center.y(), f.top}, o.primitive);
  }
  if (action == "take down" || action == "uncover by pick and place") {
    return place_on_table(step.main);
  }
  if (action == "push together") {
    const auto goal = push_goal(world, step.main, step.secondary);
    if (!goal) {
      PrimitiveResult r;
      r.status = PrimitiveStatus::unreachable;
      r.message = "no free side of '" + step.secondary + "' to push '" + step.main + "' against";
      return r;
    }
    Eigen::Vector3d d = *goal - world.pose(step.main).translation();
    d.z() = 0.0;
    return push(world, step.main, d, d.norm() + 0.02, o.primitive, step.secondary);
  }
  if (action == "push apart") {
    const Eigen::Vector3d from = footprint(world, body_named(world, step.primary)).center;
    Eigen::Vector3d d = world.pose(step.main).translation() - from;
    d.z() = 0.0;
    if (d.norm() < 1e-6) d = Eigen::Vector3d::UnitX();
    // Apart is apart, however it is done: when the fork cannot come down
    // behind the object because what it is pushed from lies low under it
    // (a cucumber slipped onto the board's edge has the board there), it is
    // picked and set down on a free spot instead. Only then: the fork's box
    // is conservative, and scenario 1's pedestal pushed from an apple
    // beside it was pushed well before.
    if (push_blocked_by(world, step.main, d) == step.primary &&
        footprint(world, body_named(world, step.primary)).top <
            footprint(world, body_named(world, step.main)).center.z()) {
      return place_on_table(step.main);
    }
    return push(world, step.main, d, 0.06, o.primitive);
  }
  if (action == "drop") {
    // Released just above the secondary's top (a container's rim): the object
    // falls the last few centimetres into it.
    const Footprint f = footprint(world, body_named(world, step.secondary));
    return drop(world, step.main, {f.center.x(), f.center.y(), f.top}, o.drop_height, o.primitive);
  }
  if (action == "pour") {
    return pour(world, step.main, step.secondary, o.primitive);
  }
  if (action == "cut") {
    return cut(world, step.main, step.secondary, o.primitive);
  }
  supported = false;
  return unsupported(action);
}

}  // namespace

std::string ExecuteOptions::validate(std::string_view owner) const {
  Validator v(owner);
  v.nested(primitive.validate(v.child("primitive")));
  v.nested(observe.validate(v.child("observe")));
  v.nested(planner.validate(v.child("planner")));
  v.non_negative("max_replans", max_replans);
  v.non_negative("settle_time", settle_time);
  v.non_negative("rest_timeout", rest_timeout);
  v.positive("still_speed", still_speed);
  v.in_range("free_spot_clearance", free_spot_clearance, 0.0, 0.2);
  v.in_range("drop_height", drop_height, 0.0, 0.5);
  v.nested(faults.validate(v.child("faults")));
  return v.message();
}

std::string sem_text(const sec::Scene& scene) {
  std::string out;
  for (std::size_t i = 0; i < scene.size(); ++i) out += sec::sem_row(scene, i) + "\n";
  return out;
}

ExecutionResult execute(PhysicsWorld& world, const sec::Planner& planner,
                        const sec::Scene& reference, const std::vector<sec::Target>& targets,
                        const sec::RuleSet* rules, const ExecuteOptions& options,
                        const std::function<void(const ExecStep&)>& on_step) {
  require_valid(options.validate());
  Stopwatch wall;
  const double t0 = world.time();
  ExecutionResult result;
  FaultInjector faults(options.faults, options.seed);
  std::vector<std::string>* fault_log = nullptr;  // of the step under way

  // One look once the scene has come to rest (or the timeout has passed);
  // the perception faults strike here.
  const auto perceive = [&](const sec::Scene& ref) {
    return options.observer ? options.observer(world, ref)
                            : observe_contacts(world, ref, options.observe);
  };
  const auto look = [&](const sec::Scene& ref, double settle) {
    world.step(settle);
    // The world settles before it is looked at. (With the camera this
    // stands in for waiting until successive frames stop changing.)
    for (double waited = 0.0;
         waited < options.rest_timeout && world.fastest_body().second > options.still_speed;
         waited += 0.05) {
      world.step(0.05);
    }
    Observation o = perceive(ref);
    for (double waited = 0.0; !o.at_rest() && waited < options.rest_timeout; waited += 0.25) {
      world.step(0.25);
      o = perceive(ref);
    }
    if (o.at_rest()) {
      const std::string what = faults.corrupt(o);
      if (!what.empty() && fault_log != nullptr) fault_log->push_back(what);
    }
    return o;
  };
  // What the loop believes: looks (a frame apart) until two in a row agree,
  // at most kMaxLooks. A perception slip — an object missed, a contact seen
  // that is not there — does not survive the next frame; the world does.
  const auto observe_at_rest = [&](const sec::Scene& ref) {
    constexpr int kMaxLooks = 5;
    Observation last = look(ref, options.settle_time);
    for (int n = 1; n < kMaxLooks; ++n) {
      Observation next = look(ref, 0.05);
      const bool agree =
          last.at_rest() && next.at_rest() && sec::compare_scenes(last.scene, next.scene).empty();
      last = std::move(next);
      if (agree) break;
    }
    return last;
  };
  const auto finish = [&](ExecStatus status, std::string reason, const sec::Scene& scene) {
    result.status = status;
    result.reason = std::move(reason);
    result.final_scene = scene;
    const Observation truth = observe_contacts(world, scene, options.observe);
    result.truth_agrees = truth.at_rest() && sec::compare_scenes(scene, truth.scene).empty();
    result.struck = faults.struck();
    result.sim_time = world.time() - t0;
    result.wall_time = wall.elapsed_seconds();
    return result;
  };

  Observation observed = observe_at_rest(reference);
  if (!observed.at_rest()) {
    return finish(
        ExecStatus::escalated,
        "the scene does not come to rest: '" + observed.unsupported.front() + "' rests on nothing",
        observed.scene);
  }
  for (int attempt = 0;; ++attempt) {
    sec::TaskResult task;
    try {
      task = sec::plan_task(planner, observed.scene, targets, rules, options.planner, "execute");
    } catch (const Error& e) {
      // The target no longer fits what is observed (an object of it fell
      // off the table, say): nothing to plan, the human must know.
      return finish(ExecStatus::escalated, std::string("the target cannot be planned: ") + e.what(),
                    observed.scene);
    }
    if (task.status != sec::PlanStatus::kSolved || task.plans.empty()) {
      return finish(
          ExecStatus::escalated,
          "no plan from the observed scene: " +
              (task.message.empty() ? std::string(sec::to_string(task.status)) : task.message),
          observed.scene);
    }
    const sec::Plan& plan = task.plans.front();
    bool deviated = false;
    for (std::size_t k = 0; k < plan.steps.size() && !deviated; ++k) {
      const sec::PlanStep& step = plan.steps[k];
      ExecStep record;
      record.replan = attempt;
      record.action = step.action->name;
      record.main = step.main;
      record.primary = step.primary;
      record.secondary = step.secondary;
      record.t_start = world.time() - t0;
      fault_log = &record.faults;
      ExecuteOptions step_options = options;
      step_options.primitive.slip_fraction = faults.draw_slip();
      if (step.action->name == "cut") {
        const CutFault cf = faults.draw_cut();
        if (cf.miss) {
          // Beyond the object's end along the cut plane's normal, on the
          // side nearer the arm: on the far side the stroke's start was out
          // of reach (measured in scenario 4), and a miss should be a miss.
          const PhysicsBody& b = body_named(world, step.main);
          const BodyExtent e = body_extent(b);
          const Eigen::Isometry3d T = world.pose(step.main);
          const Eigen::Vector3d n =
              T.linear() * (b.split ? b.split->plane_normal : Eigen::Vector3d::UnitX());
          const Eigen::Vector3d to_base =
              world.options().T_world_base.translation() - T * e.center_body;
          const double side = n.head<2>().dot(to_base.head<2>()) >= 0.0 ? 1.0 : -1.0;
          step_options.primitive.cut_offset = side * std::min(0.5, e.half.maxCoeff() + 0.03);
          record.faults.push_back("cut-miss: the stroke passes beside '" + step.main + "'");
        }
        if (cf.fail) {
          step_options.primitive.cut_fails = true;
          record.faults.push_back("cut-fail: '" + step.main + "' does not come apart");
        }
      }
      bool supported = true;
      record.primitive = run_step(world, step, observed.scene, step_options, supported);
      if (record.primitive.stroked) {
        // A cut fault strikes only if the stroke happened (not when the
        // knife was lost on the way to it).
        faults.struck().cut_miss += step_options.primitive.cut_offset != 0.0 ? 1 : 0;
        faults.struck().cut_fail += step_options.primitive.cut_fails ? 1 : 0;
      }
      // Stopped part-way, the hand may still hold or touch something: away
      // from it before looking, so that the next primitive starts free.
      if (supported && !record.primitive.ok()) (void)back_off(world, options.primitive);
      if (supported && options.clear_view) (void)stand_up(world, options.primitive);
      if (step_options.primitive.slip_fraction >= 0.0 &&
          record.primitive.status == PrimitiveStatus::slipped) {
        record.faults.push_back("slip: the grasp opened during the transport");
        ++faults.struck().slip;
        if (step.action->name == "cut") ++faults.struck().knife_drop;
      }
      if (record.primitive.content_in_target >= 0.0) {
        result.poured_fraction = record.primitive.content_in_target;
      }
      if (const std::string pushed = faults.maybe_push(world); !pushed.empty()) {
        record.faults.push_back(pushed);
      }
      if (!supported) {
        record.t_end = world.time() - t0;
        result.steps.push_back(record);
        fault_log = nullptr;
        if (on_step) on_step(result.steps.back());
        return finish(ExecStatus::escalated, record.primitive.message, observed.scene);
      }
      observed = observe_at_rest(observed.scene);
      record.t_end = world.time() - t0;
      const sec::Scene& predicted = plan.scenes[k + 1];
      record.predicted_sem = sem_text(predicted);
      record.observed_sem = sem_text(observed.scene);
      if (observed.at_rest()) {
        record.differences = sec::compare_scenes(predicted, observed.scene);
      } else {
        record.differences.push_back("not at rest: '" + observed.unsupported.front() +
                                     "' rests on nothing");
      }
      deviated = !record.primitive.ok() || !record.differences.empty();
      result.steps.push_back(record);
      fault_log = &result.steps.back().faults;  // later looks belong to this step
      if (on_step) on_step(result.steps.back());
      // Whatever went wrong on the way, the task is done when the world is
      // in the scene the plan ends in (the target's postcondition included).
      if (deviated && observed.at_rest() &&
          sec::compare_scenes(plan.scenes.back(), observed.scene).empty()) {
        const Observation confirm = observe_at_rest(observed.scene);
        if (confirm.at_rest() && sec::compare_scenes(plan.scenes.back(), confirm.scene).empty()) {
          return finish(ExecStatus::achieved, "", confirm.scene);
        }
      }
    }
    if (!deviated) {
      // Success is claimed on two agreeing views only.
      const Observation confirm = observe_at_rest(observed.scene);
      if (confirm.at_rest() && sec::compare_scenes(plan.scenes.back(), confirm.scene).empty()) {
        return finish(ExecStatus::achieved, "", confirm.scene);
      }
      observed = confirm;
      if (!observed.at_rest()) {
        return finish(ExecStatus::escalated, "the scene does not come to rest at the end",
                      observed.scene);
      }
      if (result.replans >= options.max_replans) {
        return finish(ExecStatus::escalated,
                      "the final view does not confirm the target after " +
                          std::to_string(result.replans) + " re-plans",
                      observed.scene);
      }
      ++result.replans;
      continue;
    }
    if (!observed.at_rest()) {
      return finish(ExecStatus::escalated,
                    "the scene does not come to rest after '" + result.steps.back().action + "'",
                    observed.scene);
    }
    if (result.replans >= options.max_replans) {
      return finish(
          ExecStatus::escalated,
          "still deviating after " + std::to_string(result.replans) + " re-plans; last: " +
              (result.steps.back().primitive.ok() ? result.steps.back().differences.front()
                                                  : result.steps.back().primitive.message),
          observed.scene);
    }
    ++result.replans;
  }
}

std::string_view to_string(ExecStatus status) {
  return status == ExecStatus::achieved ? "achieved" : "escalated";
}

}  // namespace aploop::exec
