#include "test_flights.hpp"

#include <cstdio>
#include <cstdlib>
#include <opencv2/imgcodecs.hpp>
#include <system_error>

#include "aploop/core/error.hpp"
#include "aploop/core/image_io.hpp"
#include "aploop/core/output.hpp"
#include "aploop/sim/flight_trajectory.hpp"
#include "aploop/sim/renderer.hpp"

#ifndef APLOOP_VO_TEST_DATA
#define APLOOP_VO_TEST_DATA "test-data/vo"
#endif

namespace aploop::vo::testing {
namespace fs = std::filesystem;
namespace {

int frame_count(const FlightSpec& spec) {
  return static_cast<int>(spec.duration * spec.rate_hz) + 1;
}

fs::path frame_path(const fs::path& dir, int k) {
  char name[32];
  std::snprintf(name, sizeof name, "%04d.png", k);
  return dir / name;
}

// Everything but the frames: scene, camera, stamps and ground truth are
// cheap to recompute and so never go stale in the cache.
Sequence skeleton(const FlightSpec& spec) {
  Sequence s{
      sim::make_scene(spec.scene, spec.full_preset ? sim::Preset::kFull : sim::Preset::kShort, 1),
      camera::make_camera(spec.camera),
      {},
      {},
      {}};
  const sim::FlightTrajectory trajectory(s.spec.design, s.spec.duration);
  for (int k = 0; k < frame_count(spec); ++k) {
    const double t = k / spec.rate_hz;
    s.stamps.push_back(t);
    s.truth.push_back(trajectory.state(t).T_world_body);
  }
  return s;
}

bool complete(const FlightSpec& spec, const fs::path& dir) {
  std::error_code ec;
  for (int k = 0; k < frame_count(spec); ++k) {
    if (!fs::is_regular_file(frame_path(dir, k), ec)) return false;
  }
  return true;
}

}  // namespace

eval::Trajectory Sequence::ground_truth() const {
  eval::Trajectory gt;
  for (std::size_t i = 0; i < stamps.size(); ++i) {
    gt.stamps.push_back(stamps[i]);
    gt.poses.push_back(truth[i]);
  }
  return gt;
}

const std::vector<FlightSpec>& test_flights() {
  // Short indoor flight (2.9 s: the short preset's abrupt stop at 3 s is
  // left to the robustness tests).
  // The first 8 s of the full indoor flight (1 s hover, then moving): long
  // enough for the keyframe window's visual-inertial initialisation (2 s of
  // keyframes after the VO started) and a few marginalisations.
  static const std::vector<FlightSpec> flights = {
      {"indoor", "indoor", 2.9, 30.0, "cata480"},
      {"indoor-8s", "indoor", 8.0, 30.0, "cata480", true}};
  return flights;
}

const FlightSpec& test_flight(const std::string& name) {
  for (const auto& f : test_flights()) {
    if (f.name == name) return f;
  }
  throw Error("vo test flights: no flight named '" + name + "'");
}

fs::path test_data_dir() {
  if (const char* env = std::getenv("APLOOP_VO_TEST_DATA"); env && *env) return env;
  return APLOOP_VO_TEST_DATA;
}

Sequence render_sequence(const FlightSpec& spec) {
  Sequence s = skeleton(spec);
  const sim::FlightTrajectory trajectory(s.spec.design, s.spec.duration);
  sim::RenderOptions options;
  options.supersampling = 1;  // speed: the VO tests do not need anti-aliasing
  const sim::Renderer renderer(s.spec.scene, s.camera, options);
  for (std::size_t k = 0; k < s.stamps.size(); ++k) {
    s.frames.push_back(renderer.render(trajectory, s.stamps[k], k).image);
  }
  return s;
}

Sequence cached_sequence(const FlightSpec& spec, bool refresh) {
  const fs::path dir = test_data_dir() / spec.name;
  if (!refresh && complete(spec, dir)) {
    Sequence s = skeleton(spec);
    for (std::size_t k = 0; k < s.stamps.size(); ++k) {
      s.frames.push_back(read_image(frame_path(dir, static_cast<int>(k)), cv::IMREAD_UNCHANGED));
    }
    return s;
  }
  Sequence s = render_sequence(spec);
  // Staged and moved into place whole, so a reader never sees half a flight;
  // --overwrite semantics replace only an earlier cache (it holds the marker).
  StagedFolder staged(dir, {{}, true});
  for (std::size_t k = 0; k < s.frames.size(); ++k) {
    write_image_in_staged_folder(frame_path(staged.path(), static_cast<int>(k)), s.frames[k]);
  }
  try {
    staged.commit();
  } catch (const Error&) {
    // Another process committed the same flight first: its frames are ours.
    if (!complete(spec, dir)) throw;
  }
  return s;
}

}  // namespace aploop::vo::testing
