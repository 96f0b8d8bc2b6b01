#pragma once
// Image files in one policy: which extensions count as images, one-line
// errors that name the file, no codec chatter on stderr, atomic writes.

#include <filesystem>
#include <opencv2/core/mat.hpp>
#include <vector>

#include "aploop/core/output.hpp"

namespace aploop {

/// True for the extensions aploop reads and writes as images (any case):
/// .png .jpg .jpeg .bmp .pgm .ppm .pnm .tif .tiff.
bool is_image_path(const std::filesystem::path& path);

/// Reads an image with cv::IMREAD_* `flags`. Throws Error naming the file when
/// it is missing, a folder, truncated (PNG and JPEG end markers are checked
/// before decoding) or not decodable. Codec warnings (libpng, libjpeg,
/// libtiff) never reach stderr.
cv::Mat read_image(const std::filesystem::path& path, int flags);

/// Decodes an image held in memory; `what` names it in errors.
cv::Mat decode_image(const std::vector<unsigned char>& bytes, int flags, const std::string& what);

/// Writes `image` atomically (the format from the extension); throws Error
/// naming the file when the extension is not an image or encoding fails.
void write_image(const std::filesystem::path& path, const cv::Mat& image,
                 const std::vector<int>& params = {}, const OutputRules& rules = {});

/// Writes `image` at `path` directly, for files inside a staged output
/// folder (StagedFolder) where atomicity comes from the folder.
void write_image_in_staged_folder(const std::filesystem::path& path, const cv::Mat& image,
                                  const std::vector<int>& params = {});

}  // namespace aploop
