#include "aploop/fleet/transport.hpp"

#include <gtest/gtest.h>

#include "aploop/fleet/dds_transport.hpp"

namespace aploop::fleet {
namespace {
TEST(Transport, Smoke) {
  DdsOptions o;
  o.domain = 17;
  auto t = make_dds_transport(o);
  auto sub = t->subscribe<msg::PoseStamped>("/a/pose");
  auto pub = t->advertise<msg::PoseStamped>("/a/pose");
  ASSERT_TRUE(pub.wait_for_matched(1, 2.0));
  msg::PoseStamped p;
  p.header.frame_id = "map";
  p.pose.position.x = 1.5;
  pub.publish(p);
  ASSERT_TRUE(sub.wait(2.0));
  auto got = sub.take();
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0], p);
}
}  // namespace
}  // namespace aploop::fleet
