#include "bearing_factor.hpp"

#include <cmath>

namespace aploop::vo {
namespace {

// Two unit vectors spanning the plane perpendicular to b.
Eigen::Matrix<double, 2, 3> bearing_tangent_basis(const Eigen::Vector3d& b) {
  const Eigen::Vector3d n = b.normalized();
  const Eigen::Vector3d helper =
      std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d e1 = n.cross(helper).normalized();
  const Eigen::Vector3d e2 = n.cross(e1);
  Eigen::Matrix<double, 2, 3> B;
  B.row(0) = e1.transpose();
  B.row(1) = e2.transpose();
  return B;
}

struct BearingResidual {
  Eigen::Vector3d anchor;  // R_bc b_a (body frame)
  Eigen::Matrix3d R_bc;
  Eigen::Vector3d t_bc;
  Eigen::Matrix<double, 2, 3> B;  // tangent basis of b_j, divided by sigma

  template <typename T>
  bool operator()(const T* qa, const T* pa, const T* qj, const T* pj, const T* rho,
                  T* residual) const {
    const Eigen::Map<const Eigen::Quaternion<T>> Ra(qa), Rj(qj);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> ta(pa), tj(pj);
    const Eigen::Matrix<T, 3, 1> tbc = t_bc.cast<T>();
    const Eigen::Matrix<T, 3, 1> h_w = rho[0] * ta + Ra * (rho[0] * tbc + anchor.cast<T>());
    const Eigen::Matrix<T, 3, 1> h_c =
        R_bc.transpose().cast<T>() * (Rj.conjugate() * (h_w - rho[0] * tj) - rho[0] * tbc);
    const T norm = h_c.norm();
    if (!(norm > T(1e-12))) {
      residual[0] = residual[1] = T(0);
      return true;
    }
    const Eigen::Matrix<T, 2, 1> r = B.cast<T>() * (h_c / norm);
    residual[0] = r(0);
    residual[1] = r(1);
    return true;
  }
};

}  // namespace

ceres::CostFunction* make_bearing_cost(const Eigen::Vector3d& anchor_bearing,
                                       const Eigen::Vector3d& observed_bearing,
                                       const Eigen::Isometry3d& T_body_cam, double sigma_rad) {
  auto* f = new BearingResidual{T_body_cam.linear() * anchor_bearing.normalized(),
                                T_body_cam.linear(), T_body_cam.translation(),
                                bearing_tangent_basis(observed_bearing) / sigma_rad};
  return new ceres::AutoDiffCostFunction<BearingResidual, 2, 4, 3, 4, 3, 1>(f);
}

Eigen::Vector2d bearing_error(const Eigen::Vector3d& anchor_bearing,
                              const Eigen::Vector3d& observed_bearing,
                              const Eigen::Isometry3d& T_body_cam,
                              const Eigen::Isometry3d& T_world_anchor_body,
                              const Eigen::Isometry3d& T_world_body_j, double rho) {
  const BearingResidual f{T_body_cam.linear() * anchor_bearing.normalized(), T_body_cam.linear(),
                          T_body_cam.translation(), bearing_tangent_basis(observed_bearing)};
  const Eigen::Quaterniond qa(T_world_anchor_body.linear()), qj(T_world_body_j.linear());
  const Eigen::Vector3d pa = T_world_anchor_body.translation(), pj = T_world_body_j.translation();
  Eigen::Vector2d r;
  f(qa.coeffs().data(), pa.data(), qj.coeffs().data(), pj.data(), &rho, r.data());
  return r;
}

}  // namespace aploop::vo
