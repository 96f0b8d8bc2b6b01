#include "aploop/exec/physics_world.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <map>
#include <mutex>

#include "aploop/core/error.hpp"
#include "aploop/core/log.hpp"
#include "aploop/core/validate.hpp"
#include "mjcf.hpp"

namespace aploop::exec {
namespace {

// MuJoCo reports fatal errors through a C callback whose default ends the
// process; ours throws instead, so a library user gets an exception.
[[noreturn]] void throw_mujoco_error(const char* message) {
  throw InternalError(std::string("MuJoCo: ") + message);
}

// MuJoCo's default warning handler appends to MUJOCO_LOG.TXT in the current
// folder, a file the user never named; its warnings (a full contact buffer:
// contacts dropped) go to our log instead, once per kind and model as MuJoCo
// raises them.
void log_mujoco_warning(const char* message) {
  APLOOP_LOG(warn, std::string("MuJoCo: ") + message);
}

void install_error_handler() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = throw_mujoco_error;
    mju_user_warning = log_mujoco_warning;
  });
}

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};

mjModel* load_model(const std::string& xml) {
  // From memory through MuJoCo's virtual file system: nothing is written.
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* kName = "aploop_world.xml";
  APLOOP_CHECK(mj_makeEmptyFileVFS(vfs.get(), kName, static_cast<int>(xml.size())) == 0);
  const int index = mj_findFileVFS(vfs.get(), kName);
  APLOOP_CHECK(index >= 0);
  std::memcpy(vfs->filedata[index], xml.data(), xml.size());
  std::array<char, 1000> error{};
  mjModel* model = mj_loadXML(kName, vfs.get(), error.data(), static_cast<int>(error.size()));
  mj_deleteVFS(vfs.get());
  // The model text is ours: a load failure is a bug here, unless a body's
  // size or pose was out of MuJoCo's range, which validate_bodies() refuses.
  if (model == nullptr) throw InternalError(std::string("MuJoCo model: ") + error.data());
  return model;
}

}  // namespace

std::string PhysicsOptions::validate(std::string_view owner) const {
  Validator v(owner);
  v.positive("timestep", timestep);
  v.check(timestep <= 0.01, "timestep", timestep, "<= 0.01 s (contacts go unstable)");
  v.positive("joint_kp", joint_kp);
  v.non_negative("joint_damping", joint_damping);
  v.positive("finger_force", finger_force);
  v.in_range("finger_range", finger_range, 0.005, 0.15);
  v.positive("finger_friction", finger_friction);
  v.in_range("contact_margin", contact_margin, 0.0, 0.05);
  v.fail_if(!T_world_base.matrix().allFinite(), "T_world_base is not finite");
  return v.message();
}

struct PhysicsWorld::Impl {
  std::vector<PhysicsBody> bodies;
  PhysicsOptions options;
  ArmKinematics arm = ArmKinematics::lwr4(kHandToolLength);
  std::string xml;
  std::unique_ptr<mjModel, ModelDeleter> model;
  std::unique_ptr<mjData, DataDeleter> data;
  std::vector<int> arm_qpos;  // qpos address per arm joint
  std::vector<int> arm_dof;   // dof address per arm joint
  std::array<int, 2> finger_qpos{};
  std::array<int, 2> finger_dof{};
  int first_arm_actuator = 0;
  int hand_body = -1;
  std::map<std::string, int, std::less<>> body_ids;
  std::vector<std::string> logical_name;  // per MuJoCo body: object, "hand", "arm" or ""
  struct Weld {
    std::string body, piece;
    int eq = -1;
    bool active = true;
  };
  std::vector<Weld> welds;  // bodies to be cut
  // set_frame_callback(): a film of the run.
  std::function<void(const PhysicsWorld&)> on_frame;
  double frame_period = 0.0, next_frame = 0.0;

  int id(int type, const std::string& name) const {
    const int i = mj_name2id(model.get(), type, name.c_str());
    APLOOP_CHECK(i >= 0, "MuJoCo model lacks " + name);
    return i;
  }
};

