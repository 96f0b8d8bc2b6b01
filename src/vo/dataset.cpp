#include "aploop/vo/dataset.hpp"

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <opencv2/core.hpp>
#include <sstream>

#include "aploop/camera/calibration_io.hpp"
#include "aploop/core/csv.hpp"
#include "aploop/core/error.hpp"
#include "aploop/core/file_io.hpp"
#include "aploop/core/text.hpp"

namespace aploop::vo {
namespace fs = std::filesystem;
namespace {

// Cells are echoed in messages through core's printable (short, so a binary
// file still gives a one-line message); "..." says a long cell was cut.
std::string printable(std::string_view cell) {
  return aploop::printable(cell) + (cell.size() > 40 ? "..." : "");
}

// Calls fn(line, line_no) for every line, refusing binary data up front.
template <typename Fn>
void for_each_line(std::string_view text, const std::string& source, const char* kind, Fn fn) {
  std::size_t pos = 0, line_no = 0;
  while (pos < text.size()) {
    std::size_t nl = text.find('\n', pos);
    if (nl == std::string_view::npos) nl = text.size();
    const std::string_view line = text.substr(pos, nl - pos);
    pos = nl + 1;
    ++line_no;
    require(line.find('\0') == std::string_view::npos,
            at_line(source, line_no) + ": binary data (NUL byte), not " + kind);
    fn(line, line_no);
  }
}

// Kalibr's "data: [...]" of a 4x4 matrix, row-major.
Eigen::Isometry3d to_isometry(const std::vector<double>& v, const std::string& where) {
  require(v.size() == 16,
          where + ": a 4x4 matrix needs 16 numbers, found " + std::to_string(v.size()));
  Eigen::Matrix4d M;
  for (int i = 0; i < 16; ++i) M(i / 4, i % 4) = v[static_cast<std::size_t>(i)];
  const bool last_row = std::abs(M(3, 0)) < 1e-9 && std::abs(M(3, 1)) < 1e-9 &&
                        std::abs(M(3, 2)) < 1e-9 && std::abs(M(3, 3) - 1.0) < 1e-9;
  require(last_row, where + ": last row of a rigid transform must be 0 0 0 1");
  const Eigen::Matrix3d R = M.topLeftCorner<3, 3>();
  // Files carry ~10 significant digits; anything worse is not a rotation.
  const double err = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  require(err < 1e-5 && R.determinant() > 0,
          where + ": rotation part is not a proper rotation (|R^T R - I| = " + format_number(err) +
              ")");
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.matrix() = M;
  return T;
}

// cv::Exception::what() spans several lines; the project's messages are one.
std::string one_line(std::string s) {
  for (char& c : s) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return s;
}

}  // namespace

double ns_to_seconds(std::int64_t ns) {
  const std::int64_t whole = ns / 1'000'000'000;
  const std::int64_t rest = ns % 1'000'000'000;
  return static_cast<double>(whole) + static_cast<double>(rest) / 1e9;
}

std::int64_t parse_stamp_ns(std::string_view cell, const std::string& where) {
  const std::string_view s = trim_blanks(cell);
  require(!s.empty(), where + ": empty timestamp");
  require(s.find_first_not_of("0123456789") == std::string_view::npos,
          where + ": timestamp '" + printable(s) + "' is not an integer number of nanoseconds");
  std::int64_t v = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  require(ec == std::errc() && ptr == s.data() + s.size(),
          where + ": timestamp '" + printable(s) + "' does not fit in 64 bits");
  return v;
}

void StampOrder::add(std::int64_t previous, std::int64_t current, std::size_t line) {
  if (current > previous) return;
  (current == previous ? duplicates : decreasing) += 1;
  if (first_bad_line == 0) first_bad_line = line;
}

ImageList parse_euroc_image_list(std::string_view text, const std::string& source) {
  ImageList list;
  for_each_line(text, source, "an EuRoC image list", [&](std::string_view raw, std::size_t n) {
    const std::string_view line = trim_blanks(raw);
    if (line.empty() || line.front() == '#') return;
    const std::string where = at_line(source, n);
    const auto cells = split_csv_line(line);
    require(cells.size() == 2, where + ": expected 2 columns (timestamp [ns],filename), found " +
                                   std::to_string(cells.size()));
    ImageEntry e;
    e.stamp_ns = parse_stamp_ns(cells[0], where);
    e.t = ns_to_seconds(e.stamp_ns);
    require(!cells[1].empty(), where + ": empty file name");
    e.filename = std::string(cells[1]);
    e.line = n;
    if (!list.entries.empty()) list.order.add(list.entries.back().stamp_ns, e.stamp_ns, n);
    list.entries.push_back(std::move(e));
  });
  return list;
}

ImuLog parse_euroc_imu(std::string_view text, const std::string& source) {
  const CsvTable table = parse_csv(text, source);
  // parse_csv takes a first line with a non-number for a header. EuRoC headers
  // start with '#', so a first line without it that has numbers in it is a
  // broken data row, not a header (else a typo would drop the first sample).
  if (!table.header.empty() && table.header_line.front() != '#') {
    bool numeric = false;
    for (const auto& cell : table.header) {
      numeric = numeric || cell.find_first_not_of("0123456789.+-eE") == std::string::npos;
    }
    if (numeric) {
      std::size_t line = 1;
      for (std::size_t i = 0;
           i < text.size() && trim_blanks(text.substr(i, text.find('\n', i) - i)).empty();
           i = text.find('\n', i) + 1) {
        if (text.find('\n', i) == std::string_view::npos) break;
        ++line;
      }
      for (const auto& cell : table.header) {
        parse_csv_number(cell, at_line(source, line));  // throws for the first bad cell
      }
    }
  }
  ImuLog log;
  if (table.rows() == 0) return log;
  require(table.cols() == 7,
          at_line(source, table.line_of_row[0]) +
              ": EuRoC IMU rows need 7 columns (timestamp [ns], w_xyz [rad/s], a_xyz [m/s^2]), "
              "found " +
              std::to_string(table.cols()));
  log.samples.reserve(table.rows());
  log.stamps_ns.reserve(table.rows());
  for (std::size_t r = 0; r < table.rows(); ++r) {
    const std::string where = at_line(source, table.line_of_row[r]);
    const std::int64_t ns = parse_stamp_ns(table.raw[r][0], where);
    ImuSample s;
    s.t = ns_to_seconds(ns);
    s.gyro = {table.columns[1][r], table.columns[2][r], table.columns[3][r]};
    s.accel = {table.columns[4][r], table.columns[5][r], table.columns[6][r]};
    if (!log.stamps_ns.empty()) log.order.add(log.stamps_ns.back(), ns, table.line_of_row[r]);
    log.samples.push_back(s);
    log.stamps_ns.push_back(ns);
  }
  return log;
}

namespace {

// "<source>:<line>:<column>" of a YAML node or error (1-based, as editors count).
std::string at_mark(const std::string& source, const YAML::Mark& mark) {
  if (mark.is_null()) return source;
  return source + ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
}

const char* kind_of(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Map:
      return "a map";
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Scalar:
      return "a scalar";
    default:
      return "empty";
  }
}

// A finite number; `what` names it in the message ("T_BS.data[3]").
double yaml_number(const YAML::Node& node, const std::string& what, const std::string& source) {
  require(node.IsScalar(), [&] {
    return at_mark(source, node.Mark()) + ": " + what + " must be a number, found " + kind_of(node);
  });
  double value = 0;
  const bool number = YAML::convert<double>::decode(node, value);
  require(number && std::isfinite(value), [&] {
    return at_mark(source, node.Mark()) + ": " + what + " must be a finite number, found '" +
           printable(node.Scalar()) + "'";
  });
  return value;
}

// Kalibr's 4x4 matrix block: {rows: 4, cols: 4, data: [16 numbers, row-major]}.
Eigen::Isometry3d yaml_matrix(const YAML::Node& key, const YAML::Node& block,
                              const std::string& source) {
  const std::string name = key.Scalar();
  require(block.IsMap(), [&] {
    return at_mark(source, block.IsNull() ? key.Mark() : block.Mark()) + ": '" + name +
           "' must be a block with rows, cols and data, found " + kind_of(block);
  });
  for (const char* dim : {"rows", "cols"}) {
    if (const YAML::Node n = block[dim]) {
      const double v = yaml_number(n, name + "." + dim, source);
      require(v == 4, [&] {
        return at_mark(source, n.Mark()) + ": '" + name + "' must be 4x4 (" + dim + ": " +
               printable(n.Scalar()) + ")";
      });
    }
  }
  const YAML::Node data = block["data"];
  require(data.IsDefined(),
          [&] { return at_mark(source, key.Mark()) + ": matrix '" + name + "' has no data"; });
  require(data.IsSequence(), [&] {
    return at_mark(source, data.Mark()) + ": " + name +
           ".data must be a list of 16 numbers, found " + kind_of(data);
  });
  std::vector<double> values;
  values.reserve(data.size());
  for (std::size_t i = 0; i < data.size(); ++i) {
    values.push_back(yaml_number(data[i], name + ".data[" + std::to_string(i) + "]", source));
  }
  return to_isometry(values, at_mark(source, data.Mark()));
}

std::string yaml_string(const YAML::Node& key, const YAML::Node& value, const std::string& source) {
  require(value.IsScalar(), [&] {
    return at_mark(source, value.IsNull() ? key.Mark() : value.Mark()) + ": '" + key.Scalar() +
           "' must be a file or model name, found " + kind_of(value);
  });
  return value.Scalar();
}

CameraSensorYaml read_sensor_yaml(const YAML::Node& root, const std::string& source) {
  CameraSensorYaml out;
  if (root.IsNull()) return out;  // empty file or comments only
  require(root.IsMap(), [&] {
    return at_mark(source, root.Mark()) + ": expected 'key: value' lines (a YAML map), found " +
           kind_of(root);
  });
  std::vector<std::string> seen;
  for (const auto& entry : root) {
    const YAML::Node& key = entry.first;
    const YAML::Node& value = entry.second;
    require(key.IsScalar(), [&] {
      return at_mark(source, key.Mark()) + ": keys must be plain names, found " + kind_of(key);
    });
    const std::string& name = key.Scalar();
    require(std::find(seen.begin(), seen.end(), name) == seen.end(), [&] {
      return at_mark(source, key.Mark()) + ": duplicate key '" + printable(name) + "'";
    });
    seen.push_back(name);
    if (name == "T_BS") {
      out.T_BS = yaml_matrix(key, value, source);
    } else if (name == "aploop_T_BS") {
      out.aploop_T_BS = yaml_matrix(key, value, source);
    } else if (name == "rate_hz") {
      out.rate_hz = yaml_number(value, "rate_hz", source);
      require(*out.rate_hz > 0, [&] {
        return at_mark(source, value.Mark()) + ": rate_hz must be > 0, found " +
               printable(value.Scalar());
      });
    } else if (name == "aploop_calibration") {
      out.aploop_calibration = yaml_string(key, value, source);
      require(!out.aploop_calibration.empty(),
              [&] { return at_mark(source, key.Mark()) + ": empty aploop_calibration"; });
      out.aploop_calibration_line = value.Mark().line + 1;
    } else if (name == "aploop_model") {
      out.aploop_model = yaml_string(key, value, source);
    }
  }
  return out;
}

}  // namespace

