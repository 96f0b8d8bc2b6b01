// EuRoC reading: a hand-written tiny dataset (exact values known), a short
// rendered one from aploop sim, and every bad-input case the project rule
// asks for (one-line Error naming the file and line).
#include "aploop/vo/dataset.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <functional>
#include <opencv2/imgcodecs.hpp>

#include "aploop/camera/calibration_io.hpp"
#include "aploop/camera/catalog.hpp"
#include "aploop/camera/pinhole.hpp"
#include "aploop/core/error.hpp"
#include "aploop/core/testing/temp_dir.hpp"
#include "aploop/eval/trajectory.hpp"
#include "aploop/sim/euroc_writer.hpp"
#include "aploop/sim/scene_catalog.hpp"
#include "aploop/vo/frame_source.hpp"

namespace aploop::vo {
namespace {
namespace fs = std::filesystem;

void write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
}

constexpr std::int64_t kStamps[] = {1403636579763555584, 1403636579813555456, 1403636579863555584};

const char* kSensorYaml = R"(# General sensor definitions.
sensor_type: camera
comment: hand-written test camera

# Sensor extrinsics wrt. the body-frame.
T_BS:
  cols: 4
  rows: 4
  data: [0, 1, 0, 0.5,
         1, 0, 0, 0,
         0, 0, -1, 0.25,
         0, 0, 0, 1]
rate_hz: 20   # a trailing comment
aploop_model: pinhole
aploop_calibration: camera.yaml
aploop_T_BS:
  cols: 4
  rows: 4
  data: [1, 0, 0, 0.125, 0, 1, 0, -0.5, 0, 0, 1, 0.25, 0, 0, 0, 1]
)";

// A three-frame dataset with 8x6 PNGs, a pinhole calibration and three IMU rows.
fs::path tiny_dataset(const fs::path& dir) {
  const fs::path root = dir / "ds";
  const fs::path cam = root / "mav0" / "cam0";
  fs::create_directories(cam / "data");
  std::string list = "#timestamp [ns],filename\n";
  for (int k = 0; k < 3; ++k) {
    const std::string file = std::to_string(kStamps[k]) + ".png";
    cv::Mat img(6, 8, CV_8UC1, cv::Scalar(40 * k + 10));
    EXPECT_TRUE(cv::imwrite((cam / "data" / file).string(), img));
    list += std::to_string(kStamps[k]) + "," + file + "\n";
  }
  write(cam / "data.csv", list);
  write(cam / "sensor.yaml", kSensorYaml);
  camera::save_camera(camera::PinholeCamera(camera::PinholeParams{4, 4, 3.5, 2.5, 8, 6}), cam);
  write(root / "mav0" / "imu0" / "data.csv",
        "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],a_RS_S_x [m "
        "s^-2],a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]\n"
        "1403636579758555392,-0.099134701513277898,0.14730578886832138,0.02722713633111154,8."
        "1476917083333333,-0.37592158333333331,-2.4026292499999999\n"
        "1403636579763555584,-0.099134701513277898,0.14032447186034408,0.029321531433504733,8."
        "033280791666666,-0.40861041666666664,-2.4026292499999999\n"
        "1403636579768555520,-0.098436569812480182,0.12775810124598494,0.037699111843077518,7."
        "8861810416666662,-0.42495483333333334,-2.4353180833333332\n");
  write(root / "groundtruth.tum", "# t x y z qx qy qz qw\n1403636579.763555584 0 0 0 0 0 0 1\n");
  return root;
}

// Runs `fn`, expects an aploop::Error whose one-line message holds every part.
void expect_error(const std::function<void()>& fn, const std::vector<std::string>& parts,
                  int line = __builtin_LINE()) {
  SCOPED_TRACE("expect_error called from line " + std::to_string(line));
  try {
    fn();
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    for (const auto& p : parts)
      EXPECT_NE(msg.find(p), std::string::npos) << msg << "  [" << p << "]";
    return;
  }
  ADD_FAILURE() << "no aploop::Error";
}

