// Calibration files: OCamCalib calib_results.txt (centre stored row first),
// OpenCV omnidir YAML, aploop camera YAML; round trips and clear errors.
#include "aploop/camera/calibration_io.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <random>

#include "aploop/camera/catalog.hpp"
#include "aploop/core/error.hpp"
#include "aploop/core/testing/temp_dir.hpp"

namespace aploop::camera {
namespace {

namespace fs = std::filesystem;

void expect_same_camera(const CameraModel& a, const CameraModel& b) {
  ASSERT_EQ(a.width(), b.width());
  ASSERT_EQ(a.height(), b.height());
  EXPECT_EQ(a.type(), b.type());
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-0.5, a.width() - 0.5), v(-0.5, a.height() - 0.5);
  for (int i = 0; i < 2000; ++i) {
    // Named draws in x86-64 GCC's order (the last argument first): a call's
    // argument order is unspecified (docs/development.md, "Raspberry Pi").
    const double py = v(rng), px_x = u(rng);
    const Eigen::Vector2d px(px_x, py);
    const Bearing ba = a.unproject(px), bb = b.unproject(px);
    ASSERT_EQ(ba.valid, bb.valid) << px.transpose();
    if (ba.valid) {
      EXPECT_LT((ba.bearing - bb.bearing).norm(), 1e-12);
    }
  }
}

const char* kOcam =
    R"(#polynomial coefficients for the DIRECT mapping function (ocam_model.ss in MATLAB). These are used by cam2world

5 -1.075233e+02 0.000000e+00 3.924465e-03 -1.031202e-05 1.468674e-08 

#polynomial coefficients for the inverse mapping function (ocam_model.invpol in MATLAB). These are used by world2cam

3 155.7 98.6 -5.1 

#center: "row" and "column", starting from 0 (C convention)

241.250000 322.750000

#affine parameters "c", "d", "e"

1.000100 0.000200 -0.000300

#image size: "height" and "width"

480 640
)";

TEST(OcamCalib, ParsesTheCentreRowFirst) {
  const auto calib = parse_ocamcalib(kOcam, "calib_results.txt");
  EXPECT_DOUBLE_EQ(calib.params.xc, 241.25);  // row
  EXPECT_DOUBLE_EQ(calib.params.yc, 322.75);  // column
  EXPECT_EQ(calib.params.height, 480);
  EXPECT_EQ(calib.params.width, 640);
  ASSERT_EQ(calib.params.pol.size(), 5u);
  EXPECT_DOUBLE_EQ(calib.params.pol[0], -107.5233);
  ASSERT_EQ(calib.params.invpol.size(), 3u);
  EXPECT_DOUBLE_EQ(calib.params.e, -0.0003);
  EXPECT_FALSE(calib.annulus.has_value());
  // The pixel at (u = column, v = row) of the centre sees straight down -z.
  PolynomialCamera cam(calib.params);
  const Bearing b = cam.unproject({322.75, 241.25});
  ASSERT_TRUE(b.valid);
  EXPECT_LT((b.bearing - Eigen::Vector3d(0, 0, -1)).norm(), 1e-12);
}

TEST(OcamCalib, FormatParseRoundTripIsExact) {
  const MountedCamera cam = make_camera("poly640");
  const auto& poly = dynamic_cast<const PolynomialCamera&>(*cam.model);
  const std::string text = format_ocamcalib(poly.params(), poly.annulus());
  const auto back = parse_ocamcalib(text, "mem");
  EXPECT_EQ(back.params.pol, poly.params().pol);
  EXPECT_EQ(back.params.invpol, poly.params().invpol);
  EXPECT_EQ(back.params.xc, poly.params().xc);
  EXPECT_EQ(back.params.yc, poly.params().yc);
  ASSERT_TRUE(back.annulus.has_value());
  EXPECT_EQ(back.annulus->outer_radius, poly.annulus()->outer_radius);
  EXPECT_EQ(back.annulus->centre, poly.annulus()->centre);
}

