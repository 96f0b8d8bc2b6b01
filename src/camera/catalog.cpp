#include "aploop/camera/catalog.hpp"

#include <numbers>

#include "aploop/camera/equidistant.hpp"
#include "aploop/camera/equirectangular.hpp"
#include "aploop/camera/hyperbolic.hpp"
#include "aploop/camera/pinhole.hpp"
#include "aploop/camera/polynomial.hpp"
#include "aploop/camera/unified.hpp"
#include "aploop/core/error.hpp"

namespace aploop::camera {
namespace {

// Forward-looking OpenCV camera (z forward, x right, y down) on an x-forward,
// y-left, z-up body.
Eigen::Isometry3d forward_mount() {
  Eigen::Matrix3d R;
  R.col(0) = Eigen::Vector3d(0, -1, 0);
  R.col(1) = Eigen::Vector3d(0, 0, -1);
  R.col(2) = Eigen::Vector3d(1, 0, 0);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  return T;
}

}  // namespace

std::vector<std::string> camera_names() {
  return {"cata480", "poly640", "omni480", "pinhole640", "fisheye480", "equirect960"};
}

MountedCamera make_camera(const std::string& name) {
  MountedCamera m;
  m.name = name;
  if (name == "cata480" || name == "omni480") {
    const HyperbolicParams p;  // defaults: the thesis-like mirror
    auto hyper = std::make_unique<HyperbolicCamera>(p);
    // Camera-frame origin = F1, eps above the robot origin (midpoint of the foci).
    m.T_body_cam.translation() = hyper->viewpoint_in_robot();
    if (name == "cata480") {
      m.description = "hyperbolic mirror a=0.021 m b=0.018 m, 480x480, mirror axis up";
      m.model = std::move(hyper);
    } else {
      auto uni = std::make_unique<UnifiedCamera>(hyper->to_unified());
      uni->set_annulus(hyper->annulus());
      Eigen::Matrix3d R;  // unified axes in hyperbolic axes (involution)
      R << 0, 1, 0, 1, 0, 0, 0, 0, -1;
      m.T_body_cam.linear() = R;
      m.description = "unified-model (Mei) twin of cata480, xi = a/eps";
      m.model = std::move(uni);
    }
  } else if (name == "poly640") {
    PolynomialParams p;
    p.pol = {-70.2558, 0.0, 5.4332e-4, 2.1029e-5, -8.5431e-9};
    p.width = 640;
    p.height = 480;
    p.xc = 239.5;  // the image centre (row)
    p.yc = 319.5;  // (column)
    auto poly = std::make_unique<PolynomialCamera>(p);
    poly->set_annulus(Annulus{{319.5, 239.5}, 45.0, 235.0});
    m.model = std::move(poly);
    m.description = "UZH-like polynomial catadioptric camera, 640x480, mirror axis up";
  } else if (name == "pinhole640") {
    m.model = std::make_unique<PinholeCamera>(PinholeParams{});
    m.T_body_cam = forward_mount();
    m.description = "ideal pinhole 640x480, 90 deg horizontal field of view, forward";
  } else if (name == "fisheye480") {
    EquidistantParams p;
    p.fx = p.fy = 235.0 / p.max_angle;
    m.model = std::make_unique<EquidistantCamera>(p);
    m.model->set_annulus(Annulus{{p.cx, p.cy}, 0.0, 235.0});
    m.T_body_cam = forward_mount();
    m.description = "equidistant fisheye 480x480, 190 deg field of view, forward";
  } else if (name == "equirect960") {
    m.model = std::make_unique<EquirectangularCamera>(EquirectangularParams{});
    m.T_body_cam = forward_mount();
    m.description = "equirectangular panorama 960x480, centre column looks forward";
  } else {
    std::string names;
    for (const auto& n : camera_names()) names += (names.empty() ? "" : ", ") + n;
    throw Error("unknown camera '" + name + "' (choose " + names + ")");
  }
  return m;
}

}  // namespace aploop::camera
