#include "aploop/fleet/message_checks.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace aploop::fleet {
namespace {

TEST(MessageChecks, PosesMustBeFiniteWithUnitQuaternions) {
  msg::PoseStamped p;
  EXPECT_EQ(message_problem(p), "");
  p.pose.position.y = INFINITY;
  EXPECT_NE(message_problem(p).find("position is not finite"), std::string::npos);
  p.pose.position.y = 0;
  p.pose.orientation = {0, 0, 0, 0.5};
  EXPECT_NE(message_problem(p).find("not a unit quaternion"), std::string::npos);
  msg::TFMessage tf;
  tf.transforms.resize(2);
  tf.transforms[1].transform.rotation.w = std::nan("");
  EXPECT_NE(message_problem(tf).find("transforms[1]"), std::string::npos) << message_problem(tf);
}

TEST(MessageChecks, CovariancesMustBeSymmetricPositiveSemiDefinite) {
  msg::PoseWithCovariance c;
  EXPECT_EQ(message_problem(c), "");  // all zero: a perfectly known pose
  for (int i = 0; i < 6; ++i) c.covariance[static_cast<std::size_t>(7 * i)] = 0.1;
  c.covariance[1] = c.covariance[6] = 0.05;
  EXPECT_EQ(message_problem(c), "");
  c.covariance[1] = 0.2;  // no longer symmetric
  EXPECT_NE(message_problem(c).find("not symmetric"), std::string::npos);
  c.covariance[1] = c.covariance[6] = 0.2;  // symmetric, but |rho| > 1
  EXPECT_NE(message_problem(c).find("not positive semi-definite"), std::string::npos);
  c.covariance[1] = c.covariance[6] = 0.05;
  c.covariance[14] = std::nan("");
  EXPECT_NE(message_problem(c).find("not finite"), std::string::npos);
}

TEST(MessageChecks, ImuAcceptsRosNotProvidedConvention) {
  msg::Imu imu;
  imu.orientation = {0, 0, 0, 0};        // not provided ...
  imu.orientation_covariance[0] = -1.0;  // ... as the .msg file says to mark it
  EXPECT_EQ(message_problem(imu), "");
  imu.orientation_covariance[0] = 0.0;
  EXPECT_NE(message_problem(imu).find("orientation"), std::string::npos);
  imu.orientation_covariance[0] = -1.0;
  imu.linear_acceleration.z = std::nan("");
  EXPECT_NE(message_problem(imu).find("linear_acceleration"), std::string::npos);
}

TEST(MessageChecks, BuffersMustMatchTheirHeaders) {
  msg::Image img;
  img.height = 2;
  img.width = 3;
  img.step = 3;
  img.data.assign(6, 0);
  EXPECT_EQ(message_problem(img), "");
  img.data.pop_back();
  EXPECT_NE(message_problem(img).find("5 bytes"), std::string::npos);
  msg::PointCloud2 c;
  c.height = 1;
  c.width = 2;
  c.point_step = 12;
  c.row_step = 24;
  c.data.assign(24, 0);
  c.fields = {{"x", 0, msg::PointField::FLOAT32, 1}, {"z", 8, msg::PointField::FLOAT32, 1}};
  EXPECT_EQ(message_problem(c), "");
  c.fields[1].offset = 10;  // 10 + 4 > 12
  EXPECT_NE(message_problem(c).find("outside point_step"), std::string::npos);
  c.fields[1].offset = 8;
  c.row_step = 20;
  EXPECT_NE(message_problem(c).find("row_step"), std::string::npos);
}

}  // namespace
}  // namespace aploop::fleet
