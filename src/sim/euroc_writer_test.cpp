// Dataset writer: a rendered frame re-projects scene points where the ground
// truth says. Small bright squares hang on the walls of a dark room at known
// positions; everything needed to predict where they appear is read back
// from the written dataset (stamps, groundtruth.tum, the calibration file,
// the extrinsics in sensor.yaml) and compared with the blobs in the PNGs.
#include "aploop/sim/euroc_writer.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "aploop/camera/calibration_io.hpp"
#include "aploop/camera/unified.hpp"
#include "aploop/core/error.hpp"
#include "aploop/core/file_io.hpp"
#include "aploop/core/testing/temp_dir.hpp"

namespace aploop::sim {
namespace {

namespace fs = std::filesystem;

struct MarkerWorld {
  SceneSpec spec;
  std::vector<Eigen::Vector3d> markers;  // centres, world frame
};

MarkerWorld marker_world() {
  MarkerWorld w;
  Scene& s = w.spec.scene;
  const int dark = s.add_material({nullptr, 1.0, 0.08});
  const int white = s.add_material({nullptr, 1.0, 1.0});
  s.boxes.push_back({{-3.2, -3.2, 0}, {-3, 3.2, 3}, dark});
  s.boxes.push_back({{3, -3.2, 0}, {3.2, 3.2, 3}, dark});
  s.boxes.push_back({{-3, -3.2, 0}, {3, -3, 3}, dark});
  s.boxes.push_back({{-3, 3, 0}, {3, 3.2, 3}, dark});
  s.ground_material = dark;
  s.ceiling_height = 3.0;
  s.ceiling_material = dark;
  s.sky = false;
  const double h = 0.05;  // half size of a square
  for (double a : {-2.4, -1.2, 0.0, 1.2, 2.4}) {
    for (double z : {0.5, 1.3, 2.0}) {
      // On the walls x = +-3 and y = +-3, 2 mm proud of the wall.
      for (double side : {-1.0, 1.0}) {
        const double x = side * 2.999;
        s.boxes.push_back({{std::min(x, side * 3.0), a - h, z - h},
                           {std::max(x, side * 3.0), a + h, z + h},
                           white});
        w.markers.emplace_back(side * 2.999, a, z);
        s.boxes.push_back({{a - h, std::min(x, side * 3.0), z - h},
                           {a + h, std::max(x, side * 3.0), z + h},
                           white});
        w.markers.emplace_back(a, side * 2.999, z);
      }
    }
  }
  s.build();
  w.spec.name = "markers";
  w.spec.design = [](double t) {
    return Waypoint{{-0.3 + 6.0 * t, 2.0 * t, 1.1 + 1.0 * t}, 0.3 + 8.0 * t};
  };
  w.spec.duration = w.spec.design_duration = 0.1;
  return w;
}

// sensor.yaml read the way other tools read it: with a YAML parser.
YAML::Node load_yaml(const fs::path& p) { return YAML::Load(read_text_file(p)); }

Eigen::Isometry3d to_iso(const std::vector<double>& v) {
  Eigen::Matrix4d M;
  for (int i = 0; i < 16; ++i) M(i / 4, i % 4) = v.at(i);
  Eigen::Isometry3d T;
  T.matrix() = M;
  return T;
}

class WriterTest : public ::testing::TestWithParam<std::string> {};

TEST_P(WriterTest, RenderedMarkersAppearWhereTheGroundTruthSays) {
  const MarkerWorld world = marker_world();
  const auto cam = camera::make_camera(GetParam());
  DatasetOptions o;
  o.quiet = true;
  o.imu = ImuNoise::none();
  const testing::TempDir dir("writer");
  const fs::path out = dir / "ds";
  const DatasetSummary sum = write_euroc_dataset(world.spec, cam, o, out);
  EXPECT_EQ(sum.frames, 4u);  // 0.1 s at 30 Hz, both ends
  // Everything below comes from the files.
  const YAML::Node sensor = load_yaml(out / "mav0/cam0/sensor.yaml");
  const auto model =
      camera::load_camera(out / "mav0/cam0" / sensor["aploop_calibration"].as<std::string>());
  const Eigen::Isometry3d T_bc = to_iso(sensor["aploop_T_BS"]["data"].as<std::vector<double>>());
  std::ifstream tum(out / "groundtruth.tum"), csv(out / "mav0/cam0/data.csv");
  std::string line;
  std::getline(tum, line);
  std::getline(csv, line);
  int checked = 0;
  double worst = 0;
  for (std::size_t k = 0; k < sum.frames; ++k) {
    std::string row;
    ASSERT_TRUE(std::getline(csv, row));
    const std::string ns = row.substr(0, row.find(','));
    const std::string file = row.substr(row.find(',') + 1);
    EXPECT_EQ(file, ns + ".png");
    double t, x, y, z, qx, qy, qz, qw;
    ASSERT_TRUE(tum >> t >> x >> y >> z >> qx >> qy >> qz >> qw);
    EXPECT_NEAR(t,
                std::stod(ns.substr(0, ns.size() - 9)) + std::stod(ns.substr(ns.size() - 9)) * 1e-9,
                1e-6);
    const cv::Mat img = cv::imread((out / "mav0/cam0/data" / file).string(), cv::IMREAD_UNCHANGED);
    ASSERT_EQ(img.type(), CV_8U);
    ASSERT_EQ(img.cols, model->width());
    Eigen::Isometry3d T_wb = Eigen::Isometry3d::Identity();
    T_wb.linear() = Eigen::Quaterniond(qw, qx, qy, qz).normalized().toRotationMatrix();
    T_wb.translation() = Eigen::Vector3d(x, y, z);
    const Eigen::Isometry3d T_cw = (T_wb * T_bc).inverse();
    for (const auto& X : world.markers) {
      const auto p = model->project(T_cw * X);
      if (!p.valid) continue;
      bool inside = true;  // keep away from the rim: the blob must be whole
      for (double dx : {-9.0, 9.0})
        for (double dy : {-9.0, 9.0})
          inside = inside && model->unproject(p.pixel + Eigen::Vector2d(dx, dy)).valid;
      if (!inside) continue;
      double sw = 0, su = 0, sv = 0;
      const int cu = static_cast<int>(std::lround(p.pixel.x())),
                cv_ = static_cast<int>(std::lround(p.pixel.y()));
      for (int v = cv_ - 8; v <= cv_ + 8; ++v)
        for (int u = cu - 8; u <= cu + 8; ++u) {
          const double w = std::max(0.0, img.at<std::uint8_t>(v, u) - 40.0);  // above the dark wall
          sw += w;
          su += w * u;
          sv += w * v;
        }
      if (sw < 200) continue;  // too small to measure (far, grazing)
      const double err = (Eigen::Vector2d(su / sw, sv / sw) - p.pixel).norm();
      worst = std::max(worst, err);
      ++checked;
    }
  }
  EXPECT_GT(checked, 15) << GetParam();
  EXPECT_LT(worst, 0.6) << GetParam() << " px";
  ::testing::Test::RecordProperty("worst_px", std::to_string(worst));
  // Kalibr-style readers: the sensor.yaml "omni" model of the mirror camera
  // with its own T_BS predicts the same pixels as the native model.
  if (GetParam() == "cata480") {
    EXPECT_EQ(sensor["camera_model"].as<std::string>(), "omni");
    const auto intr = sensor["intrinsics"].as<std::vector<double>>();
    ASSERT_EQ(intr.size(), 5u);
    camera::UnifiedParams up;
    up.xi = intr[0];
    up.fx = intr[1];
    up.fy = intr[2];
    up.cx = intr[3];
    up.cy = intr[4];
    const camera::UnifiedCamera omni(up);
    const Eigen::Isometry3d T_bo = to_iso(sensor["T_BS"]["data"].as<std::vector<double>>());
    for (const auto& X : world.markers) {
      const auto a = model->project(T_bc.inverse() * X);
      const auto b = omni.project(T_bo.inverse() * X);
      if (a.valid) {
        EXPECT_LT((a.pixel - b.pixel).norm(), 1e-6);
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Cameras, WriterTest,
                         ::testing::Values("cata480", "poly640", "pinhole640", "equirect960"));

TEST(DatasetOptions, ValidatesNestedOptionsUnderTheirOwner) {
  DatasetOptions o;
  EXPECT_EQ(o.validate(), "");
  o.duration = -1;
  EXPECT_EQ(o.validate(), "dataset.duration = -1: must be in (0, 3600] s");
  o.duration = std::nan("");
  EXPECT_EQ(o.validate(), "dataset.duration = nan: must be in (0, 3600] s");
  o.duration.reset();
  o.render.gaussian_sigma = std::nan("");
  EXPECT_EQ(o.validate(), "dataset.render.gaussian_sigma = nan: must be in [0, 255]");
  EXPECT_EQ(o.render.validate(), "render.gaussian_sigma = nan: must be in [0, 255]");
  o.render = {};
  o.imu.accel_random_walk = -1e-3;
  EXPECT_EQ(o.validate("sim"), "sim.imu.accel_random_walk = -0.001: must be >= 0");
}

TEST(Writer, LayoutImuAndDeterminism) {
  const MarkerWorld world = marker_world();
  const auto cam = camera::make_camera("cata480");
  DatasetOptions o;
  o.quiet = true;
  o.render.supersampling = 1;
  o.render.gaussian_sigma = 2;
  o.render.depth = true;
  o.seed = 7;
  const testing::TempDir dir("writer-layout");
  write_euroc_dataset(world.spec, cam, o, dir / "a");
  write_euroc_dataset(world.spec, cam, o, dir / "b");
  o.seed = 8;
  write_euroc_dataset(world.spec, cam, o, dir / "c");
  for (const char* f :
       {"mav0/cam0/data.csv", "mav0/cam0/sensor.yaml", "mav0/cam0/camera.yaml",
        "mav0/imu0/data.csv", "mav0/imu0/sensor.yaml", "mav0/state_groundtruth_estimate0/data.csv",
        "mav0/depth0/data.csv", "groundtruth.tum", "sim.json"}) {
    EXPECT_TRUE(fs::is_regular_file(dir / "a" / f)) << f;
  }
  // Deterministic for a seed, different for another.
  const std::string first = "mav0/cam0/data/" + std::to_string(o.start_ns) + ".png";
  EXPECT_EQ(read_text_file(dir / "a" / first), read_text_file(dir / "b" / first));
  EXPECT_EQ(read_text_file(dir / "a/mav0/imu0/data.csv"),
            read_text_file(dir / "b/mav0/imu0/data.csv"));
  EXPECT_NE(read_text_file(dir / "a" / first), read_text_file(dir / "c" / first));
  EXPECT_NE(read_text_file(dir / "a/mav0/imu0/data.csv"),
            read_text_file(dir / "c/mav0/imu0/data.csv"));
  // IMU at 200 Hz over 0.1 s: 21 rows, 5 ms apart.
  std::ifstream imu(dir / "a/mav0/imu0/data.csv");
  std::string row;
  std::getline(imu, row);
  std::vector<long long> stamps;
  while (std::getline(imu, row)) stamps.push_back(std::stoll(row.substr(0, row.find(','))));
  ASSERT_EQ(stamps.size(), 21u);
  for (std::size_t k = 1; k < stamps.size(); ++k) EXPECT_EQ(stamps[k] - stamps[k - 1], 5'000'000);
  // Depth is float metres.
  const cv::Mat depth =
      cv::imread((dir / "a/mav0/depth0/data" / (std::to_string(o.start_ns) + ".tiff")).string(),
                 cv::IMREAD_UNCHANGED);
  ASSERT_EQ(depth.type(), CV_32F);
  double lo, hi;
  cv::minMaxLoc(depth, &lo, &hi);
  EXPECT_EQ(lo, 0.0);  // masked pixels
  EXPECT_GT(hi, 2.0);
  EXPECT_LT(hi, 6.0);  // inside a 6 m room
  // An existing folder is not replaced without overwrite; nothing half-written stays.
  EXPECT_THROW(write_euroc_dataset(world.spec, cam, o, dir / "a"), Error);
  int leftovers = 0;
  for (const auto& e : fs::directory_iterator(dir.path()))
    leftovers += e.path().filename().string().find(".aploop-staging-") != std::string::npos;
  EXPECT_EQ(leftovers, 0);
  DatasetOptions bad = o;
  bad.camera_rate_hz = -1;
  EXPECT_THROW(write_euroc_dataset(world.spec, cam, bad, dir / "d"), Error);
  EXPECT_FALSE(fs::exists(dir / "d"));
}

}  // namespace
}  // namespace aploop::sim
