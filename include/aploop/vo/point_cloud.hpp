#pragma once
// The triangulated features of a VO run as a point cloud (points.ply).
//
// Format choice: binary_little_endian by default. Positions are stored as
// `double`, so they read back bit-exact and a 100k-point cloud stays ~4 MB;
// MeshLab, CloudCompare and Open3D read double vertices. ASCII is available
// for inspection and diffing; it writes the shortest text that reads back as
// the same number, so it round-trips exactly as well.
//
// Vertex properties, in order: double x y z (world frame, metres); uchar red
// green blue (only when the cloud has colour; a grey cloud stores three equal
// channels, for viewers, and says so in a "comment aploop colour grey" line);
// float depth_sigma (1-sigma depth uncertainty along the ray, metres); int
// track_id; uint observations (frames that saw the feature).
// Files are written atomically (core/atomic_file.hpp): a failed write leaves
// no file. read_ply understands what write_ply writes plus other scalar
// vertex properties (ignored), so tests and tools can check outputs.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace aploop::vo {

enum class PointColour { none, grey, rgb };

struct CloudPoint {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< World frame [m].
  std::array<std::uint8_t, 3> rgb{0, 0, 0};  ///< Used when the cloud has colour; grey: r = g = b.
  float depth_sigma = 0;                     ///< [m], >= 0.
  std::int32_t track_id = -1;                ///< Feature track, -1 if none.
  std::uint32_t observations = 0;            ///< Frames that observed the point.
};

struct PointCloud {
  PointColour colour = PointColour::none;
  std::vector<CloudPoint> points;
};

enum class PlyFormat { binary_little_endian, ascii };

/// The PLY file as bytes. Throws Error naming the point for non-finite
/// positions or a negative / non-finite depth_sigma.
std::string format_ply(const PointCloud& cloud, PlyFormat format = PlyFormat::binary_little_endian);

/// Writes `cloud` to `path` atomically (validates first, so bad points write nothing).
void write_ply(const std::filesystem::path& path, const PointCloud& cloud,
               PlyFormat format = PlyFormat::binary_little_endian);

/// Parses a PLY file (ascii or binary_little_endian; the vertex element must
/// come first and have scalar properties x, y, z). Errors name `source` and,
/// for ASCII, the line.
PointCloud parse_ply(std::string_view bytes, const std::string& source);
PointCloud read_ply(const std::filesystem::path& path);

}  // namespace aploop::vo
