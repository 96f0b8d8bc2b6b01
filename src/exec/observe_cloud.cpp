#include "aploop/exec/observe_cloud.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <opencv2/core.hpp>
#include <span>

#include "aploop/core/error.hpp"
#include "aploop/core/stopwatch.hpp"
#include "aploop/core/validate.hpp"
#include "aploop/exec/snapshot.hpp"
#include "aploop/geometry/cloud.hpp"
#include "aploop/geometry/labels.hpp"
#include "aploop/geometry/observation.hpp"
#include "aploop/geometry/sem_extraction.hpp"

namespace aploop::exec {
namespace {

// exec's Shape back to sim's Primitive: the reverse of world_builder's
// to_shape() (MuJoCo half sizes to the world file's full extents).
sim::Primitive primitive_of_shape(const Shape& s) {
  sim::Primitive p;
  p.T_parent_part = s.T_body_shape;
  switch (s.kind) {
    case ShapeKind::box:
      p.type = sim::PrimitiveType::kBox;
      p.size = 2.0 * s.size;
      break;
    case ShapeKind::cylinder:
      p.type = sim::PrimitiveType::kCylinder;
      p.radius = s.size.x();
      p.length = 2.0 * s.size.y();
      break;
    case ShapeKind::sphere:
      p.type = sim::PrimitiveType::kSphere;
      p.radius = s.size.x();
      break;
    case ShapeKind::capsule:
      p.type = sim::PrimitiveType::kCapsule;
      p.radius = s.size.x();
      p.length = 2.0 * s.size.y();
      break;
  }
  return p;
}

// The first kind of a reference object that is not the global support's.
std::string kind_in(const sec::Scene& reference, const std::string& name) {
  const auto i = reference.find(name);
  if (!i) return {};
  for (const auto& k : reference.object(*i).kinds)
    if (k != sec::kGlobalSupportKind) return k;
  return {};
}

// The table body's top face and horizontal extent (a fixed body of boxes).
struct TableBox {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  ///< of the top face
  Eigen::Vector2d size = Eigen::Vector2d::Zero();    ///< full x, y extent
};

TableBox table_box(const PhysicsBody& table) {
  require(table.fixed && !table.shapes.empty(),
          [&] { return "cloud: the table '" + table.name + "' must be a fixed body"; });
  Eigen::AlignedBox3d box;
  for (const auto& s : table.shapes) {
    require(s.kind == ShapeKind::box,
            [&] { return "cloud: the table '" + table.name + "' must be made of boxes"; });
    const Eigen::Isometry3d T = table.T_world_body * s.T_body_shape;
    const Eigen::Vector3d half = T.linear().cwiseAbs() * s.size;
    box.extend(T.translation() - half);
    box.extend(T.translation() + half);
  }
  TableBox t;
  t.centre = Eigen::Vector3d(box.center().x(), box.center().y(), box.max().z());
  t.size = (box.max() - box.min()).head<2>();
  return t;
}

std::string table_name_of(const sec::Scene& reference) {
  for (std::size_t i = 0; i < reference.size(); ++i)
    if (reference.is_global_support(i)) return reference.name(i);
  throw Error("cloud: the reference scene has no global support (table)");
}

}  // namespace

std::string CloudObserveOptions::validate(std::string_view owner) const {
  Validator v(owner);
  v.nested(render.validate(v.child("render")));
  v.nested(view.validate(v.child("view")));
  v.in_range("voxel_size", voxel_size, 0.001f, 0.1f);
  v.in_range("min_object_points", min_object_points, std::size_t{1}, std::size_t{100000});
  v.positive("fallen_depth", fallen_depth);
  v.fail_if(!std::isfinite(sem_noise_scale), "sem_noise_scale must be finite");
  return v.message();
}

sim::Shape tabletop_shape(const std::vector<Shape>& shapes) {
  sim::Shape out;
  out.type = sim::ShapeType::kCompound;
  for (const auto& s : shapes) out.parts.push_back(primitive_of_shape(s));
  return out;
}

TabletopState tabletop_state(const PhysicsWorld& world, const sec::Scene& reference, bool robot) {
  const std::string table = table_name_of(reference);
  const PhysicsBody* table_body = world.find_body(table);
  require(table_body != nullptr,
          [&] { return "cloud: the table '" + table + "' is not a body of the world"; });
  const TableBox t = table_box(*table_body);
  TabletopState st;
  st.T_tabletop_world = Eigen::Translation3d(-t.centre);
  st.world.name = "physics";
  st.world.table.name = table;
  st.world.table.kind = "table";
  st.world.table.size = Eigen::Vector3d(t.size.x(), t.size.y(), 0.03);
  st.label_names = {"", table};
  st.masked = {false, false};

  // Which container each content started in: its particles still inside it
  // are drawn as that container's (an opaque bottle hides its sauce).
  std::map<std::string, const PhysicsBody*, std::less<>> container_of;
  struct Drop {
    std::size_t label;  // render label of the particle
    Eigen::Vector3d p;
    double r;
  };
  std::map<std::string, std::vector<Drop>> loose;  // particles out of their container
  for (std::size_t i = 0; i < reference.size(); ++i) {
    const auto c = reference.container_of(i);
    if (!c) continue;
    container_of[reference.name(i)] = world.find_body(reference.name(*c));
  }
  for (const auto& b : world.bodies()) {
    if (b.name == table || b.shapes.empty()) continue;
    sim::TabletopObject o;
    o.name = b.name;
    o.kind = kind_in(reference, b.piece_of.empty() ? b.name : b.piece_of);
    if (const std::string k = kind_in(reference, b.name); !k.empty()) o.kind = k;
    o.shape = tabletop_shape(b.shapes);
    const Eigen::Isometry3d T_world_body = b.fixed ? b.T_world_body : world.pose(b.name);
    o.T_world_object = st.T_tabletop_world * T_world_body;
    std::string seen_as = b.name;
    if (!b.content.empty()) {
      seen_as = b.content;
      const auto it = container_of.find(b.content);
      if (it != container_of.end() && it->second != nullptr) {
        const PhysicsBody& c = *it->second;
        const Eigen::Isometry3d T_c = c.fixed ? c.T_world_body : world.pose(c.name);
        if (c.cavity.contains(T_c.inverse() * T_world_body.translation())) seen_as = c.name;
      }
      if (seen_as == b.content)
        loose[b.content].push_back(
            {st.label_names.size(), T_world_body.translation(), b.shapes.front().size.x()});
    }
    st.world.objects.push_back(std::move(o));
    st.label_names.push_back(seen_as);
    st.masked.push_back(false);
  }
  // A content out of its container is the largest connected blob of its
  // particles (touching within half a radius); drops apart from it are
  // drawn but recognised as nothing, as a segmentation would leave a few
  // stray blobs unnamed (the contacts mode ignores holders of less than
  // content_touch of the particles for the same reason).
  for (const auto& [content, drops] : loose) {
    const std::size_t n = drops.size();
    std::vector<std::size_t> root(n);
    for (std::size_t k = 0; k < n; ++k) root[k] = k;
    const auto root_of = [&](std::size_t k) {
      while (root[k] != k) k = root[k] = root[root[k]];
      return k;
    };
    for (std::size_t a = 0; a < n; ++a)
      for (std::size_t b = a + 1; b < n; ++b)
        if ((drops[a].p - drops[b].p).norm() < 2.5 * std::max(drops[a].r, drops[b].r))
          root[root_of(a)] = root_of(b);
    std::vector<std::size_t> size(n, 0);
    for (std::size_t k = 0; k < n; ++k) ++size[root_of(k)];
    const std::size_t biggest =
        static_cast<std::size_t>(std::max_element(size.begin(), size.end()) - size.begin());
    for (std::size_t k = 0; k < n; ++k)
      if (root_of(k) != biggest) st.label_names[drops[k].label].clear();
  }
  if (robot) {
    sim::TabletopObject arm = robot_object(world);
    arm.T_world_object = st.T_tabletop_world;  // its parts are in the physics frame
    st.world.objects.push_back(std::move(arm));
    st.label_names.emplace_back();
    st.masked.push_back(true);  // the robot's self-filter
  }
  return st;
}

Eigen::Isometry3d cloud_camera(const PhysicsWorld& world, const sec::Scene& reference,
                               const CloudObserveOptions& options) {
  require_valid(options.validate());
  const TabletopState st = tabletop_state(world, reference, false);
  return st.T_tabletop_world.inverse() * sim::front_views(st.world, options.view, 0).front();
}

Observation observe_cloud(const PhysicsWorld& world, const sec::Scene& reference,
                          const Eigen::Isometry3d& T_world_camera,
                          const CloudObserveOptions& options, std::uint64_t seed,
                          CloudLookStats* stats, cv::Mat* view) {
  require_valid(options.validate());
  Stopwatch clock;
  const TabletopState st = tabletop_state(world, reference, options.draw_robot);
  const Eigen::Isometry3d T_tab_camera = st.T_tabletop_world * T_world_camera;
  const sim::RgbdFrame frame = sim::render_rgbd(st.world, T_tab_camera, options.render, seed);
  const double render_s = clock.elapsed_seconds();
  clock.restart();

  // Perceived labels: 1 the table, then one per name seen (the particles of
  // a content share one), in the order of the world's bodies.
  std::vector<std::string> names;  // perceived label k + 2
  std::vector<std::uint32_t> perceived(st.label_names.size(), 0);
  perceived[1] = 1;
  for (std::size_t l = 2; l < st.label_names.size(); ++l) {
    const std::string& n = st.label_names[l];
    if (n.empty()) continue;
    auto it = std::find(names.begin(), names.end(), n);
    if (it == names.end()) it = names.insert(names.end(), n);
    perceived[l] = static_cast<std::uint32_t>(it - names.begin()) + 2;
  }
  geometry::Cloud cloud;
  cloud.source = "cloud observation";
  cloud.width = frame.depth.cols;
  cloud.height = frame.depth.rows;
  cloud.T_cloud_sensor = T_tab_camera;
  std::vector<std::size_t> count(names.size() + 2, 0);
  for (std::size_t i = 0; i < frame.cloud.size(); ++i) {
    const sim::LabelledPoint& p = frame.cloud[i];
    if (std::isnan(p.x) || std::isnan(p.y) || std::isnan(p.z)) continue;  // no depth here
    const std::uint32_t label = p.label < perceived.size() ? perceived[p.label] : 0;
    if (p.label < st.masked.size() && st.masked[p.label]) continue;  // the robot, filtered out
    if (p.z < -options.fallen_depth) continue;                       // below the table: cropped
    cloud.points.emplace_back(p.x, p.y, p.z);
    cloud.rgb.push_back({p.r, p.g, p.b});
    cloud.labels.push_back(label);
    cloud.pixel.push_back(static_cast<std::uint32_t>(i));
    ++count[label];
  }
  if (view != nullptr) {
    // The loop's view: colour where the cloud has a point, dark elsewhere
    // (no depth, or the robot's pixels, removed by the self-filter).
    *view = frame.rgb * 0.25;
    for (const std::uint32_t i : cloud.pixel) {
      const int u = static_cast<int>(i % static_cast<std::uint32_t>(frame.rgb.cols));
      const int v = static_cast<int>(i / static_cast<std::uint32_t>(frame.rgb.cols));
      view->at<cv::Vec3b>(v, u) = frame.rgb.at<cv::Vec3b>(v, u);
    }
  }
  // Too few points to judge: not seen (geometry refuses to judge them).
  for (auto& l : cloud.labels)
    if (l >= 2 && count[l] < options.min_object_points) l = 0;

  geometry::LabelTable labels;
  labels.entries.push_back({1, st.world.table.name, "table"});
  for (std::size_t k = 0; k < names.size(); ++k) {
    if (count[k + 2] < options.min_object_points) continue;
    labels.entries.push_back(
        {static_cast<std::uint32_t>(k + 2), names[k], kind_in(reference, names[k])});
  }
  geometry::ObserveOptions go;
  go.voxel_size = options.voxel_size;
  go.min_object_points = options.min_object_points;
  const geometry::Observation obs =
      geometry::observe(std::span<const geometry::Cloud>(&cloud, 1), &labels, go, cloud.source);
  geometry::SemOptions so;
  so.noise_scale =
      options.sem_noise_scale >= 0.0 ? options.sem_noise_scale : options.render.noise.factor;
  const geometry::SemResult sem = geometry::extract_sem(obs, so);
  const sec::Scene& seen = sem.scene;
  const auto seen_present = [&](const std::string& name) {
    const auto k = seen.find(name);
    return k && seen.present(*k);
  };

  // The observed scene in observe_contacts()'s form: the reference's
  // objects, ids and kinds in its order, then the pieces cut off them.
  Observation out;
  sec::Scene& scene = out.scene;
  for (std::size_t i = 0; i < reference.size(); ++i) {
    const bool present = reference.is_global_support(i) || seen_present(reference.name(i));
    scene.add_object(reference.object(i), present);
  }
  add_pieces(world, scene, seen_present);
  // Contents not seen stay with their container while it is seen.
  for (std::size_t i = 0; i < reference.size(); ++i) {
    const int c = reference.content(i);
    if (c != sec::kNone && scene.present(i) && !scene.present(static_cast<std::size_t>(c)))
      scene.set_content(i, c);
  }
  for (std::size_t i = 0; i < scene.size(); ++i) {
    if (!scene.present(i)) continue;
    const auto si = seen.find(scene.name(i));
    if (!si) continue;  // the table under another name cannot happen: it is labelled by name
    for (std::size_t j = i + 1; j < scene.size(); ++j) {
      const auto sj = seen.find(scene.name(j));
      if (scene.present(j) && sj && seen.touching(*si, *sj)) scene.set_rel(i, j, sec::Rel::kT);
    }
    if (scene.is_global_support(i)) continue;
    // The seen support; one the reference does not know (a body that is in
    // no scene) gives way to the table, which is what the resting rule
    // assumes for a support it cannot name.
    const int s = seen.support(*si);
    auto sup = s == sec::kNone ? std::nullopt : scene.find(seen.name(static_cast<std::size_t>(s)));
    if (!sup || !scene.present(*sup)) sup = scene.find(st.world.table.name);
    scene.set_rel(i, *sup, sec::Rel::kT);
    scene.set_support(i, static_cast<int>(*sup));
  }
  scene.validate("cloud observation");
  if (stats != nullptr) {
    ++stats->looks;
    stats->render_seconds += render_s;
    stats->perceive_seconds += clock.elapsed_seconds();
  }
  return out;
}

CloudObserver::CloudObserver(CloudObserveOptions options, std::uint64_t seed)
    : options_(std::move(options)), seed_(seed) {
  require_valid(options_.validate());
}

Observation CloudObserver::observe(const PhysicsWorld& world, const sec::Scene& reference) {
  if (!camera_) camera_ = cloud_camera(world, reference, options_);
  // A new noise draw per look, the same for the same seed: a run repeats.
  const std::uint64_t seed = seed_ * 1'000'003ULL + static_cast<std::uint64_t>(stats_.looks);
  return observe_cloud(world, reference, *camera_, options_, seed, &stats_, &last_view_);
}

std::function<Observation(const PhysicsWorld&, const sec::Scene&)> cloud_observer(
    std::shared_ptr<CloudObserver> observer) {
  APLOOP_CHECK(observer != nullptr);
  return [observer = std::move(observer)](const PhysicsWorld& world, const sec::Scene& reference) {
    return observer->observe(world, reference);
  };
}

}  // namespace aploop::exec
