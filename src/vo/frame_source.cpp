#include "aploop/vo/frame_source.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "aploop/core/csv.hpp"
#include "aploop/core/error.hpp"
#include "aploop/core/file_io.hpp"
#include "aploop/core/image_io.hpp"
#include "aploop/core/quiet_stderr.hpp"
#include "aploop/core/text.hpp"

namespace aploop::vo {
namespace fs = std::filesystem;
namespace {

std::string size_text(cv::Size s) {
  return std::to_string(s.width) + "x" + std::to_string(s.height);
}

bool all_digits(std::string_view s) {
  return !s.empty() && s.find_first_not_of("0123456789") == std::string_view::npos;
}

// Seconds written as decimal text, converted without going through a double
// when the form allows it ("123.456789012": digits '.' digits), so the
// nanoseconds are exact; other forms (exponents) go through a double.
std::int64_t seconds_text_to_ns(std::string_view cell, const std::string& where) {
  const std::size_t dot = cell.find('.');
  const std::string_view whole = cell.substr(0, dot);
  const std::string_view frac = dot == std::string_view::npos ? "" : cell.substr(dot + 1);
  if ((all_digits(whole) || (whole.empty() && !frac.empty())) &&
      (frac.empty() || all_digits(frac))) {
    const std::int64_t s = whole.empty() ? 0 : parse_stamp_ns(whole, where);
    require(s <= 9'000'000'000, where + ": time '" + std::string(cell) + "' s is out of range");
    std::int64_t ns = 0;
    for (std::size_t i = 0; i < 9; ++i) ns = ns * 10 + (i < frac.size() ? frac[i] - '0' : 0);
    if (frac.size() > 9 && frac[9] >= '5') ++ns;  // round the 10th digit
    return s * 1'000'000'000 + ns;
  }
  const double v = parse_csv_number(cell, where);
  require(v >= 0 && v < 9e9,
          where + ": time " + std::string(cell) + " s is negative or out of range");
  return std::llround(v * 1e9);
}

std::int64_t steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace

cv::Mat to_grey8(const cv::Mat& image, const std::string& where) {
  require(!image.empty(), where + ": empty image");
  require(image.depth() == CV_8U || image.depth() == CV_16U,
          where + ": unsupported pixel depth (need 8- or 16-bit integers)");
  cv::Mat grey;
  switch (image.channels()) {
    case 1:
      grey = image;
      break;
    case 3:
      cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
      break;
    case 4:
      cv::cvtColor(image, grey, cv::COLOR_BGRA2GRAY);
      break;
    default:
      throw Error(where + ": unsupported channel count " + std::to_string(image.channels()));
  }
  if (grey.depth() == CV_16U) {
    cv::Mat out;
    grey.convertTo(out, CV_8U, 1.0 / 256.0);  // keep the top 8 bits (rounded)
    return out;
  }
  // Never hand out a view of the caller's (or the capture's reused) buffer.
  return grey.data == image.data ? grey.clone() : grey;
}

cv::Mat read_grey8(const fs::path& path, const std::string& where) {
  std::error_code ec;
  require(fs::is_regular_file(path, ec),
          [&] { return where + ": image file " + path.string() + " is missing"; });
  cv::Mat image;
  try {
    image = read_image(path, cv::IMREAD_UNCHANGED);
  } catch (const Error& e) {
    // read_image names the file; `where` adds the list line that named it.
    throw Error(where + ": " + e.what());
  }
  return to_grey8(image, where + ": " + path.string());
}

// ---------------------------------------------------------------- EuRoC ----

EurocFrameSource::EurocFrameSource(const EurocDataset& dataset,
                                   std::optional<cv::Size> expected_size)
    : image_dir_(dataset.image_dir),
      list_path_(dataset.image_list_path),
      entries_(dataset.images.entries),
      expected_size_(expected_size) {}

std::optional<Frame> EurocFrameSource::next() {
  if (index_ >= entries_.size()) return std::nullopt;
  const ImageEntry& e = entries_[index_++];
  const std::string where = at_line(list_path_.string(), e.line);
  Frame f;
  f.stamp_ns = e.stamp_ns;
  f.t = e.t;
  f.name = e.filename;
  f.grey = read_grey8(image_dir_ / e.filename, where);
  if (expected_size_) {
    require(f.grey.size() == *expected_size_,
            where + ": image " + e.filename + " is " + size_text(f.grey.size()) +
                " but the calibration is " + size_text(*expected_size_));
  }
  return f;
}

std::string EurocFrameSource::describe() const { return "EuRoC " + list_path_.string(); }

std::optional<Frame> MemoryFrameSource::next() {
  if (index_ >= frames_.size()) return std::nullopt;
  return frames_[index_++];
}

// --------------------------------------------------------- image folder ----

std::vector<std::int64_t> parse_times_txt(std::string_view text, const std::string& source) {
  std::vector<std::int64_t> out;
  std::size_t pos = 0, line_no = 0;
  while (pos < text.size()) {
    std::size_t nl = text.find('\n', pos);
    if (nl == std::string_view::npos) nl = text.size();
    const std::string_view line = trim_blanks(text.substr(pos, nl - pos));
    pos = nl + 1;
    ++line_no;
    const std::string where = at_line(source, line_no);
    require(line.find('\0') == std::string_view::npos,
            where + ": binary data (NUL byte), not a times file");
    if (line.empty() || line.front() == '#') continue;
    require(line.find_first_of(" \t,") == std::string_view::npos,
            where + ": expected one timestamp per line");
    out.push_back(all_digits(line) ? parse_stamp_ns(line, where) : seconds_text_to_ns(line, where));
  }
  return out;
}

ImageFolderSource::ImageFolderSource(const fs::path& dir, const ImageFolderOptions& options)
    : dir_(dir) {
  std::error_code ec;
  require(fs::is_directory(dir, ec), dir.string() + ": no such image folder");
  if (options.rate_hz) {
    require(std::isfinite(*options.rate_hz) && *options.rate_hz > 0,
            dir.string() + ": frame rate must be positive, got " + format_number(*options.rate_hz));
  }
  const fs::path csv = dir / "data.csv";
  if (fs::is_regular_file(csv, ec)) {
    origin_ = StampOrigin::data_csv;
    stamp_file_ = csv.string();
    ImageList list = parse_euroc_image_list(read_text_file(csv), stamp_file_);
    require(!list.entries.empty(), stamp_file_ + ": no images listed");
    for (const auto& e : list.entries) {
      require(fs::is_regular_file(dir / e.filename, ec),
              at_line(stamp_file_, e.line) + ": image file " + (dir / e.filename).string() +
                  " does not exist");
    }
    entries_ = std::move(list.entries);
    order_ = list.order;
    return;
  }

  std::vector<fs::path> files;
  for (const auto& item : fs::directory_iterator(dir, ec)) {
    if (item.is_regular_file(ec) && is_image_path(item.path())) files.push_back(item.path());
  }
  require(!ec, dir.string() + ": cannot list folder (" + ec.message() + ")");
  require(!files.empty(), dir.string() + ": no image files (png, jpg, bmp, pgm, ppm, tif)");
  const bool numeric = std::all_of(files.begin(), files.end(),
                                   [](const fs::path& p) { return all_digits(p.stem().string()); });
  if (numeric) {
    // By value, so 999.png comes before 1000.png; names are the stamps only
    // when no times file says otherwise.
    std::sort(files.begin(), files.end(), [](const fs::path& a, const fs::path& b) {
      const std::string sa = a.stem().string(), sb = b.stem().string();
      const std::size_t za = sa.find_first_not_of('0'), zb = sb.find_first_not_of('0');
      const std::string_view va = za == std::string::npos ? "" : std::string_view(sa).substr(za);
      const std::string_view vb = zb == std::string::npos ? "" : std::string_view(sb).substr(zb);
      if (va.size() != vb.size()) return va.size() < vb.size();
      if (va != vb) return va < vb;
      return a.filename() < b.filename();
    });
  } else {
    std::sort(files.begin(), files.end());
  }

  std::vector<std::int64_t> stamps;
  std::vector<std::size_t> lines(files.size(), 0);
  const fs::path times = dir / "times.txt";
  if (fs::is_regular_file(times, ec)) {
    origin_ = StampOrigin::times_txt;
    stamp_file_ = times.string();
    stamps = parse_times_txt(read_text_file(times), stamp_file_);
    require(stamps.size() == files.size(), stamp_file_ + ": " + std::to_string(stamps.size()) +
                                               " timestamps for " + std::to_string(files.size()) +
                                               " images");
  } else if (numeric) {
    origin_ = StampOrigin::file_names;
    for (const auto& f : files) stamps.push_back(parse_stamp_ns(f.stem().string(), f.string()));
  } else {
    require(options.rate_hz.has_value(),
            dir.string() +
                ": no data.csv or times.txt and the file names are not nanosecond stamps "
                "(give a frame rate)");
    origin_ = StampOrigin::rate;
    for (std::size_t k = 0; k < files.size(); ++k) {
      stamps.push_back(std::llround(static_cast<double>(k) * 1e9 / *options.rate_hz));
    }
  }
  for (std::size_t k = 0; k < files.size(); ++k) {
    ImageEntry e;
    e.stamp_ns = stamps[k];
    e.t = ns_to_seconds(e.stamp_ns);
    e.filename = files[k].filename().string();
    if (k > 0) order_.add(entries_.back().stamp_ns, e.stamp_ns, k + 1);
    entries_.push_back(std::move(e));
  }
}

std::optional<Frame> ImageFolderSource::next() {
  if (index_ >= entries_.size()) return std::nullopt;
  const ImageEntry& e = entries_[index_++];
  Frame f;
  f.stamp_ns = e.stamp_ns;
  f.t = e.t;
  f.name = e.filename;
  const std::string where =
      e.line > 0 ? at_line(stamp_file_, e.line) : (dir_ / e.filename).string();
  f.grey = read_grey8(dir_ / e.filename, where);
  return f;
}

std::string ImageFolderSource::describe() const { return "image folder " + dir_.string(); }

// -------------------------------------------------------- VideoCapture ----

VideoCaptureSource::VideoCaptureSource(const std::string& spec) : spec_(spec) {
  require(!spec.empty(), "camera: empty device, file or URL");
  const bool index = all_digits(spec) && spec.size() < 4;
  if (!index) {
    std::error_code ec;
    is_file_ = fs::is_regular_file(spec, ec);
    // A device node (/dev/video0) exists without being a regular file.
    require(is_file_ || fs::exists(spec, ec) || spec.find("://") != std::string::npos,
            [&] { return spec + ": no such video file or device"; });
  }
  bool opened = false;
  std::string reason;
  {
    // FFmpeg, GStreamer and V4L2 print their own lines on a file they cannot
    // decode, a missing device or a refused URL; the error below is the one line.
    const QuietStderr quiet;
    try {
      opened = index ? capture_.open(std::stoi(spec)) : capture_.open(spec);
      opened = opened && capture_.isOpened();
    } catch (const cv::Exception& e) {
      reason = e.err;
    }
  }
  require(opened, [&] {
    return "camera '" + spec + "': cannot open" + (reason.empty() ? "" : " (" + reason + ")") +
           (is_file_ ? " (not a video OpenCV can decode)" : "");
  });
  wall_start_ns_ = std::chrono::duration_cast<std::chrono::nanoseconds>(
                       std::chrono::system_clock::now().time_since_epoch())
                       .count();
  steady_start_ns_ = steady_ns();
}

std::optional<Frame> VideoCaptureSource::next() {
  cv::Mat image;
  try {
    const QuietStderr quiet;  // decoder warnings on a damaged stream
    if (!capture_.read(image) || image.empty()) return std::nullopt;
  } catch (const cv::Exception&) {
    return std::nullopt;  // a broken stream ends like a closed one
  }
  Frame f;
  std::int64_t stamp = wall_start_ns_ + (steady_ns() - steady_start_ns_);
  if (is_file_) {
    const double ms = capture_.get(cv::CAP_PROP_POS_MSEC);
    const double fps = capture_.get(cv::CAP_PROP_FPS);
    const std::int64_t from_file = std::isfinite(ms) && ms >= 0 ? std::llround(ms * 1e6) : -1;
    if (from_file > last_ns_) {
      stamp = from_file;
    } else {  // backend without positions: step by the nominal frame period
      const double period = std::isfinite(fps) && fps > 0 ? 1e9 / fps : 1e9 / 30.0;
      stamp = last_ns_ < 0 ? 0 : last_ns_ + std::llround(period);
    }
  } else if (stamp <= last_ns_) {
    stamp = last_ns_ + 1;  // two grabs within one clock tick
  }
  last_ns_ = stamp;
  f.stamp_ns = stamp;
  f.t = ns_to_seconds(stamp);
  f.name = "frame " + std::to_string(count_++);
  f.grey = to_grey8(image, "camera '" + spec_ + "', " + f.name);
  return f;
}

std::optional<std::size_t> VideoCaptureSource::total() const {
  if (!is_file_) return std::nullopt;
  const double n = capture_.get(cv::CAP_PROP_FRAME_COUNT);
  if (!std::isfinite(n) || n <= 0) return std::nullopt;
  return static_cast<std::size_t>(n);
}

std::string VideoCaptureSource::describe() const { return "camera " + spec_; }

}  // namespace aploop::vo
