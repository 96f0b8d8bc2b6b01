#include "aploop/camera/calibration_io.hpp"

#include <fstream>
#include <opencv2/core/persistence.hpp>
#include <sstream>

#include "aploop/camera/equidistant.hpp"
#include "aploop/camera/equirectangular.hpp"
#include "aploop/camera/hyperbolic.hpp"
#include "aploop/camera/pinhole.hpp"
#include "aploop/core/csv.hpp"
#include "aploop/core/error.hpp"
#include "aploop/core/file_io.hpp"
#include "aploop/core/output.hpp"
#include "aploop/core/text.hpp"
#include "aploop/core/validate.hpp"

namespace aploop::camera {
namespace {

struct DataLine {
  std::vector<double> values;
  std::size_t line = 0;
  bool after_mask_comment = false;
};

std::string where(const std::string& source, std::size_t line) {
  return source + ":" + std::to_string(line);
}

// A count-prefixed coefficient list, "n c1 ... cn" (OCamCalib).
std::vector<double> counted(const DataLine& d, const std::string& source, const char* what) {
  require(!d.values.empty(), where(source, d.line) + ": empty " + what + " line");
  const double n = d.values[0];
  require(n >= 1 && n <= 64 && n == std::floor(n),
          where(source, d.line) + ": " + what + " count must be an integer in 1..64");
  require(d.values.size() == static_cast<std::size_t>(n) + 1,
          where(source, d.line) + ": " + what + " line announces " +
              std::to_string(static_cast<int>(n)) + " coefficients but has " +
              std::to_string(d.values.size() - 1));
  return {d.values.begin() + 1, d.values.end()};
}

int integer(double v, const std::string& w, const char* what) {
  require(v >= 1 && v <= 100000 && v == std::floor(v),
          w + ": " + what + " must be an integer in 1..100000");
  return static_cast<int>(v);
}

cv::FileNode need(const cv::FileStorage& fs, const std::string& key, const std::string& source) {
  cv::FileNode n = fs[key];
  require(!n.empty(), source + ": missing key '" + key + "'");
  return n;
}

// A matrix under `key`; OpenCV throws on a malformed one (a "data" list
// shorter than rows x cols, an unknown "dt"): that is bad input, so it is
// rethrown as one line naming the file and the key.
cv::Mat matrix(const cv::FileNode& n, const std::string& key, const std::string& source) {
  cv::Mat m;
  try {
    n >> m;
  } catch (const cv::Exception& e) {
    throw Error(source + ": key '" + key + "' is not a valid matrix (" + e.err + ")");
  }
  return m;
}

double number(const cv::FileStorage& fs, const std::string& key, const std::string& source) {
  cv::FileNode n = need(fs, key, source);
  double v = 0.0;
  if (n.isReal() || n.isInt()) {
    v = static_cast<double>(n);
  } else if (n.isMap() || n.isSeq()) {
    cv::Mat m = matrix(n, key, source);  // e.g. xi stored as a 1x1 matrix
    require(m.total() == 1, source + ": key '" + key + "' must be a number");
    m.convertTo(m, CV_64F);
    v = m.at<double>(0);
  } else {
    throw Error(source + ": key '" + key + "' must be a number");
  }
  require(std::isfinite(v), source + ": key '" + key + "' must be finite");
  return v;
}

double number_or(const cv::FileStorage& fs, const std::string& key, double fallback,
                 const std::string& source) {
  return fs[key].empty() ? fallback : number(fs, key, source);
}

std::optional<Annulus> read_annulus(const cv::FileStorage& fs, const std::string& source) {
  if (fs["mask_outer_radius"].empty()) return std::nullopt;
  Annulus a;
  a.centre = {number(fs, "mask_centre_u", source), number(fs, "mask_centre_v", source)};
  a.inner_radius = number(fs, "mask_inner_radius", source);
  a.outer_radius = number(fs, "mask_outer_radius", source);
  const std::string problem = a.validate();
  require(problem.empty(), [&] { return source + ": " + problem; });
  return a;
}

void write_annulus(cv::FileStorage& fs, const std::optional<Annulus>& a) {
  if (!a) return;
  fs << "mask_centre_u" << a->centre.x() << "mask_centre_v" << a->centre.y();
  fs << "mask_inner_radius" << a->inner_radius << "mask_outer_radius" << a->outer_radius;
}

cv::FileStorage open_yaml(const std::filesystem::path& path) {
  require(std::filesystem::is_regular_file(path), path.string() + ": no such calibration file");
  cv::FileStorage fs;
  try {
    fs.open(path.string(), cv::FileStorage::READ | cv::FileStorage::FORMAT_YAML);
  } catch (const cv::Exception& e) {
    throw Error(path.string() + ": not a readable YAML calibration (" + e.err + ")");
  }
  require(fs.isOpened(), path.string() + ": cannot open as YAML");
  return fs;
}

std::string fmt(double v) { return format_number(v); }

}  // namespace

OcamCalibration parse_ocamcalib(std::string_view text, const std::string& source) {
  std::vector<DataLine> lines;
  std::size_t pos = 0, line_no = 0;
  bool mask_comment = false;
  while (pos <= text.size()) {
    std::size_t nl = text.find('\n', pos);
    if (nl == std::string_view::npos) nl = text.size();
    std::string_view line = text.substr(pos, nl - pos);
    pos = nl + 1;
    ++line_no;
    require(line.find('\0') == std::string_view::npos,
            where(source, line_no) + ": binary data, not an OCamCalib file");
    const auto cells = split_tokens(line);
    if (cells.empty()) continue;
    if (cells[0].front() == '#') {
      if (line.find("#aploop mask") != std::string_view::npos) mask_comment = true;
      continue;
    }
    DataLine d;
    d.line = line_no;
    d.after_mask_comment = mask_comment;
    for (auto c : cells) d.values.push_back(parse_csv_number(c, where(source, line_no)));
    lines.push_back(std::move(d));
    if (nl == text.size()) break;
  }
  require(lines.size() >= 5, source +
                                 ": OCamCalib file needs 5 data lines (pol, invpol, centre, "
                                 "affine, size), found " +
                                 std::to_string(lines.size()));
  OcamCalibration out;
  auto& p = out.params;
  p.pol = counted(lines[0], source, "polynomial");
  p.invpol = counted(lines[1], source, "inverse polynomial");
  require(lines[2].values.size() == 2,
          where(source, lines[2].line) + ": centre needs row and column");
  p.xc = lines[2].values[0];  // row first (OCamCalib's C convention)
  p.yc = lines[2].values[1];
  require(lines[3].values.size() == 3, where(source, lines[3].line) + ": affine needs c d e");
  p.c = lines[3].values[0];
  p.d = lines[3].values[1];
  p.e = lines[3].values[2];
  require(lines[4].values.size() == 2,
          where(source, lines[4].line) + ": size needs height and width");
  p.height = integer(lines[4].values[0], where(source, lines[4].line), "height");
  p.width = integer(lines[4].values[1], where(source, lines[4].line), "width");
  if (lines.size() > 5) {
    require(lines.size() == 6 && lines[5].after_mask_comment && lines[5].values.size() == 4,
            where(source, lines[5].line) +
                ": unexpected data after the image size (only an '#aploop mask' line may follow)");
    Annulus a;
    a.centre = {lines[5].values[1], lines[5].values[0]};
    a.inner_radius = lines[5].values[2];
    a.outer_radius = lines[5].values[3];
    const std::string problem = a.validate();
    require(problem.empty(), [&] { return where(source, lines[5].line) + ": " + problem; });
    out.annulus = a;
  }
  const std::string problem = p.validate();
  require(problem.empty(), [&] { return source + ": " + problem; });
  return out;
}

OcamCalibration read_ocamcalib(const std::filesystem::path& path) {
  return parse_ocamcalib(read_text_file(path), path.string());
}

std::string format_ocamcalib(const PolynomialParams& p, const std::optional<Annulus>& annulus) {
  std::ostringstream o;
  o << "#polynomial coefficients for the DIRECT mapping function (ocam_model.ss in MATLAB). "
       "These are used by cam2world\n\n"
    << p.pol.size();
  for (double v : p.pol) o << ' ' << fmt(v);
  o << " \n\n#polynomial coefficients for the inverse mapping function (ocam_model.invpol in "
       "MATLAB). These are used by world2cam\n\n"
    << p.invpol.size();
  for (double v : p.invpol) o << ' ' << fmt(v);
  o << " \n\n#center: \"row\" and \"column\", starting from 0 (C convention)\n\n"
    << fmt(p.xc) << ' ' << fmt(p.yc) << "\n\n#affine parameters \"c\", \"d\", \"e\"\n\n"
    << fmt(p.c) << ' ' << fmt(p.d) << ' ' << fmt(p.e)
    << "\n\n#image size: \"height\" and \"width\"\n\n"
    << p.height << ' ' << p.width << "\n";
  if (annulus) {
    o << "\n#aploop mask: centre row, centre column, inner and outer radius [px]\n"
      << fmt(annulus->centre.y()) << ' ' << fmt(annulus->centre.x()) << ' '
      << fmt(annulus->inner_radius) << ' ' << fmt(annulus->outer_radius) << "\n";
  }
  return o.str();
}

OmnidirCalibration read_omnidir_yaml(const std::filesystem::path& path,
                                     std::optional<cv::Size> fallback_size) {
  const std::string source = path.string();
  cv::FileStorage fs = open_yaml(path);
  OmnidirCalibration out;
  auto& p = out.params;
  cv::Mat K = matrix(need(fs, "camera_matrix", source), "camera_matrix", source);
  cv::Mat D =
      matrix(need(fs, "distortion_coefficients", source), "distortion_coefficients", source);
  require(K.rows == 3 && K.cols == 3 && K.channels() == 1, [&] {
    return source + ": camera_matrix must be 3x3, found " + std::to_string(K.rows) + "x" +
           std::to_string(K.cols);
  });
  require(D.total() == 4 && D.channels() == 1, [&] {
    return source + ": distortion_coefficients must hold 4 values (k1 k2 p1 p2), found " +
           std::to_string(D.total() * D.channels());
  });
  K.convertTo(K, CV_64F);
  D.convertTo(D, CV_64F);
  p.fx = K.at<double>(0, 0);
  p.skew = K.at<double>(0, 1);
  p.cx = K.at<double>(0, 2);
  p.fy = K.at<double>(1, 1);
  p.cy = K.at<double>(1, 2);
  p.k1 = D.at<double>(0);
  p.k2 = D.at<double>(1);
  p.p1 = D.at<double>(2);
  p.p2 = D.at<double>(3);
  p.xi = number(fs, "xi", source);
  if (!fs["image_width"].empty() || !fallback_size) {
    p.width = integer(number(fs, "image_width", source), source, "image_width");
    p.height = integer(number(fs, "image_height", source), source, "image_height");
  } else {
    p.width = fallback_size->width;
    p.height = fallback_size->height;
  }
  out.annulus = read_annulus(fs, source);
  const std::string problem = p.validate();
  require(problem.empty(), [&] { return source + ": " + problem; });
  return out;
}

void write_omnidir_yaml(const std::filesystem::path& path, const UnifiedParams& p,
                        const std::optional<Annulus>& annulus) {
  write_atomically(path, [&](const std::filesystem::path& tmp) {
    cv::FileStorage fs(tmp.string(), cv::FileStorage::WRITE | cv::FileStorage::FORMAT_YAML);
    require(fs.isOpened(), path.string() + ": cannot write");
    cv::Mat K = (cv::Mat_<double>(3, 3) << p.fx, p.skew, p.cx, 0, p.fy, p.cy, 0, 0, 1);
    cv::Mat D = (cv::Mat_<double>(1, 4) << p.k1, p.k2, p.p1, p.p2);
    fs << "camera_matrix" << K << "distortion_coefficients" << D << "xi" << p.xi;
    fs << "image_width" << p.width << "image_height" << p.height;
    write_annulus(fs, annulus);
  });
}

std::unique_ptr<CameraModel> load_camera(const std::filesystem::path& path) {
  const std::string ext = path.extension().string();
  const std::string source = path.string();
  if (ext == ".txt") {
    auto calib = read_ocamcalib(path);
    auto cam = std::make_unique<PolynomialCamera>(calib.params);
    cam->set_annulus(calib.annulus);
    return cam;
  }
  require(ext == ".yaml" || ext == ".yml",
          source + ": unknown calibration format (expected calib_results .txt or .yaml)");
  cv::FileStorage fs = open_yaml(path);
  if (!fs["xi"].empty()) {
    auto calib = read_omnidir_yaml(path);
    auto cam = std::make_unique<UnifiedCamera>(calib.params);
    cam->set_annulus(calib.annulus);
    return cam;
  }
  const cv::FileNode model_node = need(fs, "model", source);
  require(model_node.isString(), source + ": key 'model' must be a string");
  const std::string model = static_cast<std::string>(model_node);
  const int width = integer(number(fs, "image_width", source), source, "image_width");
  const int height = integer(number(fs, "image_height", source), source, "image_height");
  std::unique_ptr<CameraModel> cam;
  if (model == "hyperbolic") {
    HyperbolicParams p;
    p.width = width;
    p.height = height;
    p.a = number(fs, "a", source);
    p.b = number(fs, "b", source);
    p.scale = number(fs, "scale", source);
    p.cx = number(fs, "cx", source);
    p.cy = number(fs, "cy", source);
    p.inner_radius = number(fs, "inner_radius", source);
    p.outer_radius = number(fs, "outer_radius", source);
    const std::string problem = p.validate();
    require(problem.empty(), [&] { return source + ": " + problem; });
    return std::make_unique<HyperbolicCamera>(p);
  } else if (model == "pinhole") {
    PinholeParams p{number(fs, "fx", source),
                    number(fs, "fy", source),
                    number(fs, "cx", source),
                    number(fs, "cy", source),
                    width,
                    height};
    const std::string problem = p.validate();
    require(problem.empty(), [&] { return source + ": " + problem; });
    cam = std::make_unique<PinholeCamera>(p);
  } else if (model == "equidistant") {
    EquidistantParams p{number(fs, "fx", source),
                        number(fs, "fy", source),
                        number(fs, "cx", source),
                        number(fs, "cy", source),
                        number_or(fs, "max_angle", EquidistantParams{}.max_angle, source),
                        width,
                        height};
    const std::string problem = p.validate();
    require(problem.empty(), [&] { return source + ": " + problem; });
    cam = std::make_unique<EquidistantCamera>(p);
  } else if (model == "equirectangular") {
    cam = std::make_unique<EquirectangularCamera>(EquirectangularParams{width, height});
  } else {
    throw Error(source + ": unknown model '" + model +
                "' (hyperbolic, pinhole, equidistant, equirectangular; polynomial models use "
                "OCamCalib .txt, unified ones omnidir YAML)");
  }
  cam->set_annulus(read_annulus(fs, source));
  return cam;
}

std::string save_camera(const CameraModel& camera, const std::filesystem::path& dir) {
  if (const auto* poly = dynamic_cast<const PolynomialCamera*>(&camera)) {
    write_text_atomically(dir / "calib_results.txt",
                          format_ocamcalib(poly->params(), camera.annulus()));
    return "calib_results.txt";
  }
  if (const auto* uni = dynamic_cast<const UnifiedCamera*>(&camera)) {
    write_omnidir_yaml(dir / "omnidir.yaml", uni->params(), camera.annulus());
    return "omnidir.yaml";
  }
  const auto path = dir / "camera.yaml";
  write_atomically(path, [&](const std::filesystem::path& tmp) {
    cv::FileStorage fs(tmp.string(), cv::FileStorage::WRITE | cv::FileStorage::FORMAT_YAML);
    require(fs.isOpened(), path.string() + ": cannot write");
    fs << "format"
       << "aploop-camera-1"
       << "model" << camera.type();
    fs << "image_width" << camera.width() << "image_height" << camera.height();
    if (const auto* h = dynamic_cast<const HyperbolicCamera*>(&camera)) {
      const auto& p = h->params();
      fs << "a" << p.a << "b" << p.b << "scale" << p.scale << "cx" << p.cx << "cy" << p.cy;
      fs << "inner_radius" << p.inner_radius << "outer_radius" << p.outer_radius;
      return;
    }
    if (const auto* ph = dynamic_cast<const PinholeCamera*>(&camera)) {
      const auto& p = ph->params();
      fs << "fx" << p.fx << "fy" << p.fy << "cx" << p.cx << "cy" << p.cy;
    } else if (const auto* eq = dynamic_cast<const EquidistantCamera*>(&camera)) {
      const auto& p = eq->params();
      fs << "fx" << p.fx << "fy" << p.fy << "cx" << p.cx << "cy" << p.cy << "max_angle"
         << p.max_angle;
    }
    write_annulus(fs, camera.annulus());
  });
  return "camera.yaml";
}

}  // namespace aploop::camera
