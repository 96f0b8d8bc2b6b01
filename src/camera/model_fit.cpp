#include "aploop/camera/model_fit.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <vector>

#include "aploop/core/error.hpp"

namespace aploop::camera {
namespace {

struct Sample {
  Eigen::Vector2d pixel;
  Eigen::Vector3d bearing;
};

HyperbolicParams from_xi_f(double xi, double f, double b, const Annulus& ann, int w, int h) {
  HyperbolicParams p;
  p.b = b;
  p.a = xi * b / std::sqrt(1.0 - xi * xi);  // xi = a / sqrt(a^2 + b^2)
  const double eps = std::sqrt(p.a * p.a + b * b);
  p.scale = b * b / (f * eps);  // f = b^2 / (s eps)
  p.cx = ann.centre.x();
  p.cy = ann.centre.y();
  p.width = w;
  p.height = h;
  p.inner_radius = ann.inner_radius;
  p.outer_radius = ann.outer_radius;
  return p;
}

// Residuals of all samples; invalid projections count as a large error.
Eigen::VectorXd residuals(const std::vector<Sample>& s, const HyperbolicParams& p) {
  HyperbolicParams q = p;
  q.inner_radius = 0.0;  // judge the geometry, not the mask
  q.outer_radius = 1e9;
  q.width = q.height = 100000;
  q.cx = p.cx + 50000 - p.width / 2.0;  // keep every pixel inside the (virtual) image
  q.cy = p.cy + 50000 - p.height / 2.0;
  const HyperbolicCamera cam(q);
  const Eigen::Vector2d shift(q.cx - p.cx, q.cy - p.cy);
  Eigen::VectorXd r(2 * s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    const Projection pr = cam.project(s[i].bearing);
    const Eigen::Vector2d e =
        pr.valid ? Eigen::Vector2d(pr.pixel - shift - s[i].pixel) : Eigen::Vector2d(1e3, 1e3);
    r.segment<2>(2 * i) = e;
  }
  return r;
}

}  // namespace

HyperbolicFit fit_hyperbolic(const CameraModel& target, double b) {
  require(target.annulus().has_value(), "fit_hyperbolic: the target camera needs a mask annulus");
  require(b > 0.0, "fit_hyperbolic: b must be > 0");
  const Annulus ann = *target.annulus();
  std::vector<Sample> samples;
  for (double r = ann.inner_radius + 1.0; r < ann.outer_radius; r += 6.0) {
    for (double a = 0.0; a < 2 * M_PI; a += 0.3) {
      const Eigen::Vector2d px = ann.centre + r * Eigen::Vector2d(std::cos(a), std::sin(a));
      const Bearing bb = target.unproject(px);
      if (bb.valid) samples.push_back({px, bb.bearing});
    }
  }
  require(samples.size() >= 10, "fit_hyperbolic: too few valid pixels in the target's mask");
  auto cost = [&](double xi, double logf) {
    return residuals(samples,
                     from_xi_f(xi, std::exp(logf), b, ann, target.width(), target.height()))
        .squaredNorm();
  };
  // Coarse grid, then Levenberg-Marquardt with numeric derivatives.
  double best_xi = 0.5, best_lf = std::log(100.0), best = 1e300;
  for (double xi = 0.05; xi < 0.99; xi += 0.02) {
    for (double lf = std::log(10.0); lf < std::log(2000.0); lf += 0.05) {
      const double c = cost(xi, lf);
      if (c < best) {
        best = c;
        best_xi = xi;
        best_lf = lf;
      }
    }
  }
  Eigen::Vector2d x(best_xi, best_lf);
  double lambda = 1e-3;
  for (int it = 0; it < 100; ++it) {
    auto eval = [&](const Eigen::Vector2d& v) {
      return residuals(samples,
                       from_xi_f(v[0], std::exp(v[1]), b, ann, target.width(), target.height()));
    };
    const Eigen::VectorXd r0 = eval(x);
    Eigen::MatrixXd J(r0.size(), 2);
    for (int k = 0; k < 2; ++k) {
      Eigen::Vector2d d = Eigen::Vector2d::Zero();
      d[k] = 1e-7;
      J.col(k) = (eval(x + d) - eval(x - d)) / 2e-7;
    }
    const Eigen::Matrix2d H = J.transpose() * J;
    const Eigen::Vector2d g = J.transpose() * r0;
    bool improved = false;
    for (int tries = 0; tries < 10 && !improved; ++tries) {
      Eigen::Matrix2d A = H;
      A.diagonal() *= 1.0 + lambda;
      const Eigen::Vector2d step = -A.ldlt().solve(g);
      Eigen::Vector2d next = x + step;
      next[0] = std::clamp(next[0], 1e-3, 0.999);
      if (eval(next).squaredNorm() < r0.squaredNorm()) {
        x = next;
        lambda *= 0.3;
        improved = true;
        if (step.norm() < 1e-12) it = 1000;
      } else {
        lambda *= 10.0;
      }
    }
    if (!improved) break;
  }
  HyperbolicFit fit;
  fit.params = from_xi_f(x[0], std::exp(x[1]), b, ann, target.width(), target.height());
  const Eigen::VectorXd r = residuals(samples, fit.params);
  fit.samples = static_cast<int>(samples.size());
  fit.rms_px = std::sqrt(r.squaredNorm() / samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i)
    fit.max_px = std::max(fit.max_px, r.segment<2>(2 * i).norm());
  return fit;
}

}  // namespace aploop::camera
