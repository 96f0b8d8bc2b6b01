#include "aploop/geometry/perception.hpp"

#include <algorithm>
#include <limits>

#include "aploop/core/error.hpp"
#include "aploop/core/stopwatch.hpp"
#include "aploop/core/validate.hpp"
#include "aploop/geometry/point_index.hpp"

namespace aploop::geometry {

std::string PerceiveOptions::validate(std::string_view owner) const {
  Validator v(owner);
  v.nested(observe.validate(v.child("observe")));
  v.nested(sem.validate(v.child("sem")));
  v.nested(cones.validate(v.child("cones")));
  v.non_negative("esec_radius", esec_radius);
  return v.message();
}

SceneInput read_scene_input(const std::filesystem::path& path, const CloudReadOptions& o) {
  SceneInput in;
  in.source = path.string();
  std::error_code ec;
  if (!std::filesystem::is_directory(path, ec)) {
    in.views.push_back(read_cloud(path, o));
    // One view of a rendered folder (DIR/views/NN.pcd): its labels.json.
    const auto labels = path.parent_path().parent_path() / "labels.json";
    if (path.parent_path().filename() == "views" && std::filesystem::exists(labels, ec))
      in.labels = read_labels(labels);
    return in;
  }
  const auto views = path / "views";
  require(std::filesystem::is_directory(views, ec),
          in.source + ": a folder without views/ (expected the output of aploop sim tabletop)");
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(views, ec))
    if (e.path().extension() == ".pcd") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  require(!files.empty(), in.source + ": no views/*.pcd");
  for (const auto& f : files) in.views.push_back(read_cloud(f, o));
  if (std::filesystem::exists(path / "labels.json", ec))
    in.labels = read_labels(path / "labels.json");
  return in;
}

double object_distance(const Observation& obs, int a, int b) {
  const auto& A = obs.objects[static_cast<std::size_t>(a)].voxels;
  if (b == kTable) {
    double h = std::numeric_limits<double>::max();
    for (const auto& p : A) h = std::min(h, obs.table.height(p));
    return h;
  }
  const auto& B = obs.objects[static_cast<std::size_t>(b)].voxels;
  float best = std::numeric_limits<float>::max();
  for (const auto& p : A)
    for (const auto& q : B) best = std::min(best, (p - q).squaredNorm());
  return std::sqrt(best);
}

bool within_distance(const Observation& obs, int a, int b, double radius) {
  const auto& A = obs.objects[static_cast<std::size_t>(a)].voxels;
  if (b == kTable) return object_distance(obs, a, b) <= radius;
  const auto& B = obs.objects[static_cast<std::size_t>(b)].voxels;
  Eigen::AlignedBox3f ba, bb;
  for (const auto& p : A) ba.extend(p);
  for (const auto& q : B) bb.extend(q);
  if (ba.exteriorDistance(bb) > radius) return false;
  const auto r2 = static_cast<float>(radius * radius);
  for (const auto& p : A)
    for (const auto& q : B)
      if ((p - q).squaredNorm() <= r2) return true;  // the first close pair decides
  return false;
}

Perception perceive(const SceneInput& input, const sec::Scene* prior, const PerceiveOptions& o) {
  require_valid(o.validate());
  Perception r;
  Stopwatch clock;
  ObserveOptions oo = o.observe;
  oo.noise_scale = o.sem.noise_scale;  // one sensor: the SEM's noise band and the views' gate
  r.observation = observe(input.views, input.labels ? &*input.labels : nullptr, oo, input.source);
  r.observe_ms = clock.elapsed_ms();
  clock.restart();
  r.sem = extract_sem(r.observation, o.sem, prior);
  r.sem_ms = clock.elapsed_ms();
  clock.restart();
  if (o.esec) {
    const auto& obs = r.observation;
    const int n = static_cast<int>(obs.objects.size());
    auto& scene = r.sem.scene;
    const auto idx = [&](int k) { return k == kTable ? r.sem.table_index : r.sem.scene_index[k]; };
    for (int a = 0; a < n; ++a)
      for (int b = kTable; b < n; ++b) {
        if (a == b || !within_distance(obs, a, b, o.esec_radius)) continue;
        const ConeResult c = access_cone(obs, a, b, o.method, o.cones, r.sem.supports);
        ++r.cones;
        if (c.blocking.empty()) continue;
        scene.set_vectors(idx(a), idx(b), c.blocking);
        // The table does not move; its vectors toward an object are the
        // object's toward the table reversed (A + t meets B iff B - t meets A).
        if (b == kTable) {
          std::vector<Eigen::Vector3d> back;
          for (const auto& v : c.blocking) back.push_back(-v);
          scene.set_vectors(idx(b), idx(a), back);
        }
      }
    scene.validate(input.source);
  }
  r.cones_ms = clock.elapsed_ms();
  return r;
}

}  // namespace aploop::geometry
