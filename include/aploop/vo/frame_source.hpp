#pragma once
// Where the pipeline's images come from: an EuRoC dataset, a folder of images
// with timestamps, or a live camera / video through cv::VideoCapture. Every
// source hands out 8-bit grey frames (colour is converted, 16-bit is scaled
// by 1/256, rounded) with an exact nanosecond stamp, so the pipeline has one input type.
// Images are decoded in next(), so a corrupt file is reported when reached,
// as aploop::Error naming the file (and the list line when there is one).

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>
#include <optional>
#include <string>
#include <vector>

#include "aploop/vo/dataset.hpp"

namespace aploop::vo {

struct Frame {
  std::int64_t stamp_ns = 0;  ///< Exact stamp [ns].
  double t = 0;               ///< ns_to_seconds(stamp_ns).
  cv::Mat grey;               ///< CV_8UC1.
  std::string name;           ///< File name, or "frame <k>" for live sources.
};

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  /// The next frame, or nullopt at the end. Throws Error on an unreadable frame.
  virtual std::optional<Frame> next() = 0;
  /// Number of frames when known in advance (for progress), else nullopt.
  [[nodiscard]] virtual std::optional<std::size_t> total() const { return std::nullopt; }
  /// What is being read, for messages ("EuRoC /data/x", "camera 0", ...).
  [[nodiscard]] virtual std::string describe() const = 0;
};

/// Converts any 1/3/4-channel 8- or 16-bit image to CV_8UC1 (colour through
/// cv::cvtColor from OpenCV's BGR(A) order, 16-bit scaled by 1/256). Throws
/// Error("<where>: ...") for other depths or channel counts, and for empty input.
cv::Mat to_grey8(const cv::Mat& image, const std::string& where);

/// Reads an image file with cv::imread and converts it with to_grey8; throws
/// Error("<where>: ...") if it is missing or cannot be decoded.
cv::Mat read_grey8(const std::filesystem::path& path, const std::string& where);

/// Frames of an EuRoC dataset in data.csv order (stamps as written; see
/// ImageList::order for duplicates and steps back).
class EurocFrameSource : public FrameSource {
 public:
  /// With `expected_size`, a frame of another size is an error (a calibration
  /// that does not belong to the images).
  explicit EurocFrameSource(const EurocDataset& dataset,
                            std::optional<cv::Size> expected_size = std::nullopt);
  std::optional<Frame> next() override;
  [[nodiscard]] std::optional<std::size_t> total() const override { return entries_.size(); }
  [[nodiscard]] std::string describe() const override;

 private:
  std::filesystem::path image_dir_, list_path_;
  std::vector<ImageEntry> entries_;
  std::optional<cv::Size> expected_size_;
  std::size_t index_ = 0;
};

/// Stamps of an image folder. Chosen in this order:
/// 1. data.csv beside the images: an EuRoC image list (names the files);
/// 2. times.txt beside the images: one stamp per line for the images in sorted
///    name order; an integer is nanoseconds (EuRoC, ORB-SLAM), a number with
///    '.' or an exponent is seconds (KITTI); counts must match;
/// 3. file names that are all integers (e.g. 1403636579763555584.png): ns;
/// 4. `rate_hz`: frame k at round(k * 1e9 / rate_hz) ns.
/// Otherwise the constructor throws. Images are *.png, *.jpg, *.jpeg, *.bmp,
/// *.pgm, *.ppm, *.tif, *.tiff (case-insensitive); names sort as plain text
/// (numeric names by value), so use zero-padded numbers.
struct ImageFolderOptions {
  std::optional<double> rate_hz;
};

enum class StampOrigin { data_csv, times_txt, file_names, rate };

/// Stamps parsed from times.txt (see ImageFolderOptions); exposed for fuzzing.
std::vector<std::int64_t> parse_times_txt(std::string_view text, const std::string& source);

class ImageFolderSource : public FrameSource {
 public:
  explicit ImageFolderSource(const std::filesystem::path& dir,
                             const ImageFolderOptions& options = {});
  std::optional<Frame> next() override;
  [[nodiscard]] std::optional<std::size_t> total() const override { return entries_.size(); }
  [[nodiscard]] std::string describe() const override;
  [[nodiscard]] StampOrigin stamp_origin() const { return origin_; }
  [[nodiscard]] const std::vector<ImageEntry>& entries() const { return entries_; }
  [[nodiscard]] const StampOrder& order() const { return order_; }

 private:
  std::filesystem::path dir_;
  std::vector<ImageEntry> entries_;  // line = 0 unless from data.csv / times.txt
  StampOrigin origin_ = StampOrigin::rate;
  StampOrder order_;
  std::string stamp_file_;  // for messages
  std::size_t index_ = 0;
};

/// Frames already in memory (a driver of your own, tests, benchmarks that
/// must not time decoding). rewind() replays them.
class MemoryFrameSource : public FrameSource {
 public:
  explicit MemoryFrameSource(std::vector<Frame> frames) : frames_(std::move(frames)) {}
  std::optional<Frame> next() override;
  [[nodiscard]] std::optional<std::size_t> total() const override { return frames_.size(); }
  [[nodiscard]] std::string describe() const override { return "memory"; }
  void rewind() { index_ = 0; }

 private:
  std::vector<Frame> frames_;
  std::size_t index_ = 0;
};

/// A live camera, video file or stream URL. `spec` is a device index ("0")
/// or anything cv::VideoCapture opens. Live devices and streams are stamped
/// with the wall clock at grab time (made monotonic through the steady
/// clock); video files with their position in the file (CAP_PROP_POS_MSEC)
/// when the backend reports one, so replaying a file is independent of
/// decoding speed. There is no ground truth. The end of the stream (or a
/// failed grab) ends the source.
class VideoCaptureSource : public FrameSource {
 public:
  explicit VideoCaptureSource(const std::string& spec);
  std::optional<Frame> next() override;
  [[nodiscard]] std::optional<std::size_t> total() const override;
  [[nodiscard]] std::string describe() const override;

 private:
  std::string spec_;
  bool is_file_ = false;
  cv::VideoCapture capture_;
  std::int64_t wall_start_ns_ = 0, steady_start_ns_ = 0, last_ns_ = -1;
  std::size_t count_ = 0;
};

}  // namespace aploop::vo