TEST(EurocDataset, TinyDatasetReadsBackExactly) {
  const aploop::testing::TempDir tmp("vo-dataset-tiny");
  const fs::path root = tiny_dataset(tmp.path());
  const EurocDataset d = open_euroc(root);
  ASSERT_EQ(d.frames(), 3u);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(d.images.entries[k].stamp_ns, kStamps[k]);
    EXPECT_EQ(d.images.entries[k].t, ns_to_seconds(kStamps[k]));
    EXPECT_EQ(d.images.entries[k].line, static_cast<std::size_t>(k + 2));
    EXPECT_TRUE(fs::is_regular_file(d.image_path(k)));
  }
  EXPECT_TRUE(d.images.order.increasing());
  ASSERT_TRUE(d.has_imu);
  ASSERT_EQ(d.imu.samples.size(), 3u);
  EXPECT_EQ(d.imu.stamps_ns[1], 1403636579763555584);
  EXPECT_EQ(d.imu.samples[1].t, ns_to_seconds(1403636579763555584));
  EXPECT_EQ(d.imu.samples[0].gyro.x(), -0.099134701513277898);
  EXPECT_EQ(d.imu.samples[1].gyro.z(), 0.029321531433504733);
  EXPECT_EQ(d.imu.samples[2].accel.x(), 7.8861810416666662);
  EXPECT_EQ(d.imu.samples[2].accel.z(), -2.4353180833333332);
  ASSERT_TRUE(d.camera);
  EXPECT_EQ(d.camera->type(), "pinhole");
  EXPECT_EQ(d.camera->width(), 8);
  EXPECT_EQ(d.camera->height(), 6);
  EXPECT_EQ(d.calibration_path.filename(), "camera.yaml");
  // aploop_T_BS wins over T_BS.
  EXPECT_EQ(d.extrinsics_source, "aploop_T_BS");
  EXPECT_TRUE(d.T_body_cam.linear().isIdentity(0));
  EXPECT_EQ(d.T_body_cam.translation(), Eigen::Vector3d(0.125, -0.5, 0.25));
  ASSERT_TRUE(d.groundtruth_tum.has_value());
  EXPECT_EQ(*d.groundtruth_tum, root / "groundtruth.tum");
  EXPECT_FALSE(d.groundtruth_csv.has_value());
}

TEST(EurocDataset, FallsBackToKalibrTBS) {
  const aploop::testing::TempDir tmp("vo-dataset-tbs");
  const fs::path root = tiny_dataset(tmp.path());
  std::string yaml = kSensorYaml;
  yaml = yaml.substr(0, yaml.find("aploop_T_BS"));
  write(root / "mav0/cam0/sensor.yaml", yaml);
  const EurocDataset d = open_euroc(root);
  EXPECT_EQ(d.extrinsics_source, "T_BS");
  Eigen::Matrix4d expected;
  expected << 0, 1, 0, 0.5, 1, 0, 0, 0, 0, 0, -1, 0.25, 0, 0, 0, 1;
  EXPECT_EQ(d.T_body_cam.matrix(), expected);
  // Explicit extrinsics win over the file.
  EurocOptions o;
  o.T_body_cam = Eigen::Isometry3d(Eigen::Translation3d(1, 2, 3));
  EXPECT_EQ(open_euroc(root, o).extrinsics_source, "options");
}

