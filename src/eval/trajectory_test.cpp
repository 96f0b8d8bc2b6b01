#include "aploop/eval/trajectory.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "aploop/core/error.hpp"
#include "aploop/core/testing/temp_dir.hpp"
#include "eval_test_util.hpp"

namespace aploop::eval {
namespace {

std::string error_of(const std::string& text) {
  try {
    parse_tum(text, "t.tum");
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(Tum, ParsesCommentsSpacesAndCommas) {
  const auto t = parse_tum(
      "# comment\n1.0 1 2 3 0 0 0 1\n\n2.5,4,5,6,0,0,0.7071067811865476,0.7071067811865476\n", "x");
  ASSERT_EQ(t.size(), 2u);
  EXPECT_DOUBLE_EQ(t.stamps[1], 2.5);
  EXPECT_EQ(t.poses[0].translation(), Eigen::Vector3d(1, 2, 3));
  // qz = qw = 1/sqrt(2): 90 degrees about z.
  EXPECT_TRUE(t.poses[1].linear().isApprox(
      Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix(), 1e-12));
  EXPECT_NEAR(t.path_length(), std::sqrt(27.0), 1e-12);
}

TEST(Tum, BadLinesNameTheLine) {
  EXPECT_NE(error_of("1 1 2 3 0 0 0\n").find("t.tum:1: TUM lines need 8"), std::string::npos);
  EXPECT_NE(
      error_of("1 1 2 3 0 0 0 1\n1 1 2 3 0 0 0 1\n").find("t.tum:2: timestamps must increase"),
      std::string::npos);
  EXPECT_NE(error_of("1 1 2 3 0 0 0 0\n").find("zero length"), std::string::npos);
  EXPECT_NE(error_of("1 1 2 3 0 0 0 2\n").find("not normalised"), std::string::npos);
  EXPECT_NE(error_of("1 nan 2 3 0 0 0 1\n").find("t.tum:1"), std::string::npos);
  EXPECT_NE(error_of("# only comments\n").find("no poses"), std::string::npos);
}

TEST(Tum, FormatParseRoundTrip) {
  const Trajectory a = testing::wavy_flight(50, 1.7e9);
  const Trajectory b = parse_tum(format_tum(a), "mem");
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_NEAR(a.stamps[i], b.stamps[i], 1e-6);  // 1.7e9 s: double keeps ~0.2 us
    EXPECT_LT((a.poses[i].translation() - b.poses[i].translation()).norm(), 1e-8);
    EXPECT_TRUE(a.poses[i].linear().isApprox(b.poses[i].linear(), 1e-8));
  }
}

TEST(Euroc, ParsesNanosecondsAndExtraColumns) {
  const std::string text =
      "#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], q_RS_y [], "
      "q_RS_z [], v_x\n"
      "1403636579758555392,4.688319,-1.786938,0.783338,0.534108,-0.153029,-0.827383,-0.082152,0.1\n"
      "1403636579763555584,4.688177,-1.786770,0.787350,0.534640,-0.152990,-0.826976,-0.082863,0."
      "2\n";
  const auto t = parse_euroc(text, "gt.csv");
  ASSERT_EQ(t.size(), 2u);
  // Seconds as double keep ~0.24 us at 1.4e9 s: ample for association.
  EXPECT_NEAR(t.stamps[1] - t.stamps[0], 0.005000192, 5e-7);
  EXPECT_NEAR(t.stamps[0], 1403636579.758555392, 1e-6);
  const Eigen::Quaterniond q(t.poses[0].linear());
  EXPECT_NEAR(std::abs(q.w()),
              0.534108 / Eigen::Vector4d(0.534108, 0.153029, 0.827383, 0.082152).norm(), 1e-9);
  EXPECT_THROW(parse_euroc("1.5,1,2,3,1,0,0,0\n", "gt.csv"), Error);  // not integer ns
}

TEST(ReadTrajectory, DispatchesOnFolderAndExtension) {
  namespace fs = std::filesystem;
  const aploop::testing::TempDir dir("trajectory");
  fs::create_directories(dir / "mav0" / "state_groundtruth_estimate0");
  std::ofstream(dir / "mav0" / "state_groundtruth_estimate0" / "data.csv")
      << "#t,x,y,z,qw,qx,qy,qz\n1000000000,0,0,0,1,0,0,0\n2000000000,1,0,0,1,0,0,0\n";
  std::ofstream(dir / "est.tum") << "1 0 0 0 0 0 0 1\n2 2 0 0 0 0 0 1\n";
  EXPECT_EQ(read_trajectory(dir.path()).size(), 2u);
  EXPECT_DOUBLE_EQ(read_trajectory(dir / "est.tum").poses[1].translation().x(), 2.0);
  EXPECT_THROW(read_trajectory(dir / "missing.tum"), Error);
  EXPECT_THROW(read_trajectory(dir / "mav0"), Error);  // a folder without ground truth
}

}  // namespace
}  // namespace aploop::eval
