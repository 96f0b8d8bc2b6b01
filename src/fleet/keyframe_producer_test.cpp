// The keyframe producer on a short rendered sequence (sim renders the
// omnidirectional cata480 images of the indoor world; EVO runs on them).
#include "aploop/fleet/keyframe_producer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>

#include "aploop/camera/catalog.hpp"
#include "aploop/fleet/merger.hpp"
#include "aploop/fleet/place_recognition.hpp"
#include "aploop/sim/renderer.hpp"
#include "aploop/sim/scene_catalog.hpp"

namespace aploop::fleet {
namespace {

TEST(KeyframeProducer, RenderedRunGivesValidKeyframesWhoseDescriptorsMatchTheirTracks) {
  const sim::SceneSpec spec = sim::make_scene("indoor", sim::Preset::kShort, 1);
  const auto camera = camera::make_camera("cata480");
  sim::RenderOptions render;
  render.supersampling = 1;
  const sim::Renderer renderer(spec.scene, camera, render);
  vo::Odometry odometry(*camera.model, camera.T_body_cam, {});
  KeyframeProducerOptions options;
  options.min_distance = 0.1;  // VO units: the sequence is short
  KeyframeProducer producer("wheelpi1", 1, *camera.model, camera.T_body_cam, options);
  std::vector<Keyframe> keyframes;
  for (int k = 0; k <= 75; ++k) {
    const double t = k / 30.0;
    const double a = 0.4 * t;  // 0.5 m/s on a 1.2 m circle
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() =
        Eigen::AngleAxisd(a + std::numbers::pi / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    T.translation() = Eigen::Vector3d(1.2 * std::cos(a) - 0.5, 1.2 * std::sin(a), 0.3);
    const auto frame = renderer.render(T, static_cast<std::size_t>(k), t);
    const auto r = odometry.process(t, frame.image);
    if (auto kf = producer.add(t, frame.image, r, odometry)) keyframes.push_back(std::move(*kf));
  }
  ASSERT_GE(keyframes.size(), 2u);
  for (const Keyframe& kf : keyframes) {
    EXPECT_EQ(kf.validate(), "");
    EXPECT_EQ(kf.session, 1u);
    EXPECT_GE(kf.features.size(), 30u);
    int with_depth = 0;
    for (const auto& f : kf.features) with_depth += f.has_depth();
    // Enough 3-D points for the merger to try a verification.
    EXPECT_GE(with_depth, MergerOptions{}.min_point_matches);
  }
  // Consecutive keyframes share tracks: their ORB descriptors must find the
  // same tracks again (the track id is the truth here).
  for (std::size_t i = 1; i < keyframes.size(); ++i) {
    const auto matches = match_features(keyframes[i], keyframes[i - 1], {});
    int same = 0;
    for (const auto& m : matches)
      same += keyframes[i].features[static_cast<std::size_t>(m.query)].track_id ==
              keyframes[i - 1].features[static_cast<std::size_t>(m.train)].track_id;
    EXPECT_GE(same, 30) << "keyframe " << i;
    EXPECT_GE(same, static_cast<int>(0.9 * static_cast<double>(matches.size())))
        << "keyframe " << i;
  }
}

}  // namespace
}  // namespace aploop::fleet
