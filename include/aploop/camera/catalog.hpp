#pragma once
// Named cameras with their mounting on the robot, used by `aploop sim` and
// the tests. The body frame is x forward, y left, z up (the IMU frame).
// - cata480: the thesis-like 480x480 hyperbolic-mirror camera, mirror axis up.
// - poly640: a 640x480 polynomial camera resembling the public UZH synthetic
//   catadioptric camera (a0 = -70.2558, a1 = 0, a2 = 5.4332e-4,
//   a3 = 2.1029e-5, a4 = -8.5431e-9, centre at the image centre).
// - omni480: the unified-model twin of cata480 (exactly the same images).
// - pinhole640, fisheye480, equirect960: forward-looking peer views.

#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "aploop/camera/camera_model.hpp"

namespace aploop::camera {

struct MountedCamera {
  std::string name;
  std::unique_ptr<CameraModel> model;
  Eigen::Isometry3d T_body_cam = Eigen::Isometry3d::Identity();
  std::string description;
};

/// Names accepted by make_camera, in a stable order.
std::vector<std::string> camera_names();

/// Builds a named camera; throws Error listing the valid names otherwise.
MountedCamera make_camera(const std::string& name);

}  // namespace aploop::camera