CameraSensorYaml parse_camera_sensor_yaml(std::string_view text, const std::string& source) {
  // A NUL byte is binary data, not YAML (yaml-cpp would read up to it only).
  if (const std::size_t nul = text.find('\0'); nul != std::string_view::npos) {
    const auto line =
        1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(nul), '\n');
    throw Error(at_line(source, static_cast<std::size_t>(line)) +
                ": binary data (NUL byte), not a YAML file");
  }
  try {
    return read_sensor_yaml(YAML::Load(std::string(text)), source);
  } catch (const YAML::DeepRecursion& e) {
    // yaml-cpp 0.7 gives this one the message "bad file".
    throw Error(at_mark(source, e.mark) + ": lists or maps nested deeper than " +
                std::to_string(e.depth()) + " levels");
  } catch (const YAML::Exception& e) {
    // Parse errors and any conversion we did not foresee: one line with the
    // position, never yaml-cpp's own "yaml-cpp: error at line ..." text.
    throw Error(at_mark(source, e.mark) + ": " + one_line(e.msg));
  }
}

EurocDataset open_euroc(const fs::path& dir, const EurocOptions& options) {
  std::error_code ec;
  require(!dir.empty(), "dataset: no folder given");
  require(fs::exists(dir, ec), dir.string() + ": no such dataset folder");
  require(fs::is_directory(dir, ec), dir.string() + ": not a folder (expected an EuRoC dataset)");
  const fs::path mav = dir / "mav0";
  require(fs::is_directory(mav, ec),
          dir.string() + ": not an EuRoC dataset (missing folder mav0/)");
  const fs::path cam = mav / "cam0";
  require(fs::is_directory(cam, ec), mav.string() + ": missing camera folder cam0/");

  EurocDataset d;
  d.root = dir;
  d.image_list_path = cam / "data.csv";
  d.image_dir = cam / "data";
  d.images = parse_euroc_image_list(read_text_file(d.image_list_path), d.image_list_path.string());
  require(!d.images.entries.empty(), d.image_list_path.string() + ": no images listed");
  require(fs::is_directory(d.image_dir, ec),
          d.image_dir.string() + ": missing image folder (mav0/cam0/data/)");
  if (options.check_images_exist) {
    for (const auto& e : d.images.entries) {
      const fs::path p = d.image_dir / e.filename;
      require(fs::is_regular_file(p, ec), at_line(d.image_list_path.string(), e.line) +
                                              ": image file " + p.string() + " does not exist");
    }
  }

  // Calibration and extrinsics.
  const fs::path sensor_path = cam / "sensor.yaml";
  std::optional<CameraSensorYaml> sensor;
  if (fs::exists(sensor_path, ec)) {
    sensor = parse_camera_sensor_yaml(read_text_file(sensor_path), sensor_path.string());
  }
  if (options.camera) {
    require(fs::is_regular_file(*options.camera, ec),
            options.camera->string() + ": no such calibration file (given as the camera)");
    d.calibration_path = *options.camera;
  } else {
    require(sensor.has_value(), sensor_path.string() +
                                    ": missing, so the calibration is unknown (give a "
                                    "calibration file)");
    require(!sensor->aploop_calibration.empty(),
            sensor_path.string() +
                ": no aploop_calibration key, so the calibration is unknown (give a calibration "
                "file)");
    d.calibration_path = cam / sensor->aploop_calibration;
    require(fs::is_regular_file(d.calibration_path, ec),
            at_line(sensor_path.string(), sensor->aploop_calibration_line) + ": calibration file " +
                d.calibration_path.string() + " does not exist");
  }
  try {
    d.camera = camera::load_camera(d.calibration_path);
  } catch (const cv::Exception& e) {
    // load_camera reports what it understands; OpenCV's YAML parser may still
    // throw on a corrupt file.
    throw Error(d.calibration_path.string() + ": corrupt calibration file (" + one_line(e.err) +
                ")");
  }
  if (options.T_body_cam) {
    d.T_body_cam = *options.T_body_cam;
    d.extrinsics_source = "options";
  } else if (sensor && sensor->aploop_T_BS) {
    d.T_body_cam = *sensor->aploop_T_BS;
    d.extrinsics_source = "aploop_T_BS";
  } else if (sensor && sensor->T_BS) {
    d.T_body_cam = *sensor->T_BS;
    d.extrinsics_source = "T_BS";
  } else {
    throw Error((sensor ? sensor_path.string() + ": no T_BS extrinsics"
                        : sensor_path.string() + ": missing, so the extrinsics are unknown") +
                " (give the body <- camera transform)");
  }

  const fs::path imu_path = mav / "imu0" / "data.csv";
  if (options.imu && fs::exists(imu_path, ec)) {
    d.imu = parse_euroc_imu(read_text_file(imu_path), imu_path.string());
    d.has_imu = true;
  }

  if (fs::is_regular_file(dir / "groundtruth.tum", ec)) d.groundtruth_tum = dir / "groundtruth.tum";
  const fs::path gt_csv = mav / "state_groundtruth_estimate0" / "data.csv";
  if (fs::is_regular_file(gt_csv, ec)) d.groundtruth_csv = gt_csv;
  return d;
}

}  // namespace aploop::vo
