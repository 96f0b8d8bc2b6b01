// In-process vs DDS between two processes. Two participants of one process
// share Cyclone's domain instance and deliver locally, so the DDS path that
// matters — discovery and samples over the network stack between processes —
// is tested with a peer: this test binary started again (posix_spawn of
// /proc/self/exe) running only PeerProcess.Serves, which writes what the
// environment variable APLOOP_FLEET_PEER asks for and leaves when its
// readers are gone.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "aploop/fleet/dds_transport.hpp"
#include "aploop/fleet/transport.hpp"
#include "transport_test_support.hpp"

extern char** environ;

namespace aploop::fleet {
namespace {

using testing::test_domain;
using testing::test_namespace;

// The messages both sides agree on: every wire type of the issue.
struct SampleSet {
  std::vector<msg::PoseStamped> poses;
  msg::Imu imu;
  msg::Image image;
  msg::PointCloud2 cloud;
  msg::Odometry odom;
  msg::TFMessage tf;
};

msg::PoseStamped peer_pose(int i) {
  msg::PoseStamped p;
  p.header.stamp = {i, 1000u * static_cast<std::uint32_t>(i)};
  p.header.frame_id = "map";
  p.pose.position = {0.5 * i, -1.25, 3.0};
  p.pose.orientation = {0.0, 0.0, std::sin(0.1 * i), std::cos(0.1 * i)};
  return p;
}

SampleSet sample_set() {
  SampleSet s;
  for (int i = 0; i < 5; ++i) s.poses.push_back(peer_pose(i));
  s.imu.header.frame_id = "imu_link";
  s.imu.orientation = {0.1 / 0.974679434, 0.2 / 0.974679434, 0.3 / 0.974679434,
                       0.9 / 0.974679434};  // unit
  s.imu.linear_acceleration = {0.0, 0.0, 9.81};
  for (int i = 0; i < 3; ++i) s.imu.angular_velocity_covariance[4 * i] = 0.1 * (i + 1);
  s.image.header.frame_id = "camera";
  s.image.height = 4;
  s.image.width = 6;
  s.image.encoding = "mono8";
  s.image.step = 6;
  for (int i = 0; i < 24; ++i) s.image.data.push_back(static_cast<std::uint8_t>(11 * i));
  s.cloud.header.frame_id = "lidar";
  s.cloud.width = 2;
  s.cloud.height = 1;
  s.cloud.fields = {{"x", 0, msg::PointField::FLOAT32, 1}, {"y", 4, msg::PointField::FLOAT32, 1}};
  s.cloud.point_step = 8;
  s.cloud.row_step = 16;
  s.cloud.data.assign(16, 0xa5);
  s.odom.header.frame_id = "odom";
  s.odom.child_frame_id = "base_link";
  s.odom.pose.covariance[14] = 0.25;
  s.odom.twist.twist.angular.z = 0.5;
  for (int i = 0; i < 2; ++i) {
    msg::TransformStamped t;
    t.header.frame_id = "world";
    t.child_frame_id = "robot" + std::to_string(i);
    t.transform.translation.x = i;
    s.tf.transforms.push_back(t);
  }
  return s;
}

// Readers of the whole set on `ns`, and what they received.
struct SetReader {
  Subscription<msg::PoseStamped> poses;
  Subscription<msg::Imu> imu;
  Subscription<msg::Image> image;
  Subscription<msg::PointCloud2> cloud;
  Subscription<msg::Odometry> odom;
  Subscription<msg::TFMessage> tf;
  SampleSet got;
  std::size_t count = 0;

  SetReader(Transport& t, const std::string& ns)
      : poses(t.subscribe<msg::PoseStamped>(ns + "/pose")),
        imu(t.subscribe<msg::Imu>(ns + "/imu")),
        image(t.subscribe<msg::Image>(ns + "/image")),
        cloud(t.subscribe<msg::PointCloud2>(ns + "/points")),
        odom(t.subscribe<msg::Odometry>(ns + "/odom")),
        tf(t.subscribe<msg::TFMessage>(ns + "/tf")) {}

