#pragma once
// SEM extraction (spec sec.md, "SEM"): which observed objects touch, which
// one supports which, as an aploop.scene/1 Scene that `aploop plan` reads.
//
// Touching. Two objects touch when their voxel centroids come closer than
//   tau(z) = sqrt(3) voxel_size + noise_sigmas * sqrt(2) * noise_scale * sigma_z(z),
// sigma_z from sensor_noise.hpp (Nguyen et al. 2012) at the depth z of the
// closest pair: the points of two surfaces in contact fall into one voxel,
// whose two centroids are at most a voxel diagonal apart, and each is
// measured with axial noise sigma_z (the difference of two has sqrt(2)
// sigma_z) - unless the organized views see through the gap between them
// (`open_gaps`): noise brings objects 10 mm apart within tau through their
// ragged silhouettes, but the sensor sees the table between them. The table
// is the plane: an object touches it when a voxel lies within tau of it and
// it does not rest on an object whose top under it is what is within tau.
// Support. The support of A is the highest surface right under A's
// footprint ("up" = the table normal): the table, or an object that reaches
// lower than A (by tau, or by a voxel where it lies under A column by
// column: a plate's base thinner than tau), whose voxels under A lie at
// most tau above A's lowest voxel.
// A contact along a side (a cup next to a box, a cube against the wall of
// an L-block) is not under the footprint, so it is touching, not support.
// The support is touching even when the gap is not closed by visible points
// (up to `rest_gap`): the bottom of a sphere or of a cup standing on a plate
// is hidden from a front-facing sensor, and objects do not float.
// Prior scene: objects the prior has but the cloud does not show are added
// absent (A), with their contents; objects found in both keep the prior's
// id, kinds and properties.

#include <optional>
#include <string>
#include <vector>

#include "aploop/geometry/observation.hpp"
#include "aploop/sec/scene.hpp"

namespace aploop::geometry {

struct SemOptions {
  double noise_scale = 1.0;   ///< Multiplier of sigma_z (0: noiseless input).
  double noise_sigmas = 3.0;  ///< Width of the noise band in sigmas.
  double rest_gap = 0.03;     ///< Largest hidden gap [m] closed by the resting rule.
  /// Contact counts as "at A's bottom" when it lies within this fraction of
  /// A's height above A's lowest voxel (plus tau).
  double bottom_fraction = 0.3;
  /// Two objects within tau are not touching when the organized views see
  /// through the gap between them (every close voxel pair's midpoint free
  /// or on a third body in some view; sem_extraction.cpp, gap_seen_open).
  bool open_gaps = true;

  [[nodiscard]] std::string validate(std::string_view owner = "sem") const;
};

struct Contact {
  int a = 0, b = 0;      ///< Object indices in the Observation; -1 = the table.
  double distance = 0;   ///< Closest voxel distance [m] (height for the table).
  double threshold = 0;  ///< tau(z) used [m].
  bool resting = false;  ///< Added by the resting rule (gap hidden).
};

/// Who rests on what, per observed object: its support (an object index,
/// -1 = the table) and the height above the table of the support's top
/// right under it [m] (0 for the table).
struct Supports {
  std::vector<int> of;
  std::vector<double> rest_height;
  /// Touching object pairs (a < b, object indices; the table not included).
  std::vector<std::pair<int, int>> touching;
  [[nodiscard]] bool touch(int a, int b) const;
};

struct SemResult {
  sec::Scene scene;  ///< Table first (index 0) unless the prior orders otherwise.
  std::vector<Contact> contacts;
  Supports supports;
  std::vector<std::size_t> scene_index;  ///< Per observed object: index in scene.
  std::size_t table_index = 0;           ///< Index of the table in scene.
  std::vector<std::string> notes;
};

/// tau(z) of the header comment.
double touching_threshold(double depth, float voxel_size, const SemOptions& options);

/// Throws Error naming the prior for objects that contradict it (a prior's
/// table that is not a global support, ...).
SemResult extract_sem(const Observation& obs, const SemOptions& options,
                      const sec::Scene* prior = nullptr);

}  // namespace aploop::geometry
