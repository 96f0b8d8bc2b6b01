#include "aploop/fleet/topic_names.hpp"

#include <gtest/gtest.h>

#include "aploop/core/error.hpp"

namespace aploop::fleet {
namespace {

TEST(TopicNames, AcceptsRos2Names) {
  EXPECT_EQ(topic_name_problem("pose"), "");
  EXPECT_EQ(topic_name_problem("/flypi1/evo/pose"), "");
  EXPECT_EQ(topic_name_problem("camera_0/image_raw"), "");
}

TEST(TopicNames, RejectsWhatRclRejects) {
  EXPECT_NE(topic_name_problem(""), "");
  EXPECT_NE(topic_name_problem("/"), "");
  EXPECT_NE(topic_name_problem("a//b"), "");
  EXPECT_NE(topic_name_problem("a/"), "");
  EXPECT_NE(topic_name_problem("a/1b"), "");
  EXPECT_NE(topic_name_problem("a__b"), "");
  EXPECT_NE(topic_name_problem("a-b"), "");
  EXPECT_NE(topic_name_problem("a b"), "");
  EXPECT_NE(robot_name_problem("a/b"), "");
  EXPECT_NE(robot_name_problem("9lives"), "");
  EXPECT_EQ(robot_name_problem("wheelpi_2"), "");
}

TEST(TopicNames, QualifiesRelativeTopicsUnderTheRobot) {
  EXPECT_EQ(qualified_topic("flypi", "pose"), "/flypi/pose");
  EXPECT_EQ(qualified_topic("flypi", "/tf"), "/tf");
  EXPECT_THROW((void)qualified_topic("fly pi", "pose"), Error);
  EXPECT_THROW((void)qualified_topic("flypi", "po//se"), Error);
}

TEST(TopicNames, MapsToDdsTopicsAsRmwCycloneDds) {
  EXPECT_EQ(dds_topic_name("/flypi/pose"), "rt/flypi/pose");
  EXPECT_EQ(ros_topic_from_dds("rt/flypi/pose"), "/flypi/pose");
  EXPECT_EQ(ros_topic_from_dds("DCPSParticipant"), "");
  EXPECT_EQ(ros_topic_from_dds("rq/srvRequest"), "");
}

}  // namespace
}  // namespace aploop::fleet
