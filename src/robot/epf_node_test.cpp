// The optional EPF stage of the FlyPi graph (camera -> EPF -> EVO): in the
// shipped robot files and their dot picture, and frame by frame in a graph:
// enabled it gives what epf::denoise_image gives, off it passes the frame
// through untouched; the stamp is kept.

#include "aploop/robot/epf_node.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/core.hpp>
#include <random>

#include "aploop/epf/image.hpp"
#include "aploop/robot/description.hpp"
#include "aploop/robot/device_nodes.hpp"
#include "aploop/robot/graph.hpp"
#include "aploop/robot/robot.hpp"
#include "test_support.hpp"

namespace aploop::robot {
namespace {

using namespace std::chrono_literals;

TEST(EpfStage, IsInTheFlyPiGraphsBetweenCameraAndEvo) {
  const std::filesystem::path dir = std::filesystem::path(APLOOP_SOURCE_DIR) / "robots";
  for (const char* name : {"flypi.yaml", "flypi-sim.yaml"}) {
    const std::string dot = description_dot(read_robot_description(dir / name));
    EXPECT_NE(dot.find("\"camera_reader\" -> \"epf\" [label=\"image -> image\\nlatest\"]"),
              std::string::npos)
        << name << "\n"
        << dot;
    EXPECT_NE(dot.find("\"epf\" -> \"evo\""), std::string::npos) << name;
    // Shipped switched off, drawn dashed.
    EXPECT_NE(dot.find("epf\\n(off: passes frames through)"), std::string::npos) << name;
    EXPECT_NE(dot.find("style=dashed"), std::string::npos) << name;
  }
  // The sim file builds with it: the stage is a real node of the graph.
  const SimWorld office("office", sim::Preset::kShort);
  auto robot = Robot::load(
      dir / "flypi-sim.yaml",
      {.clock = std::make_shared<SteadyClock>(), .world = &office, .node_types = {}, .faults = {}});
  const Node* epf = robot->graph().find("epf");
  ASSERT_NE(epf, nullptr);
  EXPECT_EQ(epf->kind(), "epf (off)");
}

// One noisy frame (smooth ramp + Gaussian noise + a few impulses), once.
class OneFrame final : public vo::FrameSource {
 public:
  explicit OneFrame(cv::Mat grey) : grey_(std::move(grey)) {}
  std::optional<vo::Frame> next() override {
    if (sent_) return std::nullopt;
    sent_ = true;
    vo::Frame f;
    f.t = 0.25;
    f.grey = grey_.clone();
    return f;
  }
  [[nodiscard]] std::string describe() const override { return "one frame"; }

 private:
  cv::Mat grey_;
  bool sent_ = false;
};

class FrameSink final : public Node {
 public:
  FrameSink() : Node("sink", {}) {}
  void step(StepContext&) override {
    if (auto f = in.take_latest()) {
      grey = f->value.grey;
      stamp = f->stamp;
    }
  }
  Input<vo::Frame>& in = add_input<vo::Frame>("image");
  cv::Mat grey;
  double stamp = -1;
};

cv::Mat noisy_frame() {
  cv::Mat img(96, 96, CV_8UC1);
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 6.0);
  for (int r = 0; r < img.rows; ++r)
    for (int c = 0; c < img.cols; ++c)
      img.at<std::uint8_t>(r, c) =
          cv::saturate_cast<std::uint8_t>((c < 48 ? 60.0 : 180.0) + 0.3 * r + noise(rng));
  for (int k = 0; k < 40; ++k) {
    // Named draws in x86-64 GCC's order (the last argument first): a call's
    // argument order is unspecified (docs/development.md, "Raspberry Pi").
    const auto col = static_cast<int>(rng() % 96), row = static_cast<int>(rng() % 96);
    img.at<std::uint8_t>(row, col) = 255;
  }
  return img;
}

cv::Mat through_epf_node(const cv::Mat& frame, bool enabled) {
  auto clock = std::make_shared<SimClock>(0.25);
  Graph g(clock);
  g.add(std::make_unique<CameraNode>("camera_reader", NodeOptions{30, 0},
                                     std::make_shared<OneFrame>(frame)));
  g.add(std::make_unique<EpfNode>("epf", NodeOptions{}, epf::Options{}, enabled));
  auto& sink = g.add(std::make_unique<FrameSink>());
  g.connect("camera_reader.image", "epf.image", EdgePolicy::latest());
  g.connect("epf.denoised", "sink.image", EdgePolicy::latest());
  testing::Lockstep driver(*clock, 2, [&g] { return g.idle(); });  // camera and run()
  testing::within(60s, "epf graph", [&] { return g.run({0.1}); });
  EXPECT_DOUBLE_EQ(sink.stamp, 0.25);  // the exposure stamp goes on
  return sink.grey;
}

TEST(EpfStage, DenoisesEveryFrameInTheGraphOrPassesItThrough) {
  const cv::Mat frame = noisy_frame();
  epf::Options one_thread;
  one_thread.threads = 1;
  const cv::Mat expected = epf::denoise_image(frame, one_thread);
  ASSERT_GT(cv::norm(expected, frame, cv::NORM_L1), 0.0);  // the filter does something here

  const cv::Mat filtered = through_epf_node(frame, true);
  ASSERT_FALSE(filtered.empty());
  EXPECT_EQ(cv::norm(filtered, expected, cv::NORM_INF), 0.0);

  const cv::Mat passed = through_epf_node(frame, false);
  ASSERT_FALSE(passed.empty());
  EXPECT_EQ(cv::norm(passed, frame, cv::NORM_INF), 0.0);
}

TEST(EpfStage, BadOptionsAreFileProblems) {
  const SimWorld office("office", sim::Preset::kShort);
  const std::string text = R"(format: aploop-robot 1
name: bad-epf
devices:
  camera: {type: sim_camera, camera: cata480}
nodes:
  camera_reader: {type: camera, device: camera, rate_hz: 30}
  epf: {type: epf, mode: fancy, window: [0]}
connections:
  - {from: camera_reader.image, to: epf.image, policy: latest}
)";
  const std::string e = testing::error_of([&] {
    Robot::build(
        text, "bad-epf.yaml",
        {.clock = std::make_shared<SimClock>(), .world = &office, .node_types = {}, .faults = {}});
  });
  EXPECT_NE(e.find("bad-epf.yaml:7: nodes.epf.mode: 'fancy': must be improved or reference"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("window"), std::string::npos) << e;
}

}  // namespace
}  // namespace aploop::robot