TEST(EurocDataset, RenderedShortDatasetReadsBack) {
  const auto spec = sim::make_scene("indoor", sim::Preset::kShort);
  const auto cam = camera::make_camera("cata480");
  sim::DatasetOptions o;
  o.quiet = true;
  o.duration = 0.1;
  const aploop::testing::TempDir tmp_rendered("vo-dataset-rendered");
  const fs::path out = tmp_rendered.path() / "ds";
  const sim::DatasetSummary sum = sim::write_euroc_dataset(spec, cam, o, out);
  const EurocDataset d = open_euroc(out);
  ASSERT_EQ(d.frames(), sum.frames);
  for (std::size_t k = 0; k < d.frames(); ++k) {
    EXPECT_EQ(d.images.entries[k].stamp_ns, sim::frame_stamp_ns(o, k));
  }
  ASSERT_TRUE(d.has_imu);
  EXPECT_EQ(d.imu.samples.size(), sum.imu_samples);
  EXPECT_EQ(d.imu.stamps_ns.front(), o.start_ns);
  EXPECT_TRUE(d.imu.order.increasing());
  // At rest on the ground the accelerometer reads about +g on z.
  EXPECT_NEAR(d.imu.samples.front().accel.norm(), 9.81, 0.5);
  EXPECT_EQ(d.camera->type(), "hyperbolic");
  EXPECT_EQ(d.extrinsics_source, "aploop_T_BS");
  EXPECT_TRUE(d.T_body_cam.isApprox(cam.T_body_cam, 1e-9));
  ASSERT_TRUE(d.groundtruth_tum && d.groundtruth_csv);
  const auto gt = eval::read_trajectory(*d.groundtruth_tum);
  ASSERT_EQ(gt.size(), d.frames());
  EXPECT_NEAR(gt.stamps.back(), d.images.entries.back().t, 1e-6);
  EurocFrameSource source(d, cv::Size(d.camera->width(), d.camera->height()));
  EXPECT_EQ(source.total(), d.frames());
  std::size_t n = 0;
  while (auto f = source.next()) {
    EXPECT_EQ(f->grey.type(), CV_8UC1);
    EXPECT_EQ(f->stamp_ns, d.images.entries[n].stamp_ns);
    ++n;
  }
  EXPECT_EQ(n, d.frames());
}

TEST(EurocDataset, MissingImuIsAFlagNotAnError) {
  const aploop::testing::TempDir tmp("vo-dataset-noimu");
  const fs::path root = tiny_dataset(tmp.path());
  EurocOptions off;
  off.imu = false;
  const EurocDataset skipped = open_euroc(root, off);
  EXPECT_FALSE(skipped.has_imu);
  EXPECT_TRUE(skipped.imu.samples.empty());
  fs::remove_all(root / "mav0" / "imu0");
  const EurocDataset d = open_euroc(root);
  EXPECT_FALSE(d.has_imu);
  EXPECT_TRUE(d.imu.samples.empty());
  EXPECT_EQ(d.frames(), 3u);
}

TEST(EurocDataset, DuplicateAndDecreasingStampsAreKeptAndCounted) {
  const ImageList list = parse_euroc_image_list(
      "#timestamp [ns],filename\n100,a.png\n200,b.png\n200,c.png\n150,d.png\n300,e.png\n", "x.csv");
  ASSERT_EQ(list.entries.size(), 5u);
  EXPECT_EQ(list.entries[2].stamp_ns, 200);
  EXPECT_EQ(list.entries[3].stamp_ns, 150);
  EXPECT_EQ(list.order.duplicates, 1u);
  EXPECT_EQ(list.order.decreasing, 1u);
  EXPECT_EQ(list.order.first_bad_line, 4u);
  EXPECT_FALSE(list.order.increasing());
  const ImuLog imu = parse_euroc_imu("5,0,0,0,0,0,9.8\n4,0,0,0,0,0,9.8\n", "imu.csv");
  EXPECT_EQ(imu.order.decreasing, 1u);
  EXPECT_EQ(imu.order.first_bad_line, 2u);
}

TEST(EurocDataset, NanosecondsToSeconds) {
  EXPECT_EQ(ns_to_seconds(1700000000033333333), 1700000000.033333333);
  EXPECT_EQ(ns_to_seconds(1403636579763555584), 1403636579.763555584);
  EXPECT_EQ(ns_to_seconds(0), 0.0);
  EXPECT_EQ(ns_to_seconds(1), 1e-9);
  EXPECT_EQ(parse_stamp_ns("9223372036854775807", "w"), 9223372036854775807);
  expect_error([] { parse_stamp_ns("9223372036854775808", "w"); }, {"w: ", "64 bits"});
  expect_error([] { parse_stamp_ns("-5", "w"); }, {"w: ", "integer number of nanoseconds"});
  expect_error([] { parse_stamp_ns("1.5e9", "w"); }, {"integer"});
}

