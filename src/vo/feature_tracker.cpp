#include "aploop/vo/feature_tracker.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/video/tracking.hpp>

#include "aploop/core/error.hpp"
#include "aploop/core/validate.hpp"

namespace aploop::vo {

std::string TrackerOptions::validate(std::string_view owner) const {
  Validator v(owner);
  v.check(window_px >= 5 && window_px % 2 == 1, "window_px", window_px, "odd and >= 5")
      .in_range("levels", levels, 0, 6)
      .positive("fb_max_px", fb_max_px)
      .positive("max_patch_error", max_patch_error)
      .positive("max_iterations", max_iterations)
      .positive("epsilon", epsilon)
      .non_negative("warp_min", warp_min);
  return v.message();
}

FeatureTracker::FeatureTracker(const cv::Mat& mask, const TrackerOptions& options)
    : options_(options), mask_(mask) {
  require_valid(options.validate());
}

Pyramid FeatureTracker::build(const cv::Mat& grey) const {
  Pyramid p;
  cv::buildOpticalFlowPyramid(grey, p.levels, {options_.window_px, options_.window_px},
                              options_.levels, true);
  return p;
}

namespace {

// Bilinear sample of an 8-bit image, coordinates clamped to the image (the
// coarse levels' windows may reach past the border, as OpenCV's reflected
// pyramid borders do).
float sample(const cv::Mat& img, float x, float y) {
  x = std::clamp(x, 0.0f, static_cast<float>(img.cols - 1));
  y = std::clamp(y, 0.0f, static_cast<float>(img.rows - 1));
  const int x0 = std::min(static_cast<int>(x), img.cols - 2);
  const int y0 = std::min(static_cast<int>(y), img.rows - 2);
  const float fx = x - static_cast<float>(x0), fy = y - static_cast<float>(y0);
  const unsigned char* r0 = img.ptr<unsigned char>(y0) + x0;
  const unsigned char* r1 = img.ptr<unsigned char>(y0 + 1) + x0;
  return (1 - fy) * ((1 - fx) * r0[0] + fx * r0[1]) + fy * ((1 - fx) * r1[0] + fx * r1[1]);
}

// Calls f(k, I(q + u) - T(u)) for the window's pixels u (k = row-major
// index, T with a one-pixel border of width ext). Every pixel of the window
// shares the fractional part of q, so inside the image the bilinear weights
// are computed once; near the border each sample is clamped.
template <typename F>
void window_difference(const cv::Mat& img, const cv::Point2f& q, int half,
                       const std::vector<float>& T, int ext, F&& f) {
  const int side = 2 * half + 1;
  const float x = q.x - static_cast<float>(half), y = q.y - static_cast<float>(half);
  const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
  auto tmpl = [&](int u, int v) { return T[static_cast<std::size_t>((v + 1) * ext + u + 1)]; };
  if (x0 >= 0 && y0 >= 0 && x0 + side < img.cols && y0 + side < img.rows) {
    const float fx = x - static_cast<float>(x0), fy = y - static_cast<float>(y0);
    const float w00 = (1 - fx) * (1 - fy), w01 = fx * (1 - fy), w10 = (1 - fx) * fy, w11 = fx * fy;
    for (int v = 0; v < side; ++v) {
      const unsigned char* r0 = img.ptr<unsigned char>(y0 + v) + x0;
      const unsigned char* r1 = img.ptr<unsigned char>(y0 + v + 1) + x0;
      for (int u = 0; u < side; ++u) {
        const float i = w00 * r0[u] + w01 * r0[u + 1] + w10 * r1[u] + w11 * r1[u + 1];
        f(static_cast<std::size_t>(v * side + u), i - tmpl(u, v));
      }
    }
    return;
  }
  for (int v = 0; v < side; ++v) {
    for (int u = 0; u < side; ++u) {
      const float i = sample(img, x + static_cast<float>(u), y + static_cast<float>(v));
      f(static_cast<std::size_t>(v * side + u), i - tmpl(u, v));
    }
  }
}

float max_off_identity(const cv::Matx22f& A) {
  return std::max(
      {std::abs(A(0, 0) - 1), std::abs(A(0, 1)), std::abs(A(1, 0)), std::abs(A(1, 1) - 1)});
}

}  // namespace

bool FeatureTracker::track_warped(const Pyramid& a, const Pyramid& b, const cv::Point2f& p,
                                  const cv::Matx22f& warp, cv::Point2f& q, float& error) const {
  // build() keeps the derivatives: image of level l at 2 l.
  const int top = std::min({options_.levels, static_cast<int>(a.levels.size()) / 2 - 1,
                            static_cast<int>(b.levels.size()) / 2 - 1});
  const float det = warp(0, 0) * warp(1, 1) - warp(0, 1) * warp(1, 0);
  if (top < 0 || !std::isfinite(det) || std::abs(det) < 0.1f) return false;
  const cv::Matx22f inv = warp.inv();
  const int half = options_.window_px / 2, side = 2 * half + 1, ext = side + 2;
  std::vector<float> T(static_cast<std::size_t>(ext * ext));
  std::vector<float> gx(static_cast<std::size_t>(side * side)), gy(gx.size());
  cv::Point2f ql = q * (1.0f / static_cast<float>(1 << top));
  for (int l = top; l >= 0; --l) {
    const cv::Mat& Ia = a.levels[static_cast<std::size_t>(2 * l)];
    const cv::Mat& Ib = b.levels[static_cast<std::size_t>(2 * l)];
    const float s = 1.0f / static_cast<float>(1 << l);
    const cv::Point2f pl = p * s;
    // Template in the frame of the next image: T(u) = I_a(p + warp^-1 u),
    // with a one-pixel border for its central-difference gradient.
    for (int v = -half - 1; v <= half + 1; ++v) {
      for (int u = -half - 1; u <= half + 1; ++u) {
        const cv::Vec2f o = inv * cv::Vec2f(static_cast<float>(u), static_cast<float>(v));
        T[static_cast<std::size_t>((v + half + 1) * ext + u + half + 1)] =
            sample(Ia, pl.x + o[0], pl.y + o[1]);
      }
    }
    double h11 = 0, h12 = 0, h22 = 0;
    for (int v = 0; v < side; ++v) {
      for (int u = 0; u < side; ++u) {
        const std::size_t c = static_cast<std::size_t>((v + 1) * ext + u + 1);
        const std::size_t k = static_cast<std::size_t>(v * side + u);
        gx[k] = 0.5f * (T[c + 1] - T[c - 1]);
        gy[k] =
            0.5f * (T[c + static_cast<std::size_t>(ext)] - T[c - static_cast<std::size_t>(ext)]);
        h11 += gx[k] * gx[k];
        h12 += gx[k] * gy[k];
        h22 += gy[k] * gy[k];
      }
    }
    const double hdet = h11 * h22 - h12 * h12;
    // OpenCV's minEigThreshold test in spirit: a flat patch has no position.
    if (!(hdet > 1e-4 * side * side * side * side)) return false;
    // Inverse compositional: the Hessian of the template is fixed; each
    // step finds d with T(u + d) ~ I_b(q + u) and moves q by -d.
    for (int it = 0; it < options_.max_iterations; ++it) {
      double b1 = 0, b2 = 0;
      window_difference(Ib, ql, half, T, ext, [&](std::size_t k, float e) {
        b1 += gx[k] * e;
        b2 += gy[k] * e;
      });
      const double dx = (h22 * b1 - h12 * b2) / hdet, dy = (h11 * b2 - h12 * b1) / hdet;
      ql.x -= static_cast<float>(dx);
      ql.y -= static_cast<float>(dy);
      if (!std::isfinite(ql.x) || !std::isfinite(ql.y)) return false;
      if (dx * dx + dy * dy < options_.epsilon * options_.epsilon) break;
    }
    if (l > 0) ql *= 2.0f;
    if (l == 0) {
      double sum = 0;
      window_difference(Ib, ql, half, T, ext, [&](std::size_t, float e) { sum += std::abs(e); });
      error = static_cast<float>(sum / (side * side));
      if (ql.x < 0 || ql.y < 0 || ql.x > static_cast<float>(Ib.cols - 1) ||
          ql.y > static_cast<float>(Ib.rows - 1)) {
        return false;
      }
    }
  }
  q = ql;
  return true;
}

std::vector<unsigned char> FeatureTracker::track(const Pyramid& prev, const Pyramid& next,
                                                 const std::vector<cv::Point2f>& from,
                                                 std::vector<cv::Point2f>& to,
                                                 const std::vector<cv::Matx22f>* warps) const {
  std::vector<unsigned char> keep(from.size(), 0);
  if (from.empty()) return keep;
  require(to.size() == from.size(), "feature tracker: initial guesses do not match the points");
  require(warps == nullptr || warps->size() == from.size(),
          "feature tracker: warps do not match the points");
  const std::size_t n = from.size();
  std::vector<unsigned char> warped(n, 0);
  std::vector<std::size_t> plain;
  plain.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (warps && max_off_identity((*warps)[i]) > options_.warp_min) {
      warped[i] = 1;
    } else {
      plain.push_back(i);
    }
  }
  const double fb2 = options_.fb_max_px * options_.fb_max_px;
  std::vector<unsigned char> ok(n, 0);
  std::vector<float> forward_error(n, 0);
  std::vector<cv::Point2f> back(n);
  if (!plain.empty()) {
    const cv::TermCriteria criteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS,
                                    options_.max_iterations, options_.epsilon);
    const cv::Size win(options_.window_px, options_.window_px);
    std::vector<cv::Point2f> f, t;
    f.reserve(plain.size());
    t.reserve(plain.size());
    for (std::size_t i : plain) {
      f.push_back(from[i]);
      t.push_back(to[i]);
    }
    std::vector<unsigned char> status, back_status;
    std::vector<float> ferr, berr;
    cv::calcOpticalFlowPyrLK(prev.levels, next.levels, f, t, status, ferr, win, options_.levels,
                             criteria, cv::OPTFLOW_USE_INITIAL_FLOW);
    std::vector<cv::Point2f> bk = f;
    cv::calcOpticalFlowPyrLK(next.levels, prev.levels, t, bk, back_status, berr, win,
                             options_.levels, criteria, cv::OPTFLOW_USE_INITIAL_FLOW);
    for (std::size_t k = 0; k < plain.size(); ++k) {
      const std::size_t i = plain[k];
      to[i] = t[k];
      back[i] = bk[k];
      forward_error[i] = ferr[k];
      ok[i] = status[k] && back_status[k];
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!warped[i]) continue;
    const cv::Matx22f& A = (*warps)[i];
    float err_back = 0;
    cv::Point2f bk = from[i];
    ok[i] = track_warped(prev, next, from[i], A, to[i], forward_error[i]) &&
            track_warped(next, prev, to[i], A.inv(), bk, err_back);
    back[i] = bk;
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!ok[i] || forward_error[i] > options_.max_patch_error) continue;
    const cv::Point2f d = back[i] - from[i];
    if (d.dot(d) > fb2) continue;
    const int x = static_cast<int>(std::lround(to[i].x));
    const int y = static_cast<int>(std::lround(to[i].y));
    if (x < 0 || y < 0 || x >= mask_.cols || y >= mask_.rows) continue;
    if (mask_.at<unsigned char>(y, x) == 0) continue;
    keep[i] = 1;
  }
  return keep;
}

}  // namespace aploop::vo
