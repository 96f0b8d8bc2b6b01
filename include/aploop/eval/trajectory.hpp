#pragma once
// Timestamped poses T_world_body and the trajectory file formats: TUM
// (Sturm et al. 2012: "t x y z qx qy qz qw", seconds, space separated) and
// EuRoC ground truth (state_groundtruth_estimate0/data.csv: nanoseconds,
// p_RS_R, q_RS as w x y z, ...).

#include <Eigen/Geometry>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace aploop::eval {

struct Trajectory {
  std::vector<double> stamps;  ///< Seconds, strictly increasing.
  std::vector<Eigen::Isometry3d, Eigen::aligned_allocator<Eigen::Isometry3d>>
      poses;  ///< T_world_body
  [[nodiscard]] std::size_t size() const { return stamps.size(); }
  [[nodiscard]] bool empty() const { return stamps.empty(); }
  /// Length of the polyline through the positions [m].
  [[nodiscard]] double path_length() const;
};

/// Parses TUM text; '#' lines and blank lines are skipped, cells may be
/// separated by spaces, tabs or commas. Errors: "<source>:<line>: ...".
Trajectory parse_tum(std::string_view text, const std::string& source);
/// Formats a TUM file (9 decimals for the stamp, enough for nanoseconds).
std::string format_tum(const Trajectory& trajectory);

/// Parses EuRoC ground-truth CSV (the first 8 columns are used).
Trajectory parse_euroc(std::string_view text, const std::string& source);

/// Reads a trajectory: an EuRoC dataset folder (mav0/state_groundtruth_
/// estimate0/data.csv inside), a *.csv EuRoC file, or anything else as TUM.
Trajectory read_trajectory(const std::filesystem::path& path);

}  // namespace aploop::eval