PhysicsWorld::PhysicsWorld(std::vector<PhysicsBody> bodies, const PhysicsOptions& options)
    : impl_(std::make_unique<Impl>()) {
  require_valid(options.validate());
  require_valid(validate_bodies(bodies));
  install_error_handler();
  Impl& w = *impl_;
  w.bodies = std::move(bodies);
  w.options = options;
  w.xml = detail::build_mjcf(w.bodies, w.arm, options);
  w.model.reset(load_model(w.xml));
  w.data.reset(mj_makeData(w.model.get()));
  for (int i = 1; i <= w.arm.dof(); ++i) {
    const int j = w.id(mjOBJ_JOINT, detail::kArmJointPrefix + std::to_string(i));
    w.arm_qpos.push_back(w.model->jnt_qposadr[j]);
    w.arm_dof.push_back(w.model->jnt_dofadr[j]);
  }
  const std::array<const char*, 2> fingers = {detail::kFingerLeft, detail::kFingerRight};
  for (std::size_t f = 0; f < 2; ++f) {
    const int j = w.id(mjOBJ_JOINT, fingers[f]);
    w.finger_qpos[f] = w.model->jnt_qposadr[j];
    w.finger_dof[f] = w.model->jnt_dofadr[j];
  }
  w.first_arm_actuator = w.id(mjOBJ_ACTUATOR, detail::kArmJointPrefix + std::string("1"));
  w.hand_body = w.id(mjOBJ_BODY, detail::kHandBody);
  w.logical_name.assign(static_cast<std::size_t>(w.model->nbody), "");
  for (const auto& body : w.bodies) {
    const int b = w.id(mjOBJ_BODY, body.name);
    w.body_ids[body.name] = b;
    // A particle's contacts are its content's; a half still welded on is
    // part of the body it will be cut from.
    w.logical_name[static_cast<std::size_t>(b)] = body.content.empty() ? body.name : body.content;
    if (body.split) {
      const int piece = w.id(mjOBJ_BODY, body.split->piece);
      w.body_ids[body.split->piece] = piece;
      w.logical_name[static_cast<std::size_t>(piece)] = body.name;
      w.welds.push_back({body.name, body.split->piece, w.id(mjOBJ_EQUALITY, "cut:" + body.name)});
    }
  }
  for (const char* part : {detail::kHandBody, detail::kFingerLeft, detail::kFingerRight}) {
    w.logical_name[static_cast<std::size_t>(w.id(mjOBJ_BODY, part))] = "hand";
  }
  w.logical_name[static_cast<std::size_t>(w.id(mjOBJ_BODY, "flange"))] = "arm";
  w.logical_name[static_cast<std::size_t>(w.id(mjOBJ_BODY, detail::kArmBaseBody))] = "arm";
  for (int i = 1; i <= w.arm.dof(); ++i) {
    w.logical_name[static_cast<std::size_t>(
        w.id(mjOBJ_BODY, detail::kLinkPrefix + std::to_string(i)))] = "arm";
  }
  // Start with the gripper open and the servos holding the initial pose.
  set_gripper(options.finger_range);
  reset_arm(Eigen::VectorXd::Zero(w.arm.dof()));
}

PhysicsWorld::~PhysicsWorld() = default;

void PhysicsWorld::step(double seconds) {
  Impl& w = *impl_;
  require(seconds >= 0.0, "physics step: negative duration");
  const auto steps = static_cast<long>(std::lround(seconds / w.options.timestep));
  for (long s = 0; s < steps; ++s) {
    mj_step1(w.model.get(), w.data.get());
    // Exact gravity and Coriolis compensation of the robot's joints.
    for (int dof : w.arm_dof) w.data->qfrc_applied[dof] = w.data->qfrc_bias[dof];
    for (int dof : w.finger_dof) w.data->qfrc_applied[dof] = w.data->qfrc_bias[dof];
    mj_step2(w.model.get(), w.data.get());
    if (w.on_frame && w.data->time >= w.next_frame - 1e-9) {
      while (w.next_frame <= w.data->time + 1e-9) w.next_frame += w.frame_period;
      w.on_frame(*this);
    }
  }
  // MuJoCo resets a diverging simulation and counts it as a warning; a run
  // that went unstable must not be read as a result.
  if (w.data->warning[mjWARN_BADQACC].number > 0 || w.data->warning[mjWARN_BADQPOS].number > 0 ||
      w.data->warning[mjWARN_BADQVEL].number > 0) {
    throw Error("physics: the simulation diverged (bad numbers) at t = " +
                std::to_string(w.data->time) + " s");
  }
  // A full contact or constraint buffer drops contacts: objects then fall
  // through each other, and nothing after that is physics.
  if (w.data->warning[mjWARN_CONTACTFULL].number > 0 ||
      w.data->warning[mjWARN_CNSTRFULL].number > 0) {
    throw InternalError(
        "physics: MuJoCo's " +
        std::string(w.data->warning[mjWARN_CONTACTFULL].number > 0 ? "contact" : "constraint") +
        " buffer is full at t = " + std::to_string(w.data->time) + " s (ncon " +
        std::to_string(w.data->ncon) + ", nefc " + std::to_string(w.data->nefc) + ")");
  }
}

