#include "aploop/vo/vi_initialisation.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <limits>

#include "aploop/core/error.hpp"
#include "aploop/core/lie.hpp"
#include "aploop/core/validate.hpp"

namespace aploop::vo {

std::string ViInitOptions::validate(std::string_view owner) const {
  Validator v(owner);
  v.positive("gravity", gravity)
      .non_negative("gyro_iterations", gyro_iterations)
      .non_negative("gravity_iterations", gravity_iterations)
      .non_negative("min_conditioning", min_conditioning);
  if (v.message().empty()) return noise.validate(std::string(owner) + ".noise");
  return v.message();
}

namespace {

std::vector<ImuPreintegration> preintegrate(std::span<const ViKeyframe> kf,
                                            std::span<const ImuSample> imu,
                                            const Eigen::Vector3d& bg,
                                            const PreintegrationNoise& noise) {
  std::vector<ImuPreintegration> out;
  out.reserve(kf.size() - 1);
  for (std::size_t k = 0; k + 1 < kf.size(); ++k) {
    out.push_back(
        ImuPreintegration::between(imu, kf[k].t, kf[k + 1].t, bg, Eigen::Vector3d::Zero(), noise));
  }
  return out;
}

// Linear system of step 2 (free gravity, `tangent` empty) or step 3
// (gravity = g0 + B w). Unknowns [v_0 .. v_n-1, g or w, s]; per pair
//   v_i dt + 1/2 g dt^2 - s (p_j - p_i) = -R_i Delta p,
//   v_j - v_i - g dt                    =  R_i Delta v.
struct LinearSolve {
  Eigen::VectorXd x;
  double conditioning = 0;
};

LinearSolve solve_linear(std::span<const ViKeyframe> kf, const std::vector<ImuPreintegration>& pre,
                         const Eigen::Vector3d& g0, const Eigen::Matrix<double, 3, 2>* tangent) {
  const int n = static_cast<int>(kf.size());
  const int ng = tangent ? 2 : 3;
  const int cols = 3 * n + ng + 1;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(6 * (n - 1), cols);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(6 * (n - 1));
  for (int k = 0; k + 1 < n; ++k) {
    const ImuPreintegration& P = pre[static_cast<std::size_t>(k)];
    const double dt = P.dt();
    const Eigen::Matrix3d& Ri = kf[static_cast<std::size_t>(k)].R_vo_body;
    const int r = 6 * k;
    const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
    // Gravity enters as G g, with G the identity (free) or B (tangent) after
    // moving the known g0 to the right-hand side.
    const Eigen::MatrixXd G = tangent ? Eigen::MatrixXd(*tangent) : Eigen::MatrixXd(I);
    const Eigen::Vector3d gk = tangent ? g0 : Eigen::Vector3d::Zero();
    A.block(r, 3 * k, 3, 3) = I * dt;
    A.block(r, 3 * n, 3, ng) = 0.5 * dt * dt * G;
    A.block(r, cols - 1, 3, 1) = -(kf[static_cast<std::size_t>(k + 1)].p_vo_body -
                                   kf[static_cast<std::size_t>(k)].p_vo_body);
    b.segment<3>(r) = -Ri * P.delta_p() - 0.5 * dt * dt * gk;
    A.block(r + 3, 3 * k, 3, 3) = -I;
    A.block(r + 3, 3 * (k + 1), 3, 3) = I;
    A.block(r + 3, 3 * n, 3, ng) = -dt * G;
    b.segment<3>(r + 3) = Ri * P.delta_v() + dt * gk;
  }
  // Columns scaled to unit norm so the conditioning says something about
  // the motion, not the units.
  Eigen::VectorXd scale(cols);
  for (int c = 0; c < cols; ++c) {
    const double nrm = A.col(c).norm();
    scale(c) = nrm > 0 ? 1.0 / nrm : 1.0;
  }
  const Eigen::MatrixXd As = A * scale.asDiagonal();
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(As, Eigen::ComputeThinU | Eigen::ComputeThinV);
  LinearSolve out;
  out.x = scale.asDiagonal() * svd.solve(b);
  const auto& sv = svd.singularValues();
  out.conditioning = sv(0) > 0 ? sv(sv.size() - 1) / sv(0) : 0.0;
  return out;
}

Eigen::Matrix<double, 3, 2> tangent_basis(const Eigen::Vector3d& g) {
  const Eigen::Vector3d u = g.normalized();
  const Eigen::Vector3d a =
      std::abs(u.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d b1 = (a - u * u.dot(a)).normalized();
  Eigen::Matrix<double, 3, 2> B;
  B.col(0) = b1;
  B.col(1) = u.cross(b1);
  return B;
}

}  // namespace

ViInitResult initialise_visual_inertial(std::span<const ViKeyframe> kf,
                                        std::span<const ImuSample> imu,
                                        const ViInitOptions& options,
                                        const Eigen::Vector3d& gyro_bias_guess) {
  require_valid(options.validate());
  require(kf.size() >= 3, "vi_init: needs at least 3 keyframes");
  for (std::size_t k = 0; k < kf.size(); ++k) {
    require(std::isfinite(kf[k].t) && kf[k].R_vo_body.allFinite() && kf[k].p_vo_body.allFinite(),
            "vi_init: non-finite keyframe");
    require(k == 0 || kf[k].t > kf[k - 1].t, "vi_init: keyframe stamps must increase");
  }
  ViInitResult out;

  // 1. Gyro bias. The residual's Jacobian in the bias is
  //    -Jr^-1(r) E^T Jr(dR_dbg dbg) dR_dbg; re-integrating after each step
  //    keeps the linearisation point at the estimate.
  Eigen::Vector3d bg = gyro_bias_guess;
  std::vector<ImuPreintegration> pre = preintegrate(kf, imu, bg, options.noise);
  for (int it = 0; it < options.gyro_iterations; ++it) {
    Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    for (std::size_t k = 0; k + 1 < kf.size(); ++k) {
      const Eigen::Matrix3d E =
          pre[k].delta_R().transpose() * kf[k].R_vo_body.transpose() * kf[k + 1].R_vo_body;
      const Eigen::Vector3d r = so3::log(E);
      const Eigen::Matrix3d J = -so3::right_jacobian_inverse(r) * E.transpose() * pre[k].dR_dbg();
      H += J.transpose() * J;
      g += J.transpose() * r;
    }
    const Eigen::LDLT<Eigen::Matrix3d> ldlt(H);
    require(ldlt.info() == Eigen::Success && H.determinant() > 0,
            "vi_init: the keyframe rotations do not constrain the gyro bias");
    bg -= ldlt.solve(g);
    pre = preintegrate(kf, imu, bg, options.noise);
  }
  double sq = 0;
  for (std::size_t k = 0; k + 1 < kf.size(); ++k) {
    sq += so3::log(Eigen::Matrix3d(pre[k].delta_R().transpose() * kf[k].R_vo_body.transpose() *
                                   kf[k + 1].R_vo_body))
              .squaredNorm();
  }
  out.gyro_bias = bg;
  out.rotation_rms = std::sqrt(sq / static_cast<double>(kf.size() - 1));

  // 2. Velocities, gravity, scale.
  const int n = static_cast<int>(kf.size());
  LinearSolve lin = solve_linear(kf, pre, Eigen::Vector3d::Zero(), nullptr);
  Eigen::Vector3d g = lin.x.segment<3>(3 * n);
  out.gravity_unrefined = g.norm();
  require(g.norm() > 0.1 * options.gravity,
          "vi_init: no gravity direction from the linear solve (too little motion)");

  // 3. Gravity on its sphere: g = |g| (g0 + B w) normalised, each time with
  //    velocities and scale solved again. Without refinement the free
  //    solve is the answer.
  const bool refine = options.gravity_iterations > 0;
  if (refine) g = g.normalized() * options.gravity;
  for (int it = 0; it < options.gravity_iterations; ++it) {
    const Eigen::Matrix<double, 3, 2> B = tangent_basis(g);
    lin = solve_linear(kf, pre, g, &B);
    g = (g + B * lin.x.segment<2>(3 * n)).normalized() * options.gravity;
  }
  out.gravity_vo = g;
  out.scale = lin.x(lin.x.size() - 1);
  out.conditioning = lin.conditioning;
  out.velocities.resize(kf.size());
  for (int k = 0; k < n; ++k) out.velocities[static_cast<std::size_t>(k)] = lin.x.segment<3>(3 * k);
  require(out.conditioning >= options.min_conditioning, [&] {
    return "vi_init: the motion does not make scale and gravity observable (conditioning " +
           std::to_string(out.conditioning) + " below " + std::to_string(options.min_conditioning) +
           ")";
  });
  require(std::isfinite(out.scale) && out.scale > 0,
          "vi_init: the linear solve gave a non-positive scale");
  out.R_world_vo = Eigen::Quaterniond::FromTwoVectors(out.gravity_vo, Eigen::Vector3d(0, 0, -1))
                       .toRotationMatrix();
  return out;
}

std::string ViRefineOptions::validate(std::string_view owner) const {
  Validator v(owner);
  v.positive("iterations", iterations)
      .positive("gyro_bias_sigma", gyro_bias_sigma)
      .positive("accel_bias_sigma", accel_bias_sigma)
      .non_negative("vo_position_sigma", vo_position_sigma);
  return v.message();
}

ViRefineResult refine_visual_inertial(std::span<const ViKeyframe> kf,
                                      std::span<const ImuSample> imu, const ViInitResult& init,
                                      const ViInitOptions& options, const ViRefineOptions& refine) {
  require_valid(options.validate());
  require_valid(refine.validate());
  require(kf.size() >= 3 && init.velocities.size() == kf.size(),
          "vi_refine: needs the initialisation of the same (>= 3) keyframes");
  const int n = static_cast<int>(kf.size());
  // The deltas stay linearised at the initial biases; the first-order bias
  // update of the residual follows the estimate.
  const std::vector<ImuPreintegration> pre = preintegrate(kf, imu, init.gyro_bias, options.noise);
  std::vector<Eigen::Matrix<double, 9, 9>> info;
  for (const auto& P : pre) {
    // The covariance is singular only for a noise-free IMU; a floor keeps
    // the weights finite then.
    Matrix9d S = P.covariance() + 1e-12 * Matrix9d::Identity();
    S.block<3, 3>(6, 6).diagonal().array() +=
        2 * refine.vo_position_sigma * refine.vo_position_sigma;
    info.push_back(S.inverse());
  }
  // Unknowns: [v_0 .. v_n-1 | w (gravity tangent, 2) | s | bg | ba].
  const int iw = 3 * n, is = iw + 2, ibg = is + 1, iba = ibg + 3, dim = iba + 3;
  std::vector<Eigen::Vector3d> v = init.velocities;
  Eigen::Vector3d g = init.gravity_vo.normalized() * options.gravity;
  double s = init.scale;
  Eigen::Vector3d bg = init.gyro_bias, ba = Eigen::Vector3d::Zero();
  auto state = [&](int k) {
    NavState x;
    x.R = kf[static_cast<std::size_t>(k)].R_vo_body;
    x.p = s * kf[static_cast<std::size_t>(k)].p_vo_body;
    x.v = v[static_cast<std::size_t>(k)];
    x.bg = bg;
    x.ba = ba;
    return x;
  };
  const double wg = 1.0 / (refine.gyro_bias_sigma * refine.gyro_bias_sigma);
  const double wa = 1.0 / (refine.accel_bias_sigma * refine.accel_bias_sigma);
  auto cost = [&] {
    double c = wg * (bg - init.gyro_bias).squaredNorm() + wa * ba.squaredNorm();
    for (int k = 0; k + 1 < n; ++k) {
      const Vector9d r = pre[static_cast<std::size_t>(k)].residual(state(k), state(k + 1), g).r;
      c += r.dot(info[static_cast<std::size_t>(k)] * r);
    }
    return c;
  };
  ViRefineResult out;
  out.cost_before = cost();
  for (int it = 0; it < refine.iterations; ++it) {
    const Eigen::Matrix<double, 3, 2> B = tangent_basis(g);
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(dim, dim);
    Eigen::VectorXd b = Eigen::VectorXd::Zero(dim);
    for (int k = 0; k + 1 < n; ++k) {
      const ImuPreintegration& P = pre[static_cast<std::size_t>(k)];
      const PreintegrationResidual res = P.residual(state(k), state(k + 1), g);
      Eigen::MatrixXd J = Eigen::MatrixXd::Zero(9, dim);
      J.block<9, 3>(0, 3 * k) = res.J_i.block<9, 3>(0, 3);
      J.block<9, 3>(0, 3 * (k + 1)) += res.J_j.block<9, 3>(0, 3);
      // Gravity: r_v = R_i^T (.. - g dt), r_p = R_i^T (.. - g dt^2 / 2).
      const Eigen::Matrix3d RiT = kf[static_cast<std::size_t>(k)].R_vo_body.transpose();
      const double dt = P.dt();
      Eigen::Matrix<double, 9, 3> Jg = Eigen::Matrix<double, 9, 3>::Zero();
      Jg.block<3, 3>(3, 0) = -RiT * dt;
      Jg.block<3, 3>(6, 0) = -0.5 * RiT * dt * dt;
      J.block<9, 2>(0, iw) = Jg * options.gravity * B;
      J.col(is) = res.J_i.block<9, 3>(0, 6) * kf[static_cast<std::size_t>(k)].p_vo_body +
                  res.J_j.block<9, 3>(0, 6) * kf[static_cast<std::size_t>(k + 1)].p_vo_body;
      J.block<9, 3>(0, ibg) = res.J_i.block<9, 3>(0, 9);
      J.block<9, 3>(0, iba) = res.J_i.block<9, 3>(0, 12);
      const Eigen::MatrixXd JtW = J.transpose() * info[static_cast<std::size_t>(k)];
      H += JtW * J;
      b += JtW * res.r;
    }
    H.block<3, 3>(ibg, ibg) += wg * Eigen::Matrix3d::Identity();
    b.segment<3>(ibg) += wg * (bg - init.gyro_bias);
    H.block<3, 3>(iba, iba) += wa * Eigen::Matrix3d::Identity();
    b.segment<3>(iba) += wa * ba;
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(H);
    const Eigen::VectorXd dx = ldlt.solve(-b);
    require(dx.allFinite(), "vi_refine: the normal equations are singular");
    out.scale_sigma = std::sqrt(std::max(0.0, ldlt.solve(Eigen::VectorXd::Unit(dim, is))(is)));
    for (int k = 0; k < n; ++k) v[static_cast<std::size_t>(k)] += dx.segment<3>(3 * k);
    g = (g / options.gravity + B * dx.segment<2>(iw)).normalized() * options.gravity;
    s += dx(is);
    bg += dx.segment<3>(ibg);
    ba += dx.segment<3>(iba);
    if (dx.norm() < 1e-10) break;
  }
  require(std::isfinite(s) && s > 0, "vi_refine: the refinement gave a non-positive scale");
  out.cost_after = cost();
  out.state = init;
  out.state.velocities = v;
  out.state.gravity_vo = g;
  out.state.scale = s;
  out.state.gyro_bias = bg;
  out.state.R_world_vo =
      Eigen::Quaterniond::FromTwoVectors(g, Eigen::Vector3d(0, 0, -1)).toRotationMatrix();
  out.accel_bias = ba;
  return out;
}

double scale_sensitivity_to_accel_bias(std::span<const ViKeyframe> keyframes,
                                       std::span<const ImuSample> imu, double scale,
                                       double accel_bias_sigma, const ViInitOptions& options) {
  require(!keyframes.empty() && scale > 0,
          "scale_sensitivity_to_accel_bias: no keyframes or scale");
  // Only the samples the solve uses (a run's IMU is the whole flight).
  const double from = keyframes.front().t - 0.1, to = keyframes.back().t + 0.1;
  std::vector<ImuSample> span;
  for (const auto& s : imu) {
    if (s.t >= from && s.t <= to) span.push_back(s);
  }
  double var = 0;
  for (int axis = 0; axis < 3; ++axis) {
    std::vector<ImuSample> shifted = span;
    for (auto& s : shifted) s.accel(axis) += accel_bias_sigma;
    try {
      const double ds = initialise_visual_inertial(keyframes, shifted, options).scale - scale;
      var += ds * ds;
    } catch (const Error&) {
      return std::numeric_limits<double>::infinity();
    }
  }
  return std::sqrt(var) / scale;
}

}  // namespace aploop::vo