  // Takes until the whole set (5 poses and one of each other) arrived.
  bool collect(double timeout_s) {
    return detail::wait_until(
        [&] {
          for (auto& p : poses.take()) got.poses.push_back(p), ++count;
          const auto one = [&](auto& sub, auto& into) {
            if (auto m = sub.take_one()) into = *m, ++count;
          };
          one(imu, got.imu);
          one(image, got.image);
          one(cloud, got.cloud);
          one(odom, got.odom);
          one(tf, got.tf);
          return count >= 10;
        },
        timeout_s);
  }
};

// `linger`: stay until the reader is gone (a peer process, whose samples
// would otherwise leave with its participant).
void publish_set(Transport& t, const std::string& ns, bool linger) {
  const SampleSet s = sample_set();
  auto poses = t.advertise<msg::PoseStamped>(ns + "/pose");
  auto imu = t.advertise<msg::Imu>(ns + "/imu");
  auto image = t.advertise<msg::Image>(ns + "/image");
  auto cloud = t.advertise<msg::PointCloud2>(ns + "/points");
  auto odom = t.advertise<msg::Odometry>(ns + "/odom");
  auto tf = t.advertise<msg::TFMessage>(ns + "/tf");
  const bool all = poses.wait_for_matched(1, 10) && imu.wait_for_matched(1, 10) &&
                   image.wait_for_matched(1, 10) && cloud.wait_for_matched(1, 10) &&
                   odom.wait_for_matched(1, 10) && tf.wait_for_matched(1, 10);
  if (!all) return;
  for (const auto& p : s.poses) poses.publish(p);
  imu.publish(s.imu);
  image.publish(s.image);
  cloud.publish(s.cloud);
  odom.publish(s.odom);
  tf.publish(s.tf);
  poses.wait_for_acknowledgments(5);
  tf.wait_for_acknowledgments(5);
  if (linger) detail::wait_until([&] { return poses.matched() == 0; }, 10);
}

// The peer's one job, named by APLOOP_FLEET_PEER ("<mode> <domain> <ns>").
void serve_peer_job(const char* job) {
  std::istringstream in(job);
  std::string mode, ns;
  int domain = 0;
  in >> mode >> domain >> ns;
  DdsOptions o;
  o.domain = domain;
  auto t = make_dds_transport(o);
  if (mode == "set") {
    publish_set(*t, ns, true);
  } else if (mode == "twenty") {
    auto pub = t->advertise<msg::PoseStamped>(ns + "/late");
    ASSERT_TRUE(pub.wait_for_matched(1, 10));
    for (int i = 0; i < 20; ++i) pub.publish(peer_pose(i));
    ASSERT_TRUE(pub.wait_for_acknowledgments(5));
  } else if (mode == "latched") {
    Qos q = Qos::defaults();
    q.durability = Durability::kTransientLocal;
    q.depth = 3;
    auto pub = t->advertise<msg::PoseStamped>(ns + "/latched", q);
    for (int i = 0; i < 5; ++i) pub.publish(peer_pose(i));
    detail::wait_until([&] { return pub.matched() > 0; }, 10);
    pub.wait_for_acknowledgments(5);
    detail::wait_until([&] { return pub.matched() == 0; }, 10);
  } else {
    FAIL() << "unknown peer job '" << job << "'";
  }
}

class PeerServes : public ::testing::Test {
 public:
  void TestBody() override { serve_peer_job(std::getenv("APLOOP_FLEET_PEER")); }
};

// The peer (PeerProcess.Serves), started by the Peer class below, exists only
// in a process started with APLOOP_FLEET_PEER set. A plain TEST would also be
// found by ctest's test discovery and run on its own, with nothing to serve:
// it could only skip, and every CI run reported it as a skipped test. Its
// code runs in CI as the peer of the CrossProcess tests, which fail if it
// does not do its job (they compare what it sent).
[[maybe_unused]] const bool peer_test_registered = [] {
  if (std::getenv("APLOOP_FLEET_PEER") == nullptr) return false;
  ::testing::RegisterTest("PeerProcess", "Serves", nullptr, nullptr, __FILE__, __LINE__,
                          []() -> ::testing::Test* { return new PeerServes; });
  return true;
}();

class Peer {
 public:
  Peer(const std::string& job) {
    const std::string env = "APLOOP_FLEET_PEER=" + job;
    std::vector<char*> envp;
    for (char** e = environ; *e; ++e) envp.push_back(*e);
    envp.push_back(const_cast<char*>(env.c_str()));
    envp.push_back(nullptr);
    std::string filter = "--gtest_filter=PeerProcess.Serves";
    char* argv[] = {const_cast<char*>("peer"), filter.data(), nullptr};
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
    const int rc = posix_spawn(&pid_, "/proc/self/exe", &fa, nullptr, argv, envp.data());
    posix_spawn_file_actions_destroy(&fa);
    if (rc != 0) pid_ = -1;
  }
  ~Peer() { (void)finish(); }
  // The peer's exit status (0: its test passed); -1 when it never started.
  int finish() {
    if (pid_ <= 0) return -1;
    int status = 0;
    waitpid(pid_, &status, 0);
    pid_ = 0;
    status_ = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return status_;
  }
  [[nodiscard]] bool started() const { return pid_ > 0; }