TEST(EurocDataset, ErrorsNameTheFolderOrFile) {
  const aploop::testing::TempDir tmp_errors("vo-dataset-errors");
  const fs::path base = tmp_errors.path();
  expect_error([&] { open_euroc(base / "nope"); }, {(base / "nope").string(), "no such dataset"});
  expect_error([&] { open_euroc(base); }, {base.string(), "missing folder mav0/"});
  fs::create_directories(base / "mav0");
  expect_error([&] { open_euroc(base); }, {"mav0: missing camera folder cam0/"});
  fs::create_directories(base / "mav0" / "cam0");
  expect_error([&] { open_euroc(base); }, {"mav0/cam0/data.csv", "no such file"});
  write(base / "mav0/cam0/data.csv", "#timestamp [ns],filename\n");
  expect_error([&] { open_euroc(base); }, {"mav0/cam0/data.csv", "no images"});
  write(base / "mav0/cam0/data.csv", "#timestamp [ns],filename\n1,1.png\n");
  expect_error([&] { open_euroc(base); }, {"mav0/cam0/data", "missing image folder"});
}

TEST(EurocDataset, MissingListedImage) {
  const aploop::testing::TempDir tmp("vo-dataset-missingimg");
  const fs::path root = tiny_dataset(tmp.path());
  fs::remove(root / "mav0/cam0/data" / (std::to_string(kStamps[1]) + ".png"));
  expect_error([&] { open_euroc(root); },
               {"mav0/cam0/data.csv:3", std::to_string(kStamps[1]) + ".png", "does not exist"});
  EurocOptions lazy;
  lazy.check_images_exist = false;
  const EurocDataset d = open_euroc(root, lazy);  // reported at read time instead
  EurocFrameSource source(d);
  EXPECT_TRUE(source.next().has_value());
  expect_error([&] { source.next(); }, {"mav0/cam0/data.csv:3", "missing"});
}

TEST(EurocDataset, BadImageListLines) {
  expect_error([] { parse_euroc_image_list("#h\n100,a.png\nabc,b.png\n", "cam.csv"); },
               {"cam.csv:3", "'abc'", "nanoseconds"});
  expect_error([] { parse_euroc_image_list("100,a.png,extra\n", "cam.csv"); },
               {"cam.csv:1", "expected 2 columns", "found 3"});
  expect_error([] { parse_euroc_image_list("100\n", "cam.csv"); }, {"cam.csv:1", "found 1"});
  expect_error([] { parse_euroc_image_list("100,\n", "cam.csv"); }, {"cam.csv:1", "empty file"});
  expect_error([] { parse_euroc_image_list(std::string_view("1,a\0b", 5), "cam.csv"); },
               {"cam.csv:1", "binary"});
  // In the dataset, the message names the real file and line.
  const aploop::testing::TempDir tmp("vo-dataset-badline");
  const fs::path root = tiny_dataset(tmp.path());
  write(root / "mav0/cam0/data.csv", "#timestamp [ns],filename\n1403636579763555584x,a.png\n");
  expect_error([&] { open_euroc(root); }, {"mav0/cam0/data.csv:2", "nanoseconds"});
}

TEST(EurocDataset, BadImuLines) {
  expect_error([] { parse_euroc_imu("#t,a,b,c,d,e,f\n1,0,0,0,0,0,0\n2,0,0,0,0,0\n", "imu.csv"); },
               {"imu.csv:3", "ragged"});
  expect_error([] { parse_euroc_imu("1,0,0,0,0,0\n", "imu.csv"); },
               {"imu.csv:1", "7 columns", "found 6"});
  expect_error([] { parse_euroc_imu("1,0,0,0,x,0,0\n", "imu.csv"); }, {"imu.csv:1", "'x'"});
  expect_error([] { parse_euroc_imu("1.5,0,0,0,0,0,0\n", "imu.csv"); },
               {"imu.csv:1", "nanoseconds"});
  const aploop::testing::TempDir tmp("vo-dataset-badimu");
  const fs::path root = tiny_dataset(tmp.path());
  std::ofstream(root / "mav0/imu0/data.csv", std::ios::app)
      << "1403636579773555456,1,2,nan,4,5,6\n";
  expect_error([&] { open_euroc(root); }, {"mav0/imu0/data.csv:5", "NaN"});
  EXPECT_TRUE(parse_euroc_imu("#header only\n", "imu.csv").samples.empty());
}

