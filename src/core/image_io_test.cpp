#include "aploop/core/image_io.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "aploop/core/error.hpp"
#include "aploop/core/file_io.hpp"
#include "aploop/core/testing/temp_dir.hpp"

namespace aploop {
namespace {
namespace fs = std::filesystem;

TEST(ImageIo, OneExtensionPolicy) {
  for (const char* p : {"a.png", "A.PNG", "b.jpg", "c.JPEG", "d.tif", "e.tiff", "f.bmp", "g.pgm"})
    EXPECT_TRUE(is_image_path(p)) << p;
  for (const char* p : {"a.txt", "png", "b.avi", "c"}) EXPECT_FALSE(is_image_path(p)) << p;
}

TEST(ImageIo, WritesReadsAndRefusesBrokenFiles) {
  const testing::TempDir dir("image-io");
  cv::Mat img(20, 30, CV_8UC1, cv::Scalar(7));
  write_image(dir / "a.png", img);
  const cv::Mat back = read_image(dir / "a.png", cv::IMREAD_UNCHANGED);
  ASSERT_EQ(back.size(), img.size());
  EXPECT_EQ(cv::norm(back, img, cv::NORM_INF), 0.0);
  EXPECT_THROW(write_image(dir / "a.txt", img), Error);

  // A truncated PNG and a truncated JPEG are refused, not half decoded.
  write_image(dir / "b.jpg", img);
  for (const char* name : {"a.png", "b.jpg"}) {
    auto bytes = read_binary_file(dir / name);
    bytes.resize(bytes.size() / 2);
    std::ofstream(dir / (std::string("cut_") + name), std::ios::binary)
        .write(reinterpret_cast<const char*>(bytes.data()), static_cast<long>(bytes.size()));
    try {
      (void)read_image(dir / (std::string("cut_") + name), cv::IMREAD_UNCHANGED);
      FAIL() << name;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
    }
  }
  std::ofstream(dir / "junk.png") << "not an image at all";
  EXPECT_THROW((void)read_image(dir / "junk.png", cv::IMREAD_UNCHANGED), Error);
  std::ofstream(dir / "empty.png");
  EXPECT_THROW((void)read_image(dir / "empty.png", cv::IMREAD_UNCHANGED), Error);
  EXPECT_THROW((void)read_image(dir / "missing.png", cv::IMREAD_UNCHANGED), Error);
}

}  // namespace
}  // namespace aploop
