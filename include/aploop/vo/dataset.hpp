#pragma once
// Reading an EuRoC MAV dataset folder (Burri et al. 2016) as `aploop sim`
// writes it (docs/sim.md, "Dataset format"): the camera's image list, the IMU
// log, the calibration with its body <- camera extrinsics, and where the
// ground truth is. Images are not decoded here (EurocFrameSource does that at
// read time), so opening a long dataset is cheap.
//
// Errors are aploop::Error with one line "<file>[:<line>]: <problem>". What is
// not an error, because the pipeline can still run and decides itself:
// - no mav0/imu0 (or --imu off): an empty IMU list and has_imu = false;
// - duplicated or decreasing stamps: kept as written, counted in StampOrder.

#include <Eigen/Geometry>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "aploop/camera/camera_model.hpp"
#include "aploop/vo/imu_sample.hpp"

namespace aploop::vo {

/// Seconds of an EuRoC nanosecond stamp. Whole seconds and the remainder are
/// converted separately, so the result is the double nearest to ns * 1e-9
/// (a plain `ns * 1e-9` rounds twice). Keep the int64 where exactness matters:
/// at 1.7e9 s a double resolves only ~240 ns.
double ns_to_seconds(std::int64_t ns);

/// Parses a non-negative integer nanosecond stamp (digits only, fits int64);
/// throws Error("<where>: ...") otherwise.
std::int64_t parse_stamp_ns(std::string_view cell, const std::string& where);

/// How a list of stamps deviates from strictly increasing. Counted against the
/// previous row, so one step back counts once.
struct StampOrder {
  std::size_t duplicates = 0;  ///< Rows whose stamp equals the previous one.
  std::size_t decreasing = 0;  ///< Rows whose stamp is below the previous one.
  /// 1-based line of the first such row in its list file (0: none); for
  /// image folders stamped by times.txt, file names or rate: the image index.
  std::size_t first_bad_line = 0;
  [[nodiscard]] bool increasing() const { return duplicates == 0 && decreasing == 0; }
  void add(std::int64_t previous, std::int64_t current, std::size_t line);
};

/// One row of mav0/cam0/data.csv.
struct ImageEntry {
  std::int64_t stamp_ns = 0;
  double t = 0;          ///< ns_to_seconds(stamp_ns).
  std::string filename;  ///< Relative to the image folder (mav0/cam0/data).
  std::size_t line = 0;  ///< 1-based line in data.csv, for error messages.
};

struct ImageList {
  std::vector<ImageEntry> entries;
  StampOrder order;
};

/// Parses an EuRoC image list ("#timestamp [ns],filename"): '#' lines and
/// blank lines are skipped, every other line is "<ns>,<file name>".
ImageList parse_euroc_image_list(std::string_view text, const std::string& source);

struct ImuLog {
  std::vector<ImuSample> samples;       ///< t in seconds (ns_to_seconds).
  std::vector<std::int64_t> stamps_ns;  ///< The exact stamps, one per sample.
  StampOrder order;
};

/// Parses an EuRoC IMU log: "<ns>,wx,wy,wz,ax,ay,az" (rad/s, m/s^2), with the
/// strict numeric CSV rules of core/csv.hpp.
ImuLog parse_euroc_imu(std::string_view text, const std::string& source);

/// The parts of cam0/sensor.yaml (Kalibr's format) aploop uses, read with
/// yaml-cpp. Errors name the position, "<source>:<line>:<column>: <problem>",
/// for syntax errors and for keys of the wrong shape (a matrix that is not
/// {rows: 4, cols: 4, data: [16 numbers]} of a rigid transform, a rate that is
/// not a positive number, a duplicate key); other keys are ignored.
struct CameraSensorYaml {
  std::optional<Eigen::Isometry3d> T_BS;         ///< EuRoC/Kalibr extrinsics (body <- camera).
  std::optional<Eigen::Isometry3d> aploop_T_BS;  ///< The native model's own extrinsics.
  std::string aploop_calibration;                ///< Native calibration file name, or empty.
  std::size_t aploop_calibration_line = 0;       ///< Its 1-based line (0: absent).
  std::string aploop_model;                      ///< Native model name, or empty.
  std::optional<double> rate_hz;                 ///< Camera rate, when given.
};
CameraSensorYaml parse_camera_sensor_yaml(std::string_view text, const std::string& source);

struct EurocOptions {
  /// Calibration file to use instead of the one sensor.yaml names (--camera).
  std::optional<std::filesystem::path> camera;
  /// Extrinsics to use instead of sensor.yaml's (needed when there is none).
  std::optional<Eigen::Isometry3d> T_body_cam;
  bool imu = true;  ///< false (--imu off): do not read mav0/imu0 at all.
  /// Check at open time that every listed image file exists (cheap: no decoding).
  bool check_images_exist = true;
};

struct EurocDataset {
  std::filesystem::path root;             ///< The dataset folder (holds mav0/).
  std::filesystem::path image_dir;        ///< mav0/cam0/data
  std::filesystem::path image_list_path;  ///< mav0/cam0/data.csv
  ImageList images;

  bool has_imu = false;  ///< false: no mav0/imu0/data.csv, or options.imu off.
  ImuLog imu;

  std::unique_ptr<camera::CameraModel> camera;
  std::filesystem::path calibration_path;
  Eigen::Isometry3d T_body_cam = Eigen::Isometry3d::Identity();
  std::string extrinsics_source;  ///< "aploop_T_BS", "T_BS" or "options".

  /// Ground-truth files, when present (read them with eval::read_trajectory).
  std::optional<std::filesystem::path> groundtruth_tum;  ///< groundtruth.tum
  std::optional<std::filesystem::path> groundtruth_csv;  ///< state_groundtruth_estimate0/data.csv

  [[nodiscard]] std::size_t frames() const { return images.entries.size(); }
  [[nodiscard]] std::filesystem::path image_path(std::size_t i) const {
    return image_dir / images.entries.at(i).filename;
  }
};

/// Opens an EuRoC dataset folder. The calibration is options.camera when
/// given, else mav0/cam0/<aploop_calibration>; the extrinsics are
/// options.T_body_cam when given, else aploop_T_BS when present, else T_BS.
EurocDataset open_euroc(const std::filesystem::path& dir, const EurocOptions& options = {});

}  // namespace aploop::vo
