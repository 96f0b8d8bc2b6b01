// points.ply: exact round trips in both encodings, colour modes, the empty
// cloud, and that a failed write leaves nothing behind.
#include "aploop/vo/point_cloud.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <fstream>
#include <limits>
#include <random>

#include "aploop/core/error.hpp"
#include "aploop/core/file_io.hpp"
#include "aploop/core/testing/temp_dir.hpp"

namespace aploop::vo {
namespace {
namespace fs = std::filesystem;

PointCloud sample_cloud(PointColour colour, std::size_t n = 200) {
  std::mt19937 rng(7);
  std::normal_distribution<double> pos(0.0, 3.0);
  std::uniform_int_distribution<int> byte(0, 255);
  PointCloud c;
  c.colour = colour;
  for (std::size_t i = 0; i < n; ++i) {
    CloudPoint p;
    p.position = {pos(rng), pos(rng), pos(rng) * 1e-7};
    const auto g = static_cast<std::uint8_t>(byte(rng));
    p.rgb = colour == PointColour::grey
                ? std::array<std::uint8_t, 3>{g, g, g}
                : std::array<std::uint8_t, 3>{g, static_cast<std::uint8_t>(byte(rng)),
                                              static_cast<std::uint8_t>(byte(rng))};
    p.depth_sigma = static_cast<float>(std::abs(pos(rng)) * 0.01);
    p.track_id = static_cast<std::int32_t>(i) - 3;
    p.observations = static_cast<std::uint32_t>(i * 1000003u);
    c.points.push_back(p);
  }
  // Extremes: tiny and huge magnitudes, negative zero.
  c.points[0].position = {1e-300, -1.7976931348623157e308, -0.0};
  c.points[1].position = {0.1, 1.0 / 3.0, 123456789.123456789};
  return c;
}

void expect_same(const PointCloud& a, const PointCloud& b) {
  ASSERT_EQ(a.points.size(), b.points.size());
  EXPECT_EQ(a.colour, b.colour);
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    const auto &p = a.points[i], &q = b.points[i];
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(p.position[k], q.position[k]) << "point " << i;  // bit-exact
    }
    if (a.colour != PointColour::none) {
      EXPECT_EQ(p.rgb, q.rgb) << "point " << i;
    }
    EXPECT_EQ(p.depth_sigma, q.depth_sigma);
    EXPECT_EQ(p.track_id, q.track_id);
    EXPECT_EQ(p.observations, q.observations);
  }
}

std::size_t files_in(const fs::path& d) {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(d)) ++n;
  return n;
}

class PlyRoundTrip : public ::testing::TestWithParam<std::tuple<PlyFormat, PointColour>> {};

TEST_P(PlyRoundTrip, WriteThenReadIsExact) {
  const auto [format, colour] = GetParam();
  const aploop::testing::TempDir tmp_rt("vo-ply-rt");
  const fs::path d = tmp_rt.path();
  const PointCloud cloud = sample_cloud(colour);
  write_ply(d / "points.ply", cloud, format);
  expect_same(cloud, read_ply(d / "points.ply"));
  EXPECT_EQ(files_in(d), 1u);  // no temporary left
}

INSTANTIATE_TEST_SUITE_P(
    AllModes, PlyRoundTrip,
    ::testing::Combine(::testing::Values(PlyFormat::binary_little_endian, PlyFormat::ascii),
                       ::testing::Values(PointColour::none, PointColour::grey, PointColour::rgb)));

TEST(Ply, BinaryLayoutIsTheDocumentedOne) {
  const PointCloud cloud = sample_cloud(PointColour::rgb, 10);
  const std::string bytes = format_ply(cloud);
  const std::string header_end = "end_header\n";
  const std::size_t data = bytes.find(header_end) + header_end.size();
  const std::string header = bytes.substr(0, data);
  EXPECT_EQ(header.rfind("ply\nformat binary_little_endian 1.0\n", 0), 0u);
  EXPECT_NE(header.find("element vertex 10\nproperty double x\nproperty double y\nproperty double "
                        "z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
                        "property float depth_sigma\nproperty int track_id\nproperty uint "
                        "observations\nend_header\n"),
            std::string::npos);
  EXPECT_EQ(bytes.size() - data, 10u * (3 * 8 + 3 + 4 + 4 + 4));
  // First x, little-endian double.
  double x = 0;
  std::memcpy(&x, bytes.data() + data, 8);  // the test host is little-endian (x86/ARM)
  EXPECT_EQ(x, cloud.points[0].position.x());
}

