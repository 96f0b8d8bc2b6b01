#include "aploop/eval/trajectory.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>

#include "aploop/core/csv.hpp"
#include "aploop/core/error.hpp"
#include "aploop/core/file_io.hpp"
#include "aploop/core/text.hpp"

namespace aploop::eval {
namespace {

void add_pose(Trajectory& t, double stamp, const Eigen::Vector3d& p, Eigen::Quaterniond q,
              const std::string& where) {
  const double n = q.norm();
  require(n > 1e-6, where + ": quaternion has zero length");
  require(std::abs(n - 1.0) < 0.01,
          where + ": quaternion is not normalised (|q| = " + format_number(n) + ")");
  q.normalize();
  require(t.stamps.empty() || stamp > t.stamps.back(),
          where + ": timestamps must increase (" + format_number(stamp) + " after " +
              (t.stamps.empty() ? std::string() : format_number(t.stamps.back())) + ")");
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = q.toRotationMatrix();
  T.translation() = p;
  t.stamps.push_back(stamp);
  t.poses.push_back(T);
}

template <typename Fn>
void for_each_line(std::string_view text, const std::string& source, Fn fn) {
  std::size_t pos = 0, line_no = 0;
  while (pos < text.size()) {
    std::size_t nl = text.find('\n', pos);
    if (nl == std::string_view::npos) nl = text.size();
    std::string_view line = text.substr(pos, nl - pos);
    pos = nl + 1;
    ++line_no;
    const std::string where = source + ":" + std::to_string(line_no);
    require(line.find('\0') == std::string_view::npos, where + ": binary data, not a trajectory");
    const auto cells = split_tokens(line, ",");
    if (cells.empty() || cells[0].front() == '#') continue;
    fn(cells, where);
  }
}

std::string slurp(const std::filesystem::path& path) { return read_text_file(path); }

}  // namespace

double Trajectory::path_length() const {
  double length = 0.0;
  for (std::size_t i = 1; i < poses.size(); ++i) {
    length += (poses[i].translation() - poses[i - 1].translation()).norm();
  }
  return length;
}

Trajectory parse_tum(std::string_view text, const std::string& source) {
  Trajectory t;
  for_each_line(text, source, [&](const auto& cells, const std::string& where) {
    require(cells.size() == 8, where + ": TUM lines need 8 values (t x y z qx qy qz qw), found " +
                                   std::to_string(cells.size()));
    double v[8];
    for (int i = 0; i < 8; ++i) v[i] = parse_csv_number(cells[i], where);
    add_pose(t, v[0], {v[1], v[2], v[3]}, Eigen::Quaterniond(v[7], v[4], v[5], v[6]), where);
  });
  require(!t.empty(), source + ": no poses");
  return t;
}

std::string format_tum(const Trajectory& t) {
  std::string out = "# timestamp tx ty tz qx qy qz qw\n";
  char buf[256];
  for (std::size_t i = 0; i < t.size(); ++i) {
    const Eigen::Quaterniond q(t.poses[i].linear());
    const Eigen::Vector3d p = t.poses[i].translation();
    std::snprintf(buf, sizeof buf, "%.9f %.9f %.9f %.9f %.9f %.9f %.9f %.9f\n", t.stamps[i], p.x(),
                  p.y(), p.z(), q.x(), q.y(), q.z(), q.w());
    out += buf;
  }
  return out;
}

Trajectory parse_euroc(std::string_view text, const std::string& source) {
  Trajectory t;
  for_each_line(text, source, [&](const auto& cells, const std::string& where) {
    require(cells.size() >= 8, where +
                                   ": EuRoC ground truth needs >= 8 columns (t[ns] p_xyz "
                                   "q_wxyz), found " +
                                   std::to_string(cells.size()));
    // Nanoseconds exceed double precision: split into seconds and the rest.
    const std::string_view ns = cells[0];
    require(!ns.empty() && ns.size() <= 19 &&
                ns.find_first_not_of("0123456789") == std::string_view::npos,
            where + ": EuRoC timestamps are integer nanoseconds");
    const std::string s(ns);
    const double stamp = s.size() > 9 ? std::stod(s.substr(0, s.size() - 9)) +
                                            std::stod(s.substr(s.size() - 9)) * 1e-9
                                      : std::stod(s) * 1e-9;
    double v[7];
    for (int i = 0; i < 7; ++i) v[i] = parse_csv_number(cells[i + 1], where);
    add_pose(t, stamp, {v[0], v[1], v[2]}, Eigen::Quaterniond(v[3], v[4], v[5], v[6]), where);
  });
  require(!t.empty(), source + ": no poses");
  return t;
}

Trajectory read_trajectory(const std::filesystem::path& path) {
  if (std::filesystem::is_directory(path)) {
    const auto gt = path / "mav0" / "state_groundtruth_estimate0" / "data.csv";
    require(std::filesystem::is_regular_file(gt),
            path.string() + ": a dataset folder needs mav0/state_groundtruth_estimate0/data.csv");
    return parse_euroc(slurp(gt), gt.string());
  }
  require(std::filesystem::exists(path), path.string() + ": no such trajectory file");
  if (path.extension() == ".csv") return parse_euroc(slurp(path), path.string());
  return parse_tum(slurp(path), path.string());
}

}  // namespace aploop::eval
