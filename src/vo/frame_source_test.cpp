// Frame sources: stamps of image folders (names, times.txt, data.csv, rate),
// conversion to 8-bit grey, errors at read time, and a video file through
// cv::VideoCapture (the same path a live camera takes, minus the clock).
#include "aploop/vo/frame_source.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "aploop/core/error.hpp"
#include "aploop/core/testing/temp_dir.hpp"

namespace aploop::vo {
namespace {
namespace fs = std::filesystem;

void write_text(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

void image(const fs::path& p, int value = 100) {
  ASSERT_TRUE(cv::imwrite(p.string(), cv::Mat(4, 5, CV_8UC1, cv::Scalar(value))));
}

std::string error_of(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    return msg;
  }
  ADD_FAILURE() << "no aploop::Error";
  return {};
}

std::vector<std::int64_t> stamps_of(FrameSource& s) {
  std::vector<std::int64_t> out;
  while (auto f = s.next()) out.push_back(f->stamp_ns);
  return out;
}

TEST(ImageFolder, StampsFromNumericFileNamesSortedByValue) {
  const aploop::testing::TempDir tmp_names("vo-frames-names");
  const fs::path d = tmp_names.path();
  image(d / "1000000000.png");
  image(d / "999999999.png");
  image(d / "1403636579763555584.png");
  write_text(d / "notes.md", "not an image\n");
  ImageFolderSource s(d);
  EXPECT_EQ(s.stamp_origin(), StampOrigin::file_names);
  EXPECT_EQ(s.total(), 3u);
  const auto first = s.next();
  ASSERT_TRUE(first);
  EXPECT_EQ(first->name, "999999999.png");
  EXPECT_EQ(first->grey.type(), CV_8UC1);
  EXPECT_EQ(first->t, ns_to_seconds(999999999));
  EXPECT_EQ(stamps_of(s), (std::vector<std::int64_t>{1000000000, 1403636579763555584}));
}

TEST(ImageFolder, StampsFromTimesFile) {
  const aploop::testing::TempDir tmp_times("vo-frames-times");
  const fs::path d = tmp_times.path();
  image(d / "000000.png");
  image(d / "000001.png");
  image(d / "000002.png");
  // Seconds with more digits than a double keeps are still exact in ns.
  write_text(d / "times.txt", "# seconds\n1403636579.763555584\n1403636579.8135554565\n1.5e9\n");
  ImageFolderSource s(d);
  EXPECT_EQ(s.stamp_origin(), StampOrigin::times_txt);  // wins over the numeric names
  EXPECT_EQ(stamps_of(s), (std::vector<std::int64_t>{1403636579763555584, 1403636579813555457,
                                                     1500000000000000000}));
  write_text(d / "times.txt", "5\n10\n15\n");  // integers are nanoseconds
  ImageFolderSource ns(d);
  EXPECT_EQ(stamps_of(ns), (std::vector<std::int64_t>{5, 10, 15}));
  write_text(d / "times.txt", "0.0\n0.1\n");
  EXPECT_NE(
      error_of([&] { ImageFolderSource bad(d); }).find("times.txt: 2 timestamps for 3 images"),
      std::string::npos);
  write_text(d / "times.txt", "0.0\n0.1 extra\n0.2\n");
  EXPECT_NE(error_of([&] { ImageFolderSource bad(d); }).find("times.txt:2: expected one"),
            std::string::npos);
  write_text(d / "times.txt", "0.0\n-0.1\n0.2\n");
  EXPECT_NE(error_of([&] { ImageFolderSource bad(d); }).find("times.txt:2"), std::string::npos);
}

TEST(ImageFolder, StampsFromDataCsvBesideTheImages) {
  const aploop::testing::TempDir tmp_csv("vo-frames-csv");
  const fs::path d = tmp_csv.path();
  image(d / "b.png");
  image(d / "a.png");
  write_text(d / "data.csv", "#timestamp [ns],filename\n20,b.png\n10,a.png\n");
  ImageFolderSource s(d);
  EXPECT_EQ(s.stamp_origin(), StampOrigin::data_csv);
  EXPECT_EQ(s.order().decreasing, 1u);  // kept as listed, flagged
  const auto f = s.next();
  ASSERT_TRUE(f);
  EXPECT_EQ(f->name, "b.png");
  EXPECT_EQ(f->stamp_ns, 20);
  write_text(d / "data.csv", "#timestamp [ns],filename\n20,b.png\n30,c.png\n");
  const std::string msg = error_of([&] { ImageFolderSource bad(d); });
  EXPECT_NE(msg.find("data.csv:3"), std::string::npos) << msg;
  EXPECT_NE(msg.find("c.png"), std::string::npos) << msg;
}

TEST(ImageFolder, FallbackFrameRate) {
  const aploop::testing::TempDir tmp_rate("vo-frames-rate");
  const fs::path d = tmp_rate.path();
  image(d / "img_b.jpg");
  image(d / "img_a.PNG");
  image(d / "img_c.bmp");
  const std::string msg = error_of([&] { ImageFolderSource bad(d); });
  EXPECT_NE(msg.find("give a frame rate"), std::string::npos) << msg;
  ImageFolderSource s(d, {.rate_hz = 30.0});
  EXPECT_EQ(s.stamp_origin(), StampOrigin::rate);
  ASSERT_EQ(s.entries().size(), 3u);
  EXPECT_EQ(s.entries()[0].filename, "img_a.PNG");
  EXPECT_EQ(stamps_of(s), (std::vector<std::int64_t>{0, 33333333, 66666667}));
  EXPECT_NE(error_of([&] { ImageFolderSource bad(d, {.rate_hz = 0.0}); }).find("positive"),
            std::string::npos);
  EXPECT_NE(error_of([&] { ImageFolderSource bad(d / "missing"); }).find("no such image folder"),
            std::string::npos);
  const aploop::testing::TempDir tmp_empty("vo-frames-empty");
  const fs::path empty = tmp_empty.path();
  EXPECT_NE(
      error_of([&] { ImageFolderSource bad(empty, {.rate_hz = 10.0}); }).find("no image files"),
      std::string::npos);
}

TEST(ImageFolder, CorruptImageIsReportedWhenRead) {
  const aploop::testing::TempDir tmp_corrupt("vo-frames-corrupt");
  const fs::path d = tmp_corrupt.path();
  image(d / "100.png");
  write_text(d / "200.png", "\x89PNG\r\n\x1a\n truncated garbage");
  ImageFolderSource s(d);  // opening does not decode
  EXPECT_TRUE(s.next().has_value());
  const std::string msg = error_of([&] { s.next(); });
  EXPECT_NE(msg.find("200.png"), std::string::npos) << msg;
  EXPECT_NE(msg.find("cannot decode"), std::string::npos) << msg;
}

TEST(ToGrey8, ColourAnd16BitBecome8BitGrey) {
  cv::Mat bgr(2, 3, CV_8UC3, cv::Scalar(10, 20, 250));
  cv::Mat expected;
  cv::cvtColor(bgr, expected, cv::COLOR_BGR2GRAY);
  cv::Mat g = to_grey8(bgr, "t");
  ASSERT_EQ(g.type(), CV_8UC1);
  EXPECT_EQ(cv::norm(g, expected, cv::NORM_INF), 0);
  cv::Mat bgra(2, 3, CV_8UC4, cv::Scalar(10, 20, 250, 7));
  EXPECT_EQ(cv::norm(to_grey8(bgra, "t"), expected, cv::NORM_INF), 0);
  cv::Mat deep(2, 3, CV_16UC1, cv::Scalar(200 * 256));
  deep.at<std::uint16_t>(0, 0) = 65535;
  g = to_grey8(deep, "t");
  ASSERT_EQ(g.type(), CV_8UC1);
  EXPECT_EQ(g.at<std::uint8_t>(1, 1), 200);
  EXPECT_EQ(g.at<std::uint8_t>(0, 0), 255);
  // The result never aliases the input (capture buffers are reused).
  cv::Mat grey(2, 2, CV_8UC1, cv::Scalar(9));
  EXPECT_NE(to_grey8(grey, "t").data, grey.data);
  EXPECT_NE(error_of([] { to_grey8(cv::Mat(2, 2, CV_32FC1), "where"); }).find("where: unsupported"),
            std::string::npos);
  EXPECT_NE(error_of([] { to_grey8(cv::Mat(), "where"); }).find("where: empty"), std::string::npos);
  // A 16-bit PNG on disk goes through the same path.
  const aploop::testing::TempDir tmp_png16("vo-frames-png16");
  const fs::path d = tmp_png16.path();
  ASSERT_TRUE(cv::imwrite((d / "5.png").string(), deep));
  ImageFolderSource s(d);
  const auto f = s.next();
  ASSERT_TRUE(f);
  EXPECT_EQ(f->grey.at<std::uint8_t>(1, 1), 200);
}

TEST(VideoCapture, VideoFileFramesAreGreyWithIncreasingStamps) {
  const aploop::testing::TempDir tmp_video("vo-frames-video");
  const fs::path d = tmp_video.path();
  const fs::path file = d / "clip.avi";
  {
    cv::VideoWriter writer(file.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10.0,
                           cv::Size(32, 24), true);
    if (!writer.isOpened()) GTEST_SKIP() << "no MJPG writer in this OpenCV build";
    for (int k = 0; k < 5; ++k)
      writer.write(cv::Mat(24, 32, CV_8UC3, cv::Scalar(20 * k, 100, 200)));
  }
  VideoCaptureSource s(file.string());
  EXPECT_NE(s.describe().find("clip.avi"), std::string::npos);
  std::vector<std::int64_t> stamps;
  while (auto f = s.next()) {
    EXPECT_EQ(f->grey.type(), CV_8UC1);
    EXPECT_EQ(f->grey.size(), cv::Size(32, 24));
    stamps.push_back(f->stamp_ns);
  }
  ASSERT_EQ(stamps.size(), 5u);
  for (std::size_t k = 1; k < stamps.size(); ++k) EXPECT_GT(stamps[k], stamps[k - 1]);
  // Positions in the file at 10 Hz: 100 ms apart (to the backend's rounding).
  EXPECT_NEAR(static_cast<double>(stamps[4] - stamps[0]), 4e8, 2e6);
  if (s.total()) {
    EXPECT_EQ(*s.total(), 5u);
  }
}

TEST(VideoCapture, MissingFileIsAnError) {
  const std::string msg = error_of([] { VideoCaptureSource s("/no/such/clip.avi"); });
  EXPECT_NE(msg.find("/no/such/clip.avi"), std::string::npos) << msg;
}

}  // namespace
}  // namespace aploop::vo
