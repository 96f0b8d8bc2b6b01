#include "aploop/exec/animation.hpp"

#include <gtest/gtest.h>

#include <opencv2/videoio.hpp>

#include "aploop/core/testing/temp_dir.hpp"
#include "aploop/exec/world_builder.hpp"
#include "aploop/sim/tabletop_catalog.hpp"

namespace aploop::exec {
namespace {

// One simulated second at 5 frames per second, plus a first and a last
// frame, comes back from the file as 7 frames of the scaled picture size.
TEST(Animation, FilmsTheWorldWhileItSteps) {
  const sim::TabletopWorld tabletop = sim::load_tabletop_world("scenario1");
  PhysicsWorld world(physics_bodies(tabletop), physics_options(tabletop));
  const aploop::testing::TempDir dir;
  const auto file = dir.path() / "run.mp4";
  AnimationOptions options;
  options.scale = 0.25;
  {
    AnimationRecorder film(world, tabletop, file, options);
    film.capture();
    world.step(1.0);
    film.capture();
    EXPECT_EQ(film.frames(), 7u);
    film.finish();
    world.step(0.5);  // no longer filmed
    EXPECT_EQ(film.frames(), 7u);
  }
  cv::VideoCapture in(file.string());
  ASSERT_TRUE(in.isOpened());
  int n = 0;
  cv::Mat frame, last;
  while (in.read(frame)) {
    ++n;
    last = frame.clone();
  }
  EXPECT_EQ(n, 7);
  EXPECT_EQ(last.cols, 160);
  EXPECT_EQ(last.rows, 120);
}

}  // namespace
}  // namespace aploop::exec