double PhysicsWorld::time() const { return impl_->data->time; }

void PhysicsWorld::set_arm_target(const Eigen::VectorXd& q) {
  Impl& w = *impl_;
  require(q.size() == w.arm.dof(), "arm target: wrong number of joints");
  require(q.allFinite(), "arm target: not finite");
  const Eigen::VectorXd clamped = w.arm.clamp(q);
  for (int i = 0; i < w.arm.dof(); ++i) w.data->ctrl[w.first_arm_actuator + i] = clamped[i];
}

Eigen::VectorXd PhysicsWorld::arm_q() const {
  const Impl& w = *impl_;
  Eigen::VectorXd q(w.arm.dof());
  for (int i = 0; i < w.arm.dof(); ++i)
    q[i] = w.data->qpos[w.arm_qpos[static_cast<std::size_t>(i)]];
  return q;
}

void PhysicsWorld::reset_arm(const Eigen::VectorXd& q) {
  Impl& w = *impl_;
  require(q.size() == w.arm.dof(), "arm reset: wrong number of joints");
  const Eigen::VectorXd clamped = w.arm.clamp(q);
  for (int i = 0; i < w.arm.dof(); ++i) {
    w.data->qpos[w.arm_qpos[static_cast<std::size_t>(i)]] = clamped[i];
    w.data->qvel[w.arm_dof[static_cast<std::size_t>(i)]] = 0.0;
  }
  set_arm_target(clamped);
  mj_forward(w.model.get(), w.data.get());
}

void PhysicsWorld::set_gripper(double opening) {
  Impl& w = *impl_;
  require(std::isfinite(opening), "gripper: opening not finite");
  const double o = std::clamp(opening, 0.0, w.options.finger_range);
  const int first_finger = w.first_arm_actuator + w.arm.dof();
  w.data->ctrl[first_finger] = o;
  w.data->ctrl[first_finger + 1] = o;
}

double PhysicsWorld::gripper_opening() const {
  const Impl& w = *impl_;
  return 0.5 * (w.data->qpos[w.finger_qpos[0]] + w.data->qpos[w.finger_qpos[1]]);
}

namespace {
Eigen::Isometry3d body_pose(const mjData* d, int body) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() =
      Eigen::Vector3d(d->xpos[3 * body], d->xpos[3 * body + 1], d->xpos[3 * body + 2]);
  const Eigen::Quaterniond q(d->xquat[4 * body], d->xquat[4 * body + 1], d->xquat[4 * body + 2],
                             d->xquat[4 * body + 3]);
  T.linear() = q.normalized().toRotationMatrix();
  return T;
}
}  // namespace

void PhysicsWorld::set_velocity(std::string_view body, const Eigen::Vector3d& v_world) {
  const auto it = impl_->body_ids.find(body);
  require(it != impl_->body_ids.end(),
          [&] { return "physics: unknown body " + std::string(body); });
  const int joint = impl_->model->body_jntadr[it->second];
  require(joint >= 0 && impl_->model->jnt_type[joint] == mjJNT_FREE,
          [&] { return "physics: body " + std::string(body) + " is fixed"; });
  require(v_world.allFinite(), "physics: velocity not finite");
  // A free joint's first three velocities are the linear velocity, world frame.
  mjtNum* qvel = impl_->data->qvel + impl_->model->jnt_dofadr[joint];
  for (int k = 0; k < 3; ++k) qvel[k] = v_world[k];
}

std::pair<std::string, double> PhysicsWorld::fastest_body() const {
  std::pair<std::string, double> fastest{"", 0.0};
  for (const auto& [name, id] : impl_->body_ids) {
    const int joint = impl_->model->body_jntadr[id];
    if (joint < 0 || impl_->model->jnt_type[joint] != mjJNT_FREE) continue;
    const mjtNum* v = impl_->data->qvel + impl_->model->jnt_dofadr[joint];
    const double speed = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (speed > fastest.second) fastest = {name, speed};
  }
  return fastest;
}

