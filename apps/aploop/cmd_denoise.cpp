// aploop denoise image|signal|stream: the EPF on images, CSV sensor logs and
// live CSV streams. Parsing and wiring only; the filter is aploop::epf.
#include <algorithm>
#include <cmath>
#include <deque>
#include <filesystem>
#include <functional>
#include <iostream>
#include <limits>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "aploop/core/csv.hpp"
#include "aploop/core/error.hpp"
#include "aploop/core/image_io.hpp"
#include "aploop/core/output.hpp"
#include "aploop/core/progress.hpp"
#include "aploop/epf/image.hpp"
#include "aploop/epf/noise_model.hpp"
#include "aploop/epf/signal.hpp"
#include "aploop/epf/stream.hpp"
#include "command.hpp"

namespace aploop::cli::cmd_denoise {
namespace {
namespace fs = std::filesystem;

/// Options shared by the three subcommands, as typed by the user.
struct FilterArgs {
  std::string window;
  double tau = std::numeric_limits<double>::quiet_NaN();
  std::string mode = "default";
  double smooth_sigma = 0.3;
  int smooth_kernel = 5;
  double noise_sigma = std::numeric_limits<double>::quiet_NaN();
  std::string update = "noise-and-neither";
  int threads = 0;
  bool quiet = false;
  bool overwrite = false;             // images: replace an output folder aploop wrote
  CLI::Option* tau_option = nullptr;  // to tell "--tau nan" from "not given"
};

void add_filter_options(CLI::App& app, FilterArgs& a) {
  app.add_option(
      "--window,-w", a.window,
      "window size: K, or KxL (rows x columns) for images; default: 3x3 for images, 11 for "
      "signals (reference mode: 10x10 and 11)");
  a.tau_option =
      app.add_option("--tau,-t", a.tau,
                     "threshold tau in sample units; default: automatic (4.5 x noise sigma), "
                     "reference mode 10");
  app.add_option("--mode,-m", a.mode,
                 "default (the improved EPF) or reference (the thesis's algorithm)")
      ->check(CLI::IsMember({"default", "reference"}));
  app.add_option("--sigma", a.smooth_sigma,
                 "reference mode: sigma of the Gaussian pre-smoothing (0.3)");
  app.add_option("--kernel", a.smooth_kernel,
                 "reference mode: odd size of the Gaussian pre-smoothing (5)");
  app.add_option("--update", a.update, "reference mode: which classes are updated")
      ->check(CLI::IsMember({"noise-and-neither", "noise"}));
  app.add_option("--noise-sigma", a.noise_sigma,
                 "known noise sigma of the data (sample units); default: estimated from the data");
  app.add_option("--threads", a.threads, "worker threads (0 = all cores)");
  app.add_flag("--quiet,-q", a.quiet, "print nothing but errors");
}

std::vector<int> parse_window(const std::string& text) {
  if (text.empty()) return {};
  std::vector<int> sizes;
  std::stringstream ss(text);
  std::string part;
  while (std::getline(ss, part, 'x')) {
    try {
      std::size_t used = 0;
      const int k = std::stoi(part, &used);
      if (used != part.size()) throw std::invalid_argument(part);
      sizes.push_back(k);
    } catch (const std::exception&) {
      throw Error("--window: '" + text + "' is not K or KxL with whole numbers");
    }
  }
  if (sizes.empty() || sizes.size() > 3) throw Error("--window: '" + text + "' is not K or KxL");
  for (int k : sizes) {
    if (k < 1) throw Error("--window: size " + std::to_string(k) + " < 1");
  }
  return sizes;
}

epf::Options to_options(const FilterArgs& a) {
  epf::Options o;
  o.mode = a.mode == "reference" ? epf::Mode::kReference : epf::Mode::kImproved;
  o.window = parse_window(a.window);
  if (a.tau_option && a.tau_option->count() > 0 && !(a.tau >= 0 && std::isfinite(a.tau))) {
    throw Error("--tau: must be >= 0 and finite, got " + a.tau_option->as<std::string>());
  }
  o.tau = a.tau;
  o.smooth_sigma = a.smooth_sigma;
  o.smooth_kernel = a.smooth_kernel;
  o.noise_sigma = a.noise_sigma;
  o.update = a.update == "noise" ? epf::ReferenceUpdate::kNoiseOnly
                                 : epf::ReferenceUpdate::kNoiseAndNeither;
  o.threads = a.threads;
  return o;
}

// Filters `image` (read from `in`, which errors name) and hands the result to `write`.
epf::Summary denoise_to(const fs::path& in, const cv::Mat& image, const epf::Options& o,
                        const std::function<void(const cv::Mat&)>& write) {
  epf::Summary s;
  cv::Mat result;
  try {
    result = epf::denoise_image(image, o, &s);
  } catch (const Error& e) {
    throw Error(in.string() + ": " + e.what());
  }
  write(result);
  return s;
}

void run_folder(const fs::path& in, const fs::path& out, const epf::Options& o,
                const FilterArgs& args) {
  std::vector<fs::path> files;
  std::error_code ec;
  for (fs::directory_iterator it(in, ec), end; !ec && it != end; it.increment(ec)) {
    if (it->is_regular_file(ec) && is_image_path(it->path())) files.push_back(it->path());
  }
  if (ec) throw Error(in.string() + ": cannot list the folder: " + ec.message());
  std::sort(files.begin(), files.end());
  if (files.empty()) throw Error(in.string() + ": no image files in the folder");
  if (fs::exists(out, ec) && !fs::is_directory(out, ec)) {
    throw Error(out.string() + ": input is a folder, so the output must be a folder");
  }
  // All images or none: the folder appears only when every image is done, so
  // one corrupt image leaves no half-filled output behind.
  StagedFolder staged(out, OutputRules{{in}, args.overwrite});
  Progress progress("denoise", files.size(), args.quiet);
  for (const auto& f : files) {
    const cv::Mat image = read_image(f, cv::IMREAD_UNCHANGED);
    (void)denoise_to(f, image, o, [&](const cv::Mat& result) {
      write_image_in_staged_folder(staged.path() / f.filename(), result);
    });
    progress.advance();
  }
  staged.commit();
  progress.finish();
  if (!args.quiet) std::cerr << "wrote " << files.size() << " images to " << out.string() << "\n";
}

void run_image(const std::string& in_arg, const std::string& out_arg, const std::string& reference,
               const FilterArgs& args) {
  const epf::Options o = to_options(args);
  const fs::path in(in_arg);
  const fs::path out(out_arg);
  std::error_code ec;
  if (fs::is_directory(in, ec)) {
    if (!reference.empty()) throw Error("--reference: compares one image, not a folder");
    run_folder(in, out, o, args);
    return;
  }
  OutputRules rules{{in}, args.overwrite};
  if (!reference.empty()) rules.inputs.emplace_back(reference);
  // Every check before the first byte is written: the output, the input and
  // the reference (size and type) are all refused up front.
  check_output_file(out, rules);
  require(is_image_path(out),
          [&] { return out.string() + ": not an image file name (use .png, .tiff, ...)"; });
  const cv::Mat noisy = read_image(in, cv::IMREAD_UNCHANGED);
  cv::Mat clean;
  if (!reference.empty()) {
    clean = read_image(reference, cv::IMREAD_UNCHANGED);
    require(clean.size == noisy.size && clean.type() == noisy.type(), [&] {
      return reference + ": differs in size or type from " + in.string() + " (" +
             std::to_string(clean.cols) + "x" + std::to_string(clean.rows) + "x" +
             std::to_string(clean.channels()) + " vs " + std::to_string(noisy.cols) + "x" +
             std::to_string(noisy.rows) + "x" + std::to_string(noisy.channels()) + ")";
    });
  }
  const epf::Summary s =
      denoise_to(in, noisy, o, [&](const cv::Mat& result) { write_image(out, result, {}, rules); });
  if (!args.quiet) std::cerr << out.string() << ": " << s.brief() << "\n";
  if (!reference.empty()) {
    // What is on disk, so a lossy output format counts.
    const cv::Mat result = read_image(out, cv::IMREAD_UNCHANGED);
    std::cout << "PSNR against " << reference << ": input " << epf::psnr(clean, noisy)
              << " dB, output " << epf::psnr(clean, result) << " dB\n";
  }
}

/// True for an integer cell that a double cannot hold exactly (beyond 2^53,
/// such as EuRoC's 19-digit nanosecond timestamps): filtering it as a float
/// would alter it.
bool wide_integer(std::string_view cell) {
  if (!cell.empty() && (cell[0] == '-' || cell[0] == '+')) cell.remove_prefix(1);
  if (cell.empty() || cell.find_first_not_of("0123456789") != std::string_view::npos) return false;
  while (cell.size() > 1 && cell[0] == '0') cell.remove_prefix(1);
  constexpr std::string_view kTwoTo53 = "9007199254740992";
  return cell.size() > kTwoTo53.size() || (cell.size() == kTwoTo53.size() && cell > kTwoTo53);
}

/// The first data row (0-based) of column `c` holding a wide integer, if any.
std::optional<std::size_t> first_wide_integer(const CsvTable& t, std::size_t c) {
  for (std::size_t r = 0; r < t.rows(); ++r) {
    if (wide_integer(t.raw[r][c])) return r;
  }
  return std::nullopt;
}

std::string column_label(const CsvTable& t, std::size_t c) {
  return "column " + std::to_string(c + 1) +
         (c < t.header.size() && !t.header[c].empty() ? " ('" + t.header[c] + "')" : "");
}

/// The filter works in float: a value beyond its range would become Inf.
template <class Where>
void check_float_range(double v, std::string_view text, Where&& where) {
  require(std::abs(v) <= static_cast<double>(std::numeric_limits<float>::max()), [&] {
    return where() + ": " + printable(text) + " is beyond the filter's float range (|x| <= 3.4e38)";
  });
}

/// Columns to filter: the user's list, or every column except a leading
/// time/timestamp column and columns of integers too wide for a double
/// (timestamps elsewhere), which are passed through unchanged. A listed
/// column of wide integers is refused: filtering would alter it.
std::vector<std::size_t> filtered_columns(const CsvTable& t, const std::string& list,
                                          const std::string& source) {
  std::vector<std::size_t> cols;
  if (!list.empty()) {
    std::stringstream ss(list);
    std::string name;
    while (std::getline(ss, name, ',')) {
      const std::size_t c = t.column_index(name, source);
      if (const auto r = first_wide_integer(t, c)) {
        throw Error(source + ":" + std::to_string(t.line_of_row[*r]) + ": " + column_label(t, c) +
                    " holds the integer " + t.raw[*r][c] +
                    ", which a filter would alter (beyond double precision: a timestamp?); leave "
                    "it out of --columns");
      }
      cols.push_back(c);
    }
    return cols;
  }
  for (std::size_t c = 0; c < t.cols(); ++c) {
    std::string name = c < t.header.size() ? t.header[c] : "";
    std::transform(name.begin(), name.end(), name.begin(),
                   [](unsigned char ch) { return std::tolower(ch); });
    if (c == 0 && name.find("time") != std::string::npos) continue;
    if (first_wide_integer(t, c)) continue;  // kept exact, like a leading timestamp
    cols.push_back(c);
  }
  return cols;
}

void run_signal(const std::string& in, const std::string& out, const std::string& columns,
                const FilterArgs& args) {
  const epf::Options o = to_options(args);
  const CsvTable t = read_csv(in);
  if (t.rows() == 0) throw Error(in + ": no data rows");
  const auto cols = filtered_columns(t, columns, in);
  if (cols.empty()) throw Error(in + ": no column to filter");
  std::vector<std::vector<double>> channels;
  for (auto c : cols) {
    for (std::size_t r = 0; r < t.rows(); ++r) {
      check_float_range(t.columns[c][r], t.raw[r][c], [&] {
        return in + ":" + std::to_string(t.line_of_row[r]) + ": " + column_label(t, c);
      });
    }
    channels.push_back(t.columns[c]);
  }
  epf::Summary s;
  std::vector<std::vector<double>> filtered;
  try {
    filtered = epf::denoise_signal(channels, o, &s);
  } catch (const Error& e) {
    throw Error(in + ": " + e.what());
  }
  std::string text;
  if (!t.header.empty()) text += t.header_line + "\n";
  for (std::size_t r = 0; r < t.rows(); ++r) {
    std::vector<std::string> cells = t.raw[r];
    for (std::size_t k = 0; k < cols.size(); ++k)
      cells[cols[k]] = format_number(static_cast<float>(filtered[k][r]));
    for (std::size_t c = 0; c < cells.size(); ++c) text += (c ? "," : "") + cells[c];
    text += "\n";
  }
  write_text_atomically(out, text, OutputRules{{in}, false});
  if (!args.quiet)
    std::cerr << out << ": " << t.rows() << " rows, " << cols.size() << " columns filtered; "
              << s.brief() << "\n";
}

void run_stream(const std::string& columns, const FilterArgs& args) {
  epf::Options o = to_options(args);
  if (o.mode == epf::Mode::kImproved && std::isnan(o.tau) && std::isnan(o.noise_sigma)) {
    throw Error(
        "stream: give --noise-sigma (the sensor's noise level) or --tau; a stream cannot be "
        "looked at in advance to estimate it");
  }
  std::string line;
  std::size_t line_no = 0;
  std::vector<std::size_t> cols;
  std::unique_ptr<epf::StreamFilter> filter;
  std::deque<std::vector<std::string>> pending;  // raw rows waiting for their filtered values
  std::size_t expected = 0;
  auto emit = [&](const std::vector<float>& values) {
    auto cells = pending.front();
    pending.pop_front();
    for (std::size_t k = 0; k < cols.size(); ++k) cells[cols[k]] = format_number(values[k]);
    for (std::size_t c = 0; c < cells.size(); ++c) std::cout << (c ? "," : "") << cells[c];
    std::cout << "\n";
  };
  CsvTable layout;  // header (if any) to resolve --columns
  while (std::getline(std::cin, line)) {
    ++line_no;
    const std::string where = "stdin:" + std::to_string(line_no);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || (line[0] == '#' && line_no > 1)) continue;
    auto split = split_csv_line(line);
    if (!filter) {
      // First line: a header (kept) or the first sample.
      bool header = line[0] == '#';
      for (auto cell : split) header = header || !is_csv_number(cell);
      if (header) {
        layout = parse_csv(line + "\n", "stdin");
        std::cout << line << "\n";
        expected = split.size();
        cols = filtered_columns(layout, columns, "stdin");
        if (cols.empty()) throw Error("stdin: no column to filter");
        filter = std::make_unique<epf::StreamFilter>(static_cast<int>(cols.size()), o);
        continue;
      }
      layout.columns.resize(split.size());
      expected = split.size();
      cols = filtered_columns(layout, columns, "stdin");
      filter = std::make_unique<epf::StreamFilter>(static_cast<int>(cols.size()), o);
    }
    if (split.size() != expected) {
      throw Error(where + ": ragged row: " + std::to_string(split.size()) + " cells, expected " +
                  std::to_string(expected));
    }
    std::vector<std::string> raw;
    for (std::size_t c = 0; c < split.size(); ++c) {
      (void)parse_csv_number(split[c],
                             where + ": column " + std::to_string(c + 1));  // every cell is checked
      raw.emplace_back(split[c]);
    }
    std::vector<float> ordered;  // the filtered columns, in the order of `cols`
    for (auto c : cols) {
      require(!wide_integer(split[c]), [&] {
        return where + ": column " + std::to_string(c + 1) + " holds the integer " +
               std::string(split[c]) +
               ", which a filter would alter (beyond double precision: a timestamp?); choose "
               "the columns with --columns";
      });
      const double v = parse_csv_number(split[c], where);
      check_float_range(v, split[c], [&] { return where + ": column " + std::to_string(c + 1); });
      ordered.push_back(static_cast<float>(v));
    }
    pending.push_back(std::move(raw));
    if (auto out = filter->push(ordered)) emit(*out);
  }
  if (filter) {
    for (const auto& out : filter->flush()) emit(out);
  }
  std::cout.flush();
}

void setup(CLI::App& app, Context& /*ctx*/) {
  auto* denoise = app.add_subcommand(
      "denoise", "Edge-preserving denoising (EPF) of images, signals and streams");
  denoise->require_subcommand(1);
  denoise->footer(
      "Examples:\n"
      "  aploop denoise image noisy.png clean.png\n"
      "  aploop denoise signal imu.csv imu_filtered.csv --columns gx,gy,gz\n"
      "  aploop denoise stream --noise-sigma 0.02 < imu.csv > filtered.csv");

  static FilterArgs image_args, signal_args, stream_args;
  static std::string image_reference;
  static std::string image_in, image_out, signal_in, signal_out, signal_columns, stream_columns;

  auto* image = denoise->add_subcommand(
      "image", "Denoise an image (any format OpenCV reads) or a folder of images");
  image->add_option("IN", image_in, "input image, or a folder of images")->required();
  image->add_option("OUT", image_out, "output image (format from the extension), or a folder")
      ->required();
  image->add_option("--reference", image_reference,
                    "clean original: print the PSNR of input and output");
  add_filter_options(*image, image_args);
  image->add_flag("--overwrite", image_args.overwrite,
                  "a folder run: replace an output folder that aploop wrote earlier");
  image->footer(
      "Example:\n  aploop denoise image photo.png photo_clean.png --window 5\n"
      "  aploop denoise image frames/ frames_clean/          # a folder, with progress");
  image->callback([] { run_image(image_in, image_out, image_reference, image_args); });

  auto* signal = denoise->add_subcommand(
      "signal", "Denoise columns of a CSV sensor log (header and timestamps kept)");
  signal->add_option("IN", signal_in, "input CSV (numeric cells; optional header line)")
      ->required();
  signal->add_option("OUT", signal_out, "output CSV")->required();
  signal->add_option(
      "--columns,-c", signal_columns,
      "comma-separated column names or 0-based indices to filter; default: all but a leading "
      "time column");
  add_filter_options(*signal, signal_args);
  signal->footer("Example:\n  aploop denoise signal imu0/data.csv imu_clean.csv --window 11");
  signal->callback([] { run_signal(signal_in, signal_out, signal_columns, signal_args); });

  auto* stream =
      denoise->add_subcommand("stream", "Filter CSV lines from stdin to stdout as they arrive");
  stream->add_option("--columns,-c", stream_columns,
                     "columns to filter (names or 0-based indices)");
  add_filter_options(*stream, stream_args);
  stream->footer(
      "Example:\n  sensor_reader | aploop denoise stream --noise-sigma 0.05 --window 11 > "
      "filtered.csv\n"
      "Each output line appears when the filter's latency (window - 1 + 4 samples) has passed.");
  stream->callback([] { run_stream(stream_columns, stream_args); });
}

}  // namespace

APLOOP_COMMAND("denoise", setup);

}  // namespace aploop::cli::cmd_denoise