TEST(OcamCalib, BadFilesGiveErrorsWithLineNumbers) {
  auto message = [](const std::string& text) {
    try {
      parse_ocamcalib(text, "f.txt");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("5 -1 0 1\n3 1 2 3\n1 2\n1 0 0\n480 640\n").find("f.txt:1"), std::string::npos);
  EXPECT_NE(message("3 -1 0 1\n3 1 2 3\n1 2\n1 0 0\n").find("5 data lines"), std::string::npos);
  EXPECT_NE(message("3 -1 0 1\n3 1 2 3\n1 2 3\n1 0 0\n480 640\n").find("f.txt:3"),
            std::string::npos);
  EXPECT_NE(message("3 -1 0 1\n3 1 x 3\n1 2\n1 0 0\n480 640\n").find("not a number"),
            std::string::npos);
  EXPECT_NE(message("3 -1 0 1\n3 1 2 3\n1 2\n1 0 0\n480.5 640\n").find("height"),
            std::string::npos);
  EXPECT_NE(message("3 1 0 1\n3 1 2 3\n1 2\n1 0 0\n480 640\n").find("a0"), std::string::npos);
  EXPECT_NE(message("3 -1 0 1\n3 1 2 3\n1 2\n1 0 0\n480 640\n7 7\n").find("unexpected"),
            std::string::npos);
  EXPECT_THROW(read_ocamcalib("/nonexistent/calib_results.txt"), Error);
}

TEST(Omnidir, ReadsOpenCvSampleStyleFiles) {
  // cv::omnidir's sample writes xi as a number and no image size.
  const aploop::testing::TempDir dir("calib-omni");
  const fs::path file = dir / "out_camera_params.yml";
  std::ofstream(file)
      << "%YAML:1.0\n---\ncalibration_time: \"x\"\ncamera_matrix: !!opencv-matrix\n"
         "   rows: 3\n   cols: 3\n   dt: d\n   data: [ 500.5, 0.25, 330.0, 0., 501.5, 240.0, 0., "
         "0., 1. ]\n"
         "distortion_coefficients: !!opencv-matrix\n   rows: 1\n   cols: 4\n   dt: d\n"
         "   data: [ -0.2, 0.05, 1e-3, -2e-3 ]\nxi: 1.25\nrms: 0.3\n";
  EXPECT_THROW(read_omnidir_yaml(file), Error);  // no size and no fallback
  const auto calib = read_omnidir_yaml(file, cv::Size(640, 480));
  EXPECT_DOUBLE_EQ(calib.params.xi, 1.25);
  EXPECT_DOUBLE_EQ(calib.params.fx, 500.5);
  EXPECT_DOUBLE_EQ(calib.params.skew, 0.25);
  EXPECT_DOUBLE_EQ(calib.params.cy, 240.0);
  EXPECT_DOUBLE_EQ(calib.params.p2, -2e-3);
  EXPECT_EQ(calib.params.width, 640);
}

TEST(Omnidir, MissingKeysAreNamed) {
  const aploop::testing::TempDir dir("calib-omni_bad");
  const fs::path file = dir / "c.yaml";
  std::ofstream(file) << "%YAML:1.0\n---\nxi: 1.0\nimage_width: 10\nimage_height: 10\n";
  try {
    read_omnidir_yaml(file);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("camera_matrix"), std::string::npos);
  }
}

TEST(Omnidir, MalformedMatricesAreNamedOnOneLine) {
  // A "data" list shorter than rows x cols made OpenCV throw its own
  // multi-line exception; it must be an Error naming the file and the key.
  const aploop::testing::TempDir dir("calib-omni_short");
  const fs::path file = dir / "c.yaml";
  const std::string tail =
      "distortion_coefficients: !!opencv-matrix\n   rows: 1\n   cols: 4\n   dt: d\n"
      "   data: [ 0, 0, 0, 0 ]\nxi: 1.0\nimage_width: 10\nimage_height: 10\n";
  for (const std::string& matrix :
       {std::string("camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n"
                    "   data: [ 500., 0., 5. ]\n"),
        std::string("camera_matrix: !!opencv-matrix\n   rows: 2\n   cols: 2\n   dt: d\n"
                    "   data: [ 500., 0., 5., 1. ]\n")}) {
    std::ofstream(file) << "%YAML:1.0\n---\n" << matrix << tail;
    try {
      read_omnidir_yaml(file);
      ADD_FAILURE() << "no error for " << matrix;
    } catch (const Error& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(file.string()), std::string::npos) << what;
      EXPECT_NE(what.find("camera_matrix"), std::string::npos) << what;
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    }
  }
}

class SaveLoadTest : public ::testing::TestWithParam<std::string> {};

TEST_P(SaveLoadTest, EveryCatalogCameraRoundTripsThroughItsNativeFile) {
  const aploop::testing::TempDir dir(std::string("calib-") + GetParam());
  const MountedCamera cam = make_camera(GetParam());
  const std::string name = save_camera(*cam.model, dir.path());
  const auto loaded = load_camera(dir / name);
  expect_same_camera(*cam.model, *loaded);
}

INSTANTIATE_TEST_SUITE_P(AllCatalog, SaveLoadTest, ::testing::ValuesIn(camera_names()));

TEST(CalibrationFiles, ShippedDefaultsMatchTheCatalog) {
  const fs::path data = fs::path(APLOOP_SOURCE_DIR) / "data" / "camera";
  expect_same_camera(*make_camera("cata480").model, *load_camera(data / "cata480.yaml"));
  expect_same_camera(*make_camera("poly640").model,
                     *load_camera(data / "poly640_calib_results.txt"));
  expect_same_camera(*make_camera("omni480").model, *load_camera(data / "omni480_omnidir.yaml"));
}

TEST(CalibrationFiles, UnknownFormatsAreRejected) {
  EXPECT_THROW(load_camera("camera.json"), Error);
  EXPECT_THROW(load_camera("/nonexistent/camera.yaml"), Error);
}

}  // namespace
}  // namespace aploop::camera