TEST(EurocDataset, BadCalibration) {
  {
    const aploop::testing::TempDir tmp("vo-dataset-corruptcalib");
    const fs::path root = tiny_dataset(tmp.path());
    write(root / "mav0/cam0/camera.yaml", "%YAML:1.0\nmodel: [unclosed\n  : : :\n");
    expect_error([&] { open_euroc(root); }, {"mav0/cam0/camera.yaml"});
  }
  {
    const aploop::testing::TempDir tmp("vo-dataset-wrongcalib");
    const fs::path root = tiny_dataset(tmp.path());
    write(root / "mav0/cam0/camera.yaml",
          "%YAML:1.0\nmodel: banana\nimage_width: 8\nimage_height: 6\n");
    expect_error([&] { open_euroc(root); }, {"mav0/cam0/camera.yaml", "unknown model 'banana'"});
  }
  {
    const aploop::testing::TempDir tmp("vo-dataset-unknowncalib");
    const fs::path root = tiny_dataset(tmp.path());
    std::string yaml = kSensorYaml;
    yaml.replace(yaml.find("camera.yaml"), 11, "camera.ini");
    write(root / "mav0/cam0/sensor.yaml", yaml);
    write(root / "mav0/cam0/camera.ini", "[camera]\n");
    expect_error([&] { open_euroc(root); }, {"camera.ini", "unknown calibration format"});
    fs::remove(root / "mav0/cam0/camera.ini");
    expect_error([&] { open_euroc(root); },
                 {"mav0/cam0/sensor.yaml:15", "camera.ini", "does not exist"});
  }
  {
    const aploop::testing::TempDir tmp("vo-dataset-override");
    const fs::path root = tiny_dataset(tmp.path());
    EurocOptions o;
    o.camera = root / "no_such_calib.txt";
    expect_error([&] { open_euroc(root, o); }, {"no_such_calib.txt", "no such calibration file"});
    // A good override is used instead of the dataset's own file.
    const fs::path other = root / "other";
    fs::create_directories(other);
    const std::string name = camera::save_camera(
        camera::PinholeCamera(camera::PinholeParams{5, 5, 3.5, 2.5, 8, 6}), other);
    o.camera = other / name;
    EXPECT_EQ(open_euroc(root, o).calibration_path, other / name);
  }
  {
    const aploop::testing::TempDir tmp("vo-dataset-nosensor");
    const fs::path root = tiny_dataset(tmp.path());
    fs::remove(root / "mav0/cam0/sensor.yaml");
    expect_error([&] { open_euroc(root); }, {"mav0/cam0/sensor.yaml", "missing"});
    write(root / "mav0/cam0/sensor.yaml", "sensor_type: camera\n");
    expect_error([&] { open_euroc(root); }, {"sensor.yaml", "no aploop_calibration"});
  }
}

TEST(EurocDataset, SensorYamlMatrixErrors) {
  // Every message is "<file>:<line>:<column>: <problem>" (yaml-cpp's marks).
  expect_error([] { parse_camera_sensor_yaml("T_BS:\n  rows: 4\n  data: [1, 2, 3]\n", "s.yaml"); },
               {"s.yaml:3:9: ", "16 numbers, found 3"});
  expect_error([] { parse_camera_sensor_yaml("T_BS:\n  rows: 3\n", "s.yaml"); },
               {"s.yaml:2:9: ", "4x4"});
  expect_error([] { parse_camera_sensor_yaml("T_BS:\n  cols: 4\nrate_hz: 20\n", "s.yaml"); },
               {"s.yaml:1:1: ", "no data"});
  expect_error(
      [] {
        parse_camera_sensor_yaml("T_BS:\n  data: [2,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1]\n", "s.yaml");
      },
      {"s.yaml:2:9: ", "not a proper rotation"});
  expect_error(
      [] {
        parse_camera_sensor_yaml("T_BS:\n  data: [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,1,1]\n", "s.yaml");
      },
      {"s.yaml:2:9: ", "0 0 0 1"});
  const auto ok = parse_camera_sensor_yaml(kSensorYaml, "s.yaml");
  EXPECT_EQ(ok.aploop_calibration, "camera.yaml");
  EXPECT_EQ(ok.aploop_calibration_line, 15u);
  EXPECT_EQ(ok.aploop_model, "pinhole");
  ASSERT_TRUE(ok.rate_hz.has_value());
  EXPECT_EQ(*ok.rate_hz, 20.0);
  ASSERT_TRUE(ok.T_BS && ok.aploop_T_BS);
  Eigen::Matrix4d expected;
  expected << 0, 1, 0, 0.5, 1, 0, 0, 0, 0, 0, -1, 0.25, 0, 0, 0, 1;
  EXPECT_EQ(ok.T_BS->matrix(), expected);
}

