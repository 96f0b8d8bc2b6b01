#pragma once
// Access cones (spec sec.md, "3-D geometric reasoning"): the directions in
// which object A can be moved by up to `travel` without touching B, as a
// DirectionSet on the Fibonacci lattice (core/direction_set.hpp) -- the same
// representation as the exact ground truth, so they compare bit by bit.
//
// Two methods:
// - kThesis, exactly as the spec gives it (access_thesis.cpp): histogram of
//   the A-B voxel distances, A's voxels below its first maximum, their PCA
//   normals turned away from A's centroid, k-means (k = 8) of the normals, a
//   half-sphere of forbidden directions around every cluster centre.
// - kFreeSpace, ours (access_free_space.cpp): A's voxels are swept along
//   every lattice direction through the space B occupies or may occupy --
//   B's voxels, and the space hidden behind B in every organized view (the
//   sensor could not see it free); the table is its plane; a support contact
//   (SEM) is a horizontal face. Details and failure cases: docs/geometry.md.

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "aploop/core/direction_set.hpp"
#include "aploop/geometry/observation.hpp"
#include "aploop/geometry/sem_extraction.hpp"

namespace aploop::geometry {

enum class ConeMethod { kThesis, kFreeSpace };

/// -1 stands for the table in object arguments.
inline constexpr int kTable = -1;

struct ConeOptions {
  std::size_t directions = kDefaultDirectionCount;  ///< Lattice size N.
  double travel = 0.10;  ///< How far A must be able to move [m] (the ground truth's distance).
  int kmeans_k = 8;      ///< Thesis: clusters of normals ("k = 8 works for most scenes").
  int kmeans_iterations = 30;
  std::uint64_t seed = 1;        ///< k-means initialisation.
  double normal_radius = 0.015;  ///< Thesis: PCA neighbourhood of a normal [m].
  double histogram_bin = 0.005;  ///< Thesis: distance histogram bin [m].
  double hidden_depth = 0.10;    ///< Ours: how far behind B's surface B may extend [m].
  double table_margin = 0.01;    ///< Ours: the table counts up to this height [m] (noise band).
  /// Ours: positional resolution of the sweep in voxels; directions within
  /// asin(sweep_margin * voxel / travel) of a blocked one are blocked too.
  double sweep_margin = 1.0;
  /// Ours: support faces are horizontal up to this many sigmas of the table
  /// normal's uncertainty (Plane::normal_sigma).
  double normal_sigmas = 1.0;
  /// Ours: uncertainty of a side contact's normal [deg]; the half-space
  /// beyond the contact is widened by it.
  double contact_margin_deg = 15.0;
  /// Ours: A's own surface spans the cells hidden under what stands on it
  /// (the top of a box under a stack), like B's. On by default since
  /// measured on geo1-3 and random tables 101-120 (docs/benchmarks.md).
  bool span_own_top = true;
  /// Ours: A's hidden back (behind its visible voxels along the viewing
  /// rays, as deep as A is wide) is A's too, for pairs not in contact.
  bool own_back = true;

  [[nodiscard]] std::string validate(std::string_view owner = "cones") const;
};

struct ConeResult {
  DirectionSet free;                      ///< The access cone.
  std::vector<Eigen::Vector3d> blocking;  ///< At most 8 directions toward B (ESEC vectors).
  std::size_t samples = 0;                ///< Thesis: facing voxels; ours: swept voxels.
};

/// The access cone of `a` with respect to `b` (indices into obs.objects, or
/// kTable for b). Throws Error for a == b or an out-of-range index.
ConeResult access_cone(const Observation& obs, int a, int b, ConeMethod method,
                       const ConeOptions& options, const Supports& supports = {});
/// (supports: from extract_sem; empty when unknown.)

/// At most 8 unit vectors that summarise a forbidden set: its centre when it
/// is one cap-like region (a half-sphere has a mean of length 1/2), else the
/// k-means centres of its directions.
std::vector<Eigen::Vector3d> summarize_forbidden(const DirectionSet& forbidden, std::uint64_t seed);

}  // namespace aploop::geometry