 private:
  pid_t pid_ = -1;
  int status_ = -1;
};

void expect_whole_set(const SampleSet& got) {
  const SampleSet want = sample_set();
  EXPECT_EQ(got.poses, want.poses);
  EXPECT_EQ(got.imu, want.imu);
  EXPECT_EQ(got.image, want.image);
  EXPECT_EQ(got.cloud, want.cloud);
  EXPECT_EQ(got.odom, want.odom);
  EXPECT_EQ(got.tf, want.tf);
}

TEST(CrossProcess, DdsDeliversTheSameMessagesAsInProcess) {
  const std::string ns = test_namespace() + "/set";
  {
    auto local = make_in_process_transport();
    SetReader in_process(*local, ns);
    std::thread writer([&] { publish_set(*local, ns, false); });
    EXPECT_TRUE(in_process.collect(5.0));
    writer.join();
    expect_whole_set(in_process.got);
  }
  DdsOptions o;
  o.domain = test_domain();
  auto t = make_dds_transport(o);
  auto over_dds = std::make_unique<SetReader>(*t, ns);
  Peer peer("set " + std::to_string(o.domain) + " " + ns);
  ASSERT_TRUE(peer.started());
  EXPECT_TRUE(over_dds->collect(10.0)) << "received " << over_dds->count << " of 10";
  expect_whole_set(over_dds->got);
  over_dds.reset();  // the peer leaves when its readers are gone
  EXPECT_EQ(peer.finish(), 0);
}

TEST(CrossProcess, ReaderThatTakesLateGetsTheLastTen) {
  const std::string ns = test_namespace();
  DdsOptions o;
  o.domain = test_domain();
  auto t = make_dds_transport(o);
  auto sub = t->subscribe<msg::PoseStamped>(ns + "/late");
  Peer peer("twenty " + std::to_string(o.domain) + " " + ns);
  ASSERT_EQ(peer.finish(), 0) << "the peer could not deliver its 20 samples";
  const std::vector<msg::PoseStamped> got = sub.take();
  ASSERT_EQ(got.size(), 10u);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(got[i], peer_pose(10 + i));
}

TEST(CrossProcess, TransientLocalHistoryReachesALateReader) {
  const std::string ns = test_namespace();
  DdsOptions o;
  o.domain = test_domain();
  auto t = make_dds_transport(o);
  Peer peer("latched " + std::to_string(o.domain) + " " + ns);
  const bool seen = detail::wait_until(
      [&] {
        for (const TopicInfo& i : t->discover(0))
          if (i.name == ns + "/latched" && i.publishers > 0) return true;
        return false;
      },
      10.0);
  ASSERT_TRUE(seen);
  Qos q = Qos::defaults();
  q.durability = Durability::kTransientLocal;
  q.depth = 3;
  auto sub = t->subscribe<msg::PoseStamped>(ns + "/latched", q);
  std::vector<msg::PoseStamped> got;
  detail::wait_until(
      [&] {
        for (auto& m : sub.take()) got.push_back(m);
        return got.size() >= 3;
      },
      5.0);
  EXPECT_EQ(got, (std::vector{peer_pose(2), peer_pose(3), peer_pose(4)}));
  sub = t->subscribe<msg::PoseStamped>(ns + "/other", q);  // the peer leaves when unmatched
  EXPECT_EQ(peer.finish(), 0);
}

}  // namespace
}  // namespace aploop::fleet