TEST(EurocDataset, SensorYamlWrongTypesAndSyntax) {
  const auto parse = [](const std::string& text) { parse_camera_sensor_yaml(text, "s.yaml"); };
  // Wrong types and shapes name the key and where its value starts.
  expect_error([&] { parse("sensor_type: camera\nrate_hz: fast\n"); },
               {"s.yaml:2:10: ", "rate_hz", "'fast'"});
  expect_error([&] { parse("rate_hz: [20]\n"); }, {"s.yaml:1:10: ", "rate_hz", "a list"});
  expect_error([&] { parse("rate_hz: -5\n"); }, {"s.yaml:1:10: ", "rate_hz", "> 0"});
  expect_error([&] { parse("T_BS:\n  data: [1, 0, 0, x, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]\n"); },
               {"s.yaml:2:19: ", "T_BS.data[3]", "'x'"});
  expect_error(
      [&] { parse("T_BS:\n  data: [1, 0, 0, .nan, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]\n"); },
      {"s.yaml:2:19: ", "T_BS.data[3]", "finite"});
  expect_error([&] { parse("T_BS:\n  data: 16\n"); }, {"s.yaml:2:9: ", "T_BS.data", "a scalar"});
  expect_error([&] { parse("T_BS: [1, 0, 0, 1]\n"); }, {"s.yaml:1:7: ", "'T_BS'", "a list"});
  expect_error([&] { parse("aploop_T_BS:\n"); }, {"s.yaml:1:1: ", "'aploop_T_BS'", "empty"});
  expect_error([&] { parse("aploop_calibration: [a, b]\n"); },
               {"s.yaml:1:21: ", "aploop_calibration", "a list"});
  expect_error([&] { parse("aploop_calibration: ''\n"); },
               {"s.yaml:1:1: ", "empty aploop_calibration"});
  expect_error([&] { parse("rate_hz: 20\nrate_hz: 30\n"); },
               {"s.yaml:2:1: ", "duplicate key 'rate_hz'"});
  expect_error([&] { parse("just text\n"); }, {"s.yaml:1:1: ", "key: value", "a scalar"});
  // Syntax errors keep yaml-cpp's position and its one-line reason.
  expect_error([&] { parse("T_BS:\n  data: [1, 0, 0, 0,\n"); }, {"s.yaml:", "sequence flow"});
  expect_error([&] { parse("a: 1\n b: 2\n c\n"); }, {"s.yaml:2:"});
  expect_error([&] { parse("rate_hz: 20\n\tdata: 1\n"); }, {"s.yaml:"});
  expect_error([&] { parse(std::string("rate_hz: 20\nx: \0\n", 17)); },
               {"s.yaml:2", "binary data"});
  // Deep nesting is refused, not a stack overflow.
  expect_error([&] { parse("x: " + std::string(5000, '[')); }, {"s.yaml:", "nested deeper"});
  // Nothing, or only comments and unknown keys: nothing known, no error.
  for (const char* text : {"", "# only a comment\n", "---\n", "other: {a: [1, 2]}\n"}) {
    const auto y = parse_camera_sensor_yaml(text, "s.yaml");
    EXPECT_FALSE(y.T_BS || y.aploop_T_BS || y.rate_hz) << text;
    EXPECT_TRUE(y.aploop_calibration.empty() && y.aploop_model.empty()) << text;
  }
}

}  // namespace
}  // namespace aploop::vo