TEST(Ply, EmptyCloudIsAValidEmptyFile) {
  const aploop::testing::TempDir tmp_empty("vo-ply-empty");
  const fs::path d = tmp_empty.path();
  for (auto format : {PlyFormat::binary_little_endian, PlyFormat::ascii}) {
    write_ply(d / "points.ply", PointCloud{}, format);
    const std::string text = read_text_file(d / "points.ply");
    EXPECT_NE(text.find("element vertex 0\n"), std::string::npos);
    EXPECT_TRUE(text.ends_with("end_header\n"));
    const PointCloud back = read_ply(d / "points.ply");
    EXPECT_TRUE(back.points.empty());
    EXPECT_EQ(back.colour, PointColour::none);
  }
}

TEST(Ply, FailedWriteLeavesNoFile) {
  const aploop::testing::TempDir tmp_fail("vo-ply-fail");
  const fs::path d = tmp_fail.path();
  // Missing output folder.
  EXPECT_THROW(write_ply(d / "missing" / "points.ply", sample_cloud(PointColour::rgb)), Error);
  EXPECT_FALSE(fs::exists(d / "missing"));
  // A non-finite point: nothing is written, an old file stays as it was.
  write_ply(d / "points.ply", sample_cloud(PointColour::none, 3));
  const std::string before = read_text_file(d / "points.ply");
  PointCloud bad = sample_cloud(PointColour::none, 5);
  bad.points[4].position.y() = std::numeric_limits<double>::quiet_NaN();
  try {
    write_ply(d / "points.ply", bad);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("points.ply: point cloud: point 4"), std::string::npos) << msg;
    EXPECT_NE(msg.find("non-finite"), std::string::npos) << msg;
  }
  EXPECT_EQ(read_text_file(d / "points.ply"), before);
  bad.points[4].position.y() = 0;
  bad.points[2].depth_sigma = -1;
  EXPECT_THROW(write_ply(d / "new.ply", bad), Error);
  EXPECT_FALSE(fs::exists(d / "new.ply"));
  // The target is a folder: the rename fails and the temporary is removed.
  fs::create_directories(d / "dir.ply" / "x");
  EXPECT_THROW(write_ply(d / "dir.ply", sample_cloud(PointColour::none, 3)), Error);
  EXPECT_EQ(files_in(d), 2u);  // points.ply and dir.ply only
}

TEST(Ply, ReaderRejectsBrokenFiles) {
  const std::string good = format_ply(sample_cloud(PointColour::rgb, 4));
  auto error_of = [](std::string_view bytes) -> std::string {
    try {
      parse_ply(bytes, "p.ply");
    } catch (const Error& e) {
      return e.what();
    }
    return "no error";
  };
  EXPECT_NE(error_of("PLY\n").find("p.ply: not a PLY file"), std::string::npos);
  EXPECT_NE(
      error_of(good.substr(0, good.size() - 3)).find("vertex count 4 exceeds the file's data"),
      std::string::npos);
  EXPECT_NE(
      error_of("ply\nformat binary_big_endian 1.0\nend_header\n").find("p.ply:2: unsupported"),
      std::string::npos);
  EXPECT_NE(
      error_of("ply\nformat ascii 1.0\nelement vertex 99999999999\nproperty float x\nproperty "
               "float y\nproperty float z\nend_header\n1 2 3\n")
          .find("exceeds"),
      std::string::npos);
  EXPECT_NE(error_of("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n1\n")
                .find("lacks x, y or z"),
            std::string::npos);
  EXPECT_NE(error_of("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float "
                     "y\nproperty float z\nend_header\n1 nan 3\n")
                .find("p.ply:8: non-finite"),
            std::string::npos);
  EXPECT_NE(error_of("ply\nformat ascii 1.0\nelement vertex 1\nproperty list uchar int "
                     "vertex_indices\nend_header\n")
                .find("p.ply:4: vertex properties must be scalars"),
            std::string::npos);
  // Foreign files: float positions and other properties are fine.
  const PointCloud foreign = parse_ply(
      "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float "
      "y\nproperty float z\nproperty float nx\nelement face 0\nproperty list uchar "
      "int vertex_indices\nend_header\n1 2 3 0\n4 5 6.5 1\n",
      "f.ply");
  ASSERT_EQ(foreign.points.size(), 2u);
  EXPECT_EQ(foreign.points[1].position, Eigen::Vector3d(4, 5, 6.5));
  EXPECT_EQ(foreign.points[1].track_id, -1);
}

}  // namespace
}  // namespace aploop::vo
