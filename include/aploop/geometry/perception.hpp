#pragma once
// The whole perception step of `aploop perceive`: clouds (a file, or the
// output folder of `aploop sim tabletop`) -> observed objects -> SEM with
// supports -> ESEC vectors from access cones, as one aploop.scene/1 Scene.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "aploop/geometry/access_cone.hpp"
#include "aploop/geometry/cloud_io.hpp"
#include "aploop/geometry/observation.hpp"
#include "aploop/geometry/sem_extraction.hpp"
#include "aploop/sec/scene.hpp"

namespace aploop::geometry {

/// What `aploop perceive` reads: one cloud file, or a folder with
/// views/NN.pcd (every view, in name order) and an optional labels.json
/// (a single DIR/views/NN.pcd also finds DIR/labels.json).
struct SceneInput {
  std::string source;
  std::vector<Cloud> views;
  std::optional<LabelTable> labels;
};

/// Throws Error naming the path (no clouds in the folder, a bad view, ...).
SceneInput read_scene_input(const std::filesystem::path& path, const CloudReadOptions& options);

struct PerceiveOptions {
  ObserveOptions observe;  ///< (its noise_scale is replaced by sem.noise_scale)
  SemOptions sem;
  ConeOptions cones;
  ConeMethod method = ConeMethod::kFreeSpace;  ///< For the ESEC vectors.
  /// ESEC vectors for the pairs whose voxels come closer than this [m]
  /// (the space the hand needs; spec "within a hardware-dependent radius").
  double esec_radius = 0.10;
  bool esec = true;  ///< Compute ESEC vectors at all.

  [[nodiscard]] std::string validate(std::string_view owner = "perceive") const;
};

struct Perception {
  Observation observation;
  SemResult sem;  ///< sem.scene holds the ESEC vectors.
  std::size_t cones = 0;
  double sem_ms = 0, cones_ms = 0, observe_ms = 0;
};

Perception perceive(const SceneInput& input, const sec::Scene* prior,
                    const PerceiveOptions& options);

/// Closest distance between two objects' voxels [m] (kTable: height above the
/// table of b's lowest voxel).
double object_distance(const Observation& obs, int a, int b);
/// Do two objects (or an object and the table) come within `radius` [m]?
bool within_distance(const Observation& obs, int a, int b, double radius);

}  // namespace aploop::geometry
