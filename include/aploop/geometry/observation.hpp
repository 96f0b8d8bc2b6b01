#pragma once
// From clouds to observed objects: one or more views of the same table (the
// ten views of a rendered scene, all in one frame) are fused; objects come
// from the label field or, for unlabelled clouds, from segmentation; the
// table plane is found by RANSAC and oriented toward the sensor. The result
// keeps the organized views (depth_view.hpp) for occlusion reasoning.

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "aploop/geometry/cloud.hpp"
#include "aploop/geometry/depth_view.hpp"
#include "aploop/geometry/labels.hpp"
#include "aploop/geometry/plane.hpp"
#include "aploop/geometry/segmentation.hpp"

namespace aploop::geometry {

struct ObservedObject {
  std::uint32_t label = 0;  ///< Label in the cloud (or segment id).
  std::string name, kind;
  std::vector<Eigen::Vector3f> points;  ///< All views' points, as measured.
  /// Voxel centroids (ObserveOptions::voxel_size) of the points averaged
  /// over the views that measured the same surface (ObserveOptions::
  /// average_views); of the measured points for a single view.
  std::vector<Eigen::Vector3f> voxels;
};

struct Observation {
  std::string source;             ///< File or folder, for messages.
  Plane table;                    ///< Normal toward the sensor: "up".
  std::uint32_t table_label = 0;  ///< 0 when the table is only the RANSAC plane.
  std::string table_name = "table";
  std::vector<ObservedObject> objects;        ///< Without the table.
  std::vector<Eigen::Vector3f> table_voxels;  ///< Voxel centroids of the table's points.
  std::vector<DepthView> views;               ///< Organized views (empty for unorganized clouds).
  Eigen::Vector3f viewpoint = Eigen::Vector3f::Zero();  ///< Mean sensor position.
  float voxel_size = 0.005f;
  std::vector<std::string> notes;  ///< What was assumed (e.g. ignored labels).

  [[nodiscard]] std::optional<std::size_t> find(std::string_view name) const;
};

struct ObserveOptions {
  /// Objects from the label field (true) or from segmentation (false).
  bool use_labels = true;
  SegmentMethod segment = SegmentMethod::kLccp;  ///< When !use_labels.
  float voxel_size = 0.005f;                     ///< [m] Common resolution of SEM and cones.
  /// A labelled object with fewer points (all views) cannot be judged: error.
  std::size_t min_object_points = 20;
  /// A table larger than this [m] means the cloud is not in metres.
  double max_table_extent = 20.0;
  PlaneFitOptions plane;
  SegmentationOptions segmentation;
  /// Several organized views: each object point is averaged with the
  /// surface the other views measured on the same line of sight (same
  /// label, depths within average_sigmas * sqrt(2) * noise_scale *
  /// sigma_z(z) + 1 mm), before voxelisation. Pooling the views' points
  /// instead would make every surface as thick as the noise tails of ten
  /// views, and two surfaces in contact would interleave (docs/geometry.md,
  /// "Fusing views").
  bool average_views = true;
  double average_sigmas = 3.0;
  /// With average_views: a point no other view confirms is dropped when
  /// another view sees the table or background in front of it beyond the
  /// gate (a lone noise tail under the table plane).
  bool drop_unconfirmed = true;
  /// Multiplier of the sensor's axial noise sigma_z (sensor_noise.hpp); 0:
  /// noiseless input. perceive() sets it from SemOptions::noise_scale.
  double noise_scale = 1.0;

  [[nodiscard]] std::string validate(std::string_view owner = "observe") const;
};

/// `names` gives names and kinds of labels (labels.json); without it label
/// L is "object<L>" and the table is found by RANSAC alone. Errors name
/// `source` and the label or object.
Observation observe(std::span<const Cloud> views, const LabelTable* names,
                    const ObserveOptions& options, const std::string& source);

}  // namespace aploop::geometry
