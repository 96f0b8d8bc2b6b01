#include "aploop/core/image_io.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <opencv2/core/utils/logger.hpp>
#include <opencv2/imgcodecs.hpp>

#include "aploop/core/error.hpp"
#include "aploop/core/file_io.hpp"
#include "aploop/core/quiet_stderr.hpp"

namespace aploop {
namespace fs = std::filesystem;

namespace {

std::string lower_extension(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

bool ends_with(const std::vector<unsigned char>& bytes, std::span<const unsigned char> tail) {
  return bytes.size() >= tail.size() &&
         std::equal(tail.begin(), tail.end(), bytes.end() - static_cast<long>(tail.size()));
}

// A truncated PNG or JPEG decodes partially with a warning; refuse it whole.
void check_complete(const std::vector<unsigned char>& bytes, const std::string& what) {
  static constexpr std::array<unsigned char, 8> kPngSignature = {0x89, 'P',  'N',  'G',
                                                                 '\r', '\n', 0x1A, '\n'};
  static constexpr std::array<unsigned char, 8> kPngEnd = {'I',  'E',  'N',  'D',
                                                           0xAE, 0x42, 0x60, 0x82};
  static constexpr std::array<unsigned char, 2> kJpegEnd = {0xFF, 0xD9};
  if (bytes.size() >= 8 && std::equal(kPngSignature.begin(), kPngSignature.end(), bytes.begin())) {
    require(ends_with(bytes, kPngEnd), [&] { return what + ": cannot decode (truncated PNG)"; });
  } else if (bytes.size() >= 3 && bytes[0] == 0xFF && bytes[1] == 0xD8 && bytes[2] == 0xFF) {
    // Some writers pad after EOI; look for it near the end.
    const std::size_t from = bytes.size() > 64 ? bytes.size() - 64 : 0;
    bool found = false;
    for (std::size_t i = from; i + 1 < bytes.size(); ++i) {
      if (bytes[i] == kJpegEnd[0] && bytes[i + 1] == kJpegEnd[1]) found = true;
    }
    require(found, [&] { return what + ": cannot decode (truncated JPEG)"; });
  }
}

}  // namespace

bool is_image_path(const fs::path& path) {
  static constexpr std::array<const char*, 9> kExtensions = {
      ".png", ".jpg", ".jpeg", ".bmp", ".pgm", ".ppm", ".pnm", ".tif", ".tiff"};
  const std::string ext = lower_extension(path);
  return std::any_of(kExtensions.begin(), kExtensions.end(),
                     [&](const char* e) { return ext == e; });
}

cv::Mat decode_image(const std::vector<unsigned char>& bytes, int flags, const std::string& what) {
  require(!bytes.empty(), [&] { return what + ": empty file, not an image"; });
  check_complete(bytes, what);
  cv::Mat image;
  try {
    const QuietStderr quiet;
    image = cv::imdecode(bytes, flags);
  } catch (const cv::Exception&) {
    image.release();  // reported below as undecodable
  }
  require(!image.empty(), [&] { return what + ": cannot decode (corrupt or not an image)"; });
  return image;
}

cv::Mat read_image(const fs::path& path, int flags) {
  return decode_image(read_binary_file(path), flags, path.string());
}

void write_image_in_staged_folder(const fs::path& path, const cv::Mat& image,
                                  const std::vector<int>& params) {
  require(is_image_path(path),
          [&] { return path.string() + ": not an image file name (use .png, .tiff, ...)"; });
  require(!image.empty(), [&] { return path.string() + ": no image to write"; });
  bool ok = false;
  try {
    const QuietStderr quiet;
    ok = cv::imwrite(path.string(), image, params);
  } catch (const cv::Exception& e) {
    throw Error(path.string() + ": cannot write image (" + e.err + ")");
  }
  require(ok, [&] { return path.string() + ": cannot write image"; });
}

void write_image(const fs::path& path, const cv::Mat& image, const std::vector<int>& params,
                 const OutputRules& rules) {
  require(is_image_path(path),
          [&] { return path.string() + ": not an image file name (use .png, .tiff, ...)"; });
  write_atomically(
      path, [&](const fs::path& tmp) { write_image_in_staged_folder(tmp, image, params); }, rules);
}

}  // namespace aploop
