#include "aploop/eval/report.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "aploop/core/testing/temp_dir.hpp"
#include "eval_test_util.hpp"

namespace aploop::eval {
namespace {

// Pixels of the estimate's colour (red): the curve was drawn.
int red_pixels(const cv::Mat& img) {
  int red = 0;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      const auto p = img.at<cv::Vec3b>(y, x);
      red += p[2] > 180 && p[1] < 90 && p[0] < 90;
    }
  return red;
}

TEST(Report, WritesJsonMarkdownAndPlots) {
  namespace fs = std::filesystem;
  const Trajectory gt = testing::wavy_flight();
  Trajectory est = gt;
  for (std::size_t k = 0; k < est.size(); ++k) est.poses[k].translation().y() += 0.002 * k;
  const EvalResult r = evaluate(gt, est, {});
  const aploop::testing::TempDir dir("report");
  write_report_folder(r, dir.path());  // an empty folder may be replaced
  std::ifstream in(dir / "summary.json");
  const auto j = nlohmann::json::parse(in);
  for (const char* key :
       {"ate_rmse_m", "final_displacement_m", "path_length_m", "drift_percent", "scale"}) {
    ASSERT_TRUE(j.contains(key)) << key;
  }
  EXPECT_DOUBLE_EQ(j["ate_rmse_m"].get<double>(), r.ate_rmse_m);
  EXPECT_DOUBLE_EQ(j["path_length_m"].get<double>(), r.path_length_m);
  EXPECT_EQ(j["rpe"].size(), r.rpe.size());
  for (const char* png : {"top_view.png", "error_over_distance.png"}) {
    const cv::Mat img = cv::imread((dir / png).string());
    ASSERT_FALSE(img.empty()) << png;
    // Both curves were drawn: red (estimate) pixels exist.
    EXPECT_GT(red_pixels(img), 100) << png;
  }
  std::ifstream md(dir / "summary.md");
  const std::string text((std::istreambuf_iterator<char>(md)), {});
  EXPECT_NE(text.find("| ATE RMSE [m] |"), std::string::npos);
  EXPECT_NE(format_summary(r).find("ATE RMSE"), std::string::npos);
}

// Far from the origin the tick loop added a step that no longer changed the
// coordinate and never ended; the plot must finish and still show the curves.
TEST(Report, PlotsTrajectoriesFarFromTheOrigin) {
  for (const double offset : {1e9, 1e15, -3e17}) {
    Trajectory gt = testing::wavy_flight();
    for (auto& pose : gt.poses) pose.translation() += Eigen::Vector3d(offset, -offset, 0.0);
    Trajectory est = gt;
    for (std::size_t k = 0; k < est.size(); ++k) est.poses[k].translation().y() += 0.002 * k;
    EvalOptions o;
    o.alignment = Alignment::none;
    const EvalResult r = evaluate(gt, est, o);
    for (const cv::Mat& img : {plot_top_view(r), plot_error_over_distance(r)}) {
      ASSERT_FALSE(img.empty()) << offset;
      EXPECT_GT(red_pixels(img), 0) << "offset " << offset;
    }
  }
}

}  // namespace
}  // namespace aploop::eval
