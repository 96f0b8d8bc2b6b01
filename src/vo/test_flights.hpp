#pragma once
// Test helper (no gtest): the rendered flights the VO tests run on. Rendering
// costs seconds per flight and gtest discovery runs every test in its own
// process, so the frames are cached as PNG files (lossless: the same pixels)
// in one folder per flight under test_data_dir(). The ctest fixture
// vo.render_test_flights (aploop_vo_testdata) renders them once per ctest
// run; a test run by hand without it renders into the same cache when the
// flight is missing there.

#include <Eigen/Geometry>
#include <filesystem>
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

#include "aploop/camera/catalog.hpp"
#include "aploop/eval/trajectory.hpp"
#include "aploop/sim/scene_catalog.hpp"

namespace aploop::vo::testing {

struct Sequence {
  sim::SceneSpec spec;
  camera::MountedCamera camera;
  std::vector<double> stamps;
  std::vector<cv::Mat> frames;
  std::vector<Eigen::Isometry3d> truth;  ///< World <- body at each frame.
  [[nodiscard]] eval::Trajectory ground_truth() const;
};

/// A flight of the short preset of `scene`, `duration` s at `rate_hz`.
struct FlightSpec {
  std::string name;  ///< Cache folder name.
  std::string scene;
  double duration = 0;
  double rate_hz = 30.0;
  std::string camera = "cata480";
  /// The full preset's path (its first `duration` seconds) instead of the short one's.
  bool full_preset = false;
};

/// The flights of the VO tests.
const std::vector<FlightSpec>& test_flights();
/// The flight named `name` in test_flights(); throws Error when unknown.
const FlightSpec& test_flight(const std::string& name);

/// $APLOOP_VO_TEST_DATA, else the build tree's test-data/vo.
std::filesystem::path test_data_dir();

/// Renders `spec` in memory (no files).
Sequence render_sequence(const FlightSpec& spec);

/// `spec` with its frames from the cache when complete there; otherwise (or
/// with `refresh`) rendered and written to the cache first.
Sequence cached_sequence(const FlightSpec& spec, bool refresh = false);

}  // namespace aploop::vo::testing