Eigen::Isometry3d PhysicsWorld::hand_pose() const {
  Eigen::Isometry3d T = body_pose(impl_->data.get(), impl_->hand_body);
  T.translate(Eigen::Vector3d(0.0, 0.0, kHandToolLength));
  return T;
}

Eigen::Isometry3d PhysicsWorld::pose(std::string_view body) const {
  const auto it = impl_->body_ids.find(body);
  require(it != impl_->body_ids.end(),
          [&] { return "physics: unknown body " + std::string(body); });
  return body_pose(impl_->data.get(), it->second);
}

std::vector<ContactPair> PhysicsWorld::contacts() const {
  const Impl& w = *impl_;
  std::map<std::pair<std::string, std::string>, ContactPair> nearest;
  for (int i = 0; i < w.data->ncon; ++i) {
    const mjContact& c = w.data->contact[i];
    if (c.dist > w.options.contact_margin) continue;
    const auto& a = w.logical_name[static_cast<std::size_t>(w.model->geom_bodyid[c.geom1])];
    const auto& b = w.logical_name[static_cast<std::size_t>(w.model->geom_bodyid[c.geom2])];
    if (a.empty() || b.empty() || a == b) continue;
    // MuJoCo's contact normal (frame row 0) points from geom1 to geom2.
    Eigen::Vector3d n(c.frame[0], c.frame[1], c.frame[2]);
    ContactPair pair = a < b ? ContactPair{a, b, c.dist, n} : ContactPair{b, a, c.dist, -n};
    auto [it, inserted] = nearest.emplace(std::make_pair(pair.a, pair.b), pair);
    if (!inserted && pair.distance < it->second.distance) it->second = pair;
  }
  std::vector<ContactPair> out;
  for (auto& [key, pair] : nearest) out.push_back(std::move(pair));
  return out;
}

void PhysicsWorld::set_frame_callback(double period,
                                      std::function<void(const PhysicsWorld&)> on_frame) {
  require(!on_frame || (std::isfinite(period) && period > 0.0),
          "physics: the frame period must be positive");
  impl_->on_frame = std::move(on_frame);
  impl_->frame_period = period;
  impl_->next_frame = impl_->data->time + period;
}

bool PhysicsWorld::separate(std::string_view body) {
  Impl& w = *impl_;
  for (auto& weld : w.welds) {
    if (weld.body != body) continue;
    if (!weld.active) return false;
    weld.active = false;
    w.model->eq_active[weld.eq] = 0;
    w.logical_name[static_cast<std::size_t>(w.body_ids.at(weld.piece))] = weld.piece;
    // From now on the world has two bodies: this one with its half, and the
    // piece with the other, where the simulator has it.
    for (std::size_t i = 0; i < w.bodies.size(); ++i) {
      if (w.bodies[i].name != body || !w.bodies[i].split) continue;
      PhysicsBody piece = w.bodies[i];
      const CutSplit split = *piece.split;
      w.bodies[i].shapes = split.kept;
      w.bodies[i].mass *= 0.5;
      w.bodies[i].split.reset();
      piece.name = split.piece;
      piece.shapes = split.piece_shapes;
      piece.mass *= 0.5;
      piece.split.reset();
      piece.piece_of = std::string(body);
      piece.T_world_body = this->pose(split.piece);
      w.bodies.push_back(std::move(piece));
      break;
    }
    return true;
  }
  throw Error("physics: '" + std::string(body) + "' cannot be cut (it was not built in halves)");
}

bool PhysicsWorld::separated(std::string_view body) const {
  for (const auto& weld : impl_->welds) {
    if (weld.body == body) return !weld.active;
  }
  return false;
}

const ArmKinematics& PhysicsWorld::arm() const { return impl_->arm; }
const PhysicsOptions& PhysicsWorld::options() const { return impl_->options; }
const std::vector<PhysicsBody>& PhysicsWorld::bodies() const { return impl_->bodies; }

const PhysicsBody* PhysicsWorld::find_body(std::string_view name) const {
  for (const PhysicsBody& b : impl_->bodies)
    if (b.name == name) return &b;
  return nullptr;
}
const std::string& PhysicsWorld::mjcf() const { return impl_->xml; }

}  // namespace aploop::exec
