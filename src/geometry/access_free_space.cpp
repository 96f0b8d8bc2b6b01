// Our access cones: a direct free-space test (docs/geometry.md, "Our
// method"). The question is the ground truth's own -- can A be translated
// by `travel` along d without entering B? -- asked of what the sensor knows:
//
// 1. B's obstacle region, on a grid of voxel-size cells around A: a cell is
//    B's when one of B's voxels lies within a voxel of its centre, or when
//    it lies behind B's surface (by at most hidden_depth) in some organized
//    view and no view saw it free. This is the space B occupies or may
//    occupy: the back of a one-sided cloud, the top of a lower object under
//    a stacked one, the inside of a container's walls.
// 2. The configuration-space obstacle: every offset (cell - voxel of A) up to
//    travel + a voxel long, quantised on a grid of half a voxel. Moving A by
//    t collides with B iff t is in this set (up to the quantisation).
// 3. A lattice direction d is forbidden when the segment {s d : 0 < s <=
//    travel} meets the C-obstacle (away from the origin cell, which holds
//    the contacts A already has).
// The table is its plane (an infinite slab below height table_margin), and
// a support contact known from the SEM is a horizontal face: A resting on B
// cannot move down, B cannot move up. No normals are estimated, so neither
// one-sided clouds nor sparse thin objects can turn a normal the wrong way.
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <bit>
#include <cmath>
#include <map>
#include <mutex>
#include <numbers>
#include <optional>
#include <tuple>
#include <unordered_set>

#include "access_methods.hpp"
#include "aploop/core/error.hpp"
#include "aploop/geometry/point_index.hpp"

namespace aploop::geometry::detail {

namespace {

struct Box {
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::max());
  Eigen::Vector3f hi = Eigen::Vector3f::Constant(-std::numeric_limits<float>::max());
  void add(const Eigen::Vector3f& p) { lo = lo.cwiseMin(p), hi = hi.cwiseMax(p); }
};

/// Is `x` in the space B may occupy but nobody saw (hidden behind B)?
bool hidden_by(const Observation& obs, std::uint32_t label, const Eigen::Vector3f& x, float margin,
               float depth) {
  bool owned = false;
  for (const auto& v : obs.views) {
    const Probe p = v.probe(x, margin);
    if (p.seen == Seen::kFree) return false;  // some view saw through it
    if ((p.seen == Seen::kSurface || (p.seen == Seen::kHidden && p.behind <= depth)) &&
        p.label == label)
      owned = true;
  }
  return owned;
}

/// Too slender to stand: visible height above 4 times the footprint's
/// smaller width. A uniform block tips once tilted by atan(width / height),
/// 14 deg at this ratio, so it would not stay upright on its own.
bool slender(const std::vector<Eigen::Vector3f>& A, const Eigen::Vector3d& up) {
  const Eigen::Vector3d ax = up.unitOrthogonal(), ay = up.cross(ax);
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  double lo = std::numeric_limits<double>::max(), hi = -lo;
  for (const auto& p : A) {
    mean += Eigen::Vector2d(ax.dot(p.cast<double>()), ay.dot(p.cast<double>()));
    lo = std::min(lo, up.dot(p.cast<double>())), hi = std::max(hi, up.dot(p.cast<double>()));
  }
  mean /= static_cast<double>(A.size());
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const auto& p : A) {
    const Eigen::Vector2d q =
        Eigen::Vector2d(ax.dot(p.cast<double>()), ay.dot(p.cast<double>())) - mean;
    cov += q * q.transpose();
  }
  cov /= static_cast<double>(A.size());
  const Eigen::Vector2d minor =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(cov).eigenvectors().col(0);
  double wlo = std::numeric_limits<double>::max(), whi = -wlo;
  for (const auto& p : A) {
    const double w = minor.dot(Eigen::Vector2d(ax.dot(p.cast<double>()), ay.dot(p.cast<double>())));
    wlo = std::min(wlo, w), whi = std::max(whi, w);
  }
  return hi - lo > 4 * (whi - wlo);
}

/// An object as a solid: below each visible voxel it continues down through
/// space no view saw free (objects stand on something; the part of a knife
/// inside its holder, or of a cup inside a bowl, is hidden by the other
/// object), down to `floor` above the table or to within a voxel of
/// `other`'s voxels, by at most `depth`. The cells it adds.
std::vector<Eigen::Vector3f> solid_below(const Observation& obs,
                                         const std::vector<Eigen::Vector3f>& voxels,
                                         const std::vector<Eigen::Vector3f>& other, double floor,
                                         double depth) {
  std::vector<Eigen::Vector3f> out;
  if (obs.views.empty()) return out;
  const float g = obs.voxel_size;
  const PointIndex io(other, 2 * g);
  const Eigen::Vector3f down = -obs.table.normal.cast<float>();
  for (const auto& p : voxels)
    for (int k = 1; k * g <= depth; ++k) {
      const Eigen::Vector3f q = p + down * (k * g);
      if (obs.table.height(q) < floor + g / 2 || io.any_within(q, g)) break;
      bool seen_free = false;
      for (const auto& v : obs.views) seen_free |= v.probe(q, g).seen == Seen::kFree;
      if (seen_free) break;
      out.push_back(q);
    }
  return out;
}

/// The cells (voxel-grid centres) behind `voxels` along the viewing rays
/// that the object `label` hides and no view sees free, at least `floor`
/// above the table, not within a voxel of `other`, no deeper than the
/// object's largest visible extent (at most `depth`), and within `reach` of
/// `other`'s box (farther cells cannot meet it). A ray's march stops at its
/// first cell that is not the object's: it has left the shadow.
std::vector<Eigen::Vector3f> hidden_behind(const Observation& obs,
                                           const std::vector<Eigen::Vector3f>& voxels,
                                           std::uint32_t label,
                                           const std::vector<Eigen::Vector3f>& other, double floor,
                                           double depth, float reach) {
  std::vector<Eigen::Vector3f> out;
  if (obs.views.empty() || voxels.empty()) return out;
  const float g = obs.voxel_size;
  Box box, near;
  for (const auto& p : voxels) box.add(p);
  for (const auto& q : other) near.add(q);
  near.lo.array() -= reach, near.hi.array() += reach;
  const float deep = std::min(static_cast<float>(depth), (box.hi - box.lo).maxCoeff());
  const PointIndex io(other, 2 * g);
  std::unordered_set<std::int64_t> tried;
  for (const auto& p : voxels) {
    const Eigen::Vector3f ray = (p - obs.viewpoint).normalized();
    for (int k = 1; k * g <= deep; ++k) {
      const Eigen::Vector3f cg = ((p + ray * (k * g)) / g).array().floor();
      const Eigen::Vector3f centre = (cg.array() + 0.5f).matrix() * g;
      if (!(centre.array() >= near.lo.array()).all() || !(centre.array() <= near.hi.array()).all())
        continue;
      const Eigen::Vector3i c = cg.cast<int>();
      const std::int64_t key = (std::int64_t(c.x() & 0x1fffff) << 42) |
                               (std::int64_t(c.y() & 0x1fffff) << 21) |
                               std::int64_t(c.z() & 0x1fffff);
      if (!tried.insert(key).second) continue;
      if (obs.table.height(centre) < floor || io.any_within(centre, g) ||
          !hidden_by(obs, label, centre, g, deep))
        break;
      out.push_back(centre);
    }
  }
  return out;
}

/// The axis along which a slender object inserted into its support is
/// withdrawn, pointing out of the support: the table normal, unless the
/// object's long axis (PCA of its voxels) is well defined (twice as long as
/// wide) and tilted from it by more than twice its own resolution,
/// atan(voxel / length). The voxels resolve the long axis only to 1.4-3.1
/// deg (the knife of geo3, 5 mm voxels: its one-sided faces tilt it), and
/// not at all for a blade about as wide as it stands out of its holder;
/// both are coarser than a slot's play. The table normal is known to about
/// 0.05 deg, and an object that stands in a holder stands upright.
Eigen::Vector3d withdrawal_axis(const std::vector<Eigen::Vector3f>& voxels,
                                const Eigen::Vector3d& up, float voxel) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : voxels) mean += p.cast<double>();
  mean /= static_cast<double>(voxels.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : voxels) {
    const Eigen::Vector3d q = p.cast<double>() - mean;
    cov += q * q.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> pca(cov);
  if (!(pca.eigenvalues()(2) > 4 * pca.eigenvalues()(1))) return up;
  Eigen::Vector3d axis = pca.eigenvectors().col(2);
  if (axis.dot(up) < 0) axis = -axis;
  double lo = std::numeric_limits<double>::max(), hi = -lo;
  for (const auto& p : voxels) {
    const double s = axis.dot(p.cast<double>());
    lo = std::min(lo, s), hi = std::max(hi, s);
  }
  const double resolution = std::atan(voxel / std::max(hi - lo, double(voxel)));
  return std::acos(std::clamp(axis.dot(up), -1.0, 1.0)) <= 2 * resolution ? up : axis;
}

}  // namespace

namespace {

/// For every lattice point, the lattice points within `angle` of it (rings
/// of probes at every lattice spacing, each marking its nearest point).
/// Built once per (N, angle) and shared: dilation is then a table walk.
const std::vector<std::vector<std::uint32_t>>& neighbours(std::size_t n, double angle) {
  static std::mutex mutex;
  static std::map<std::pair<std::size_t, long>, std::vector<std::vector<std::uint32_t>>> cache;
  const std::lock_guard<std::mutex> lock(mutex);
  auto& table = cache[{n, std::lround(angle * 1e6)}];
  if (!table.empty()) return table;
  const auto& lattice = SphereLattice::get(n);
  const double spacing = std::sqrt(4 * std::numbers::pi / static_cast<double>(n));
  const int rings = std::max(1, static_cast<int>(std::ceil(angle / spacing)));
  table.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d& d = lattice.direction(i);
    const Eigen::Vector3d u = d.unitOrthogonal(), w = d.cross(u);
    auto& out = table[i];
    for (int k = 1; k <= rings; ++k) {
      const double r = angle * k / rings;
      const int m = std::max(
          6, static_cast<int>(std::ceil(2 * std::numbers::pi * std::sin(r) / spacing * 1.5)));
      for (int j = 0; j < m; ++j) {
        const double phi = 2 * std::numbers::pi * j / m;
        out.push_back(static_cast<std::uint32_t>(lattice.nearest(
            std::cos(r) * d + std::sin(r) * (std::cos(phi) * u + std::sin(phi) * w))));
      }
    }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
  }
  return table;
}

/// 64 bits of a bit row of `words` words from bit z on (zeros outside).
std::uint64_t bits_at(const std::uint64_t* row, int words, int z) {
  if (z <= -64 || z >= 64 * words) return 0;
  if (z < 0) return row[0] << (-z);
  const int w = z / 64, off = z % 64;
  std::uint64_t v = row[w] >> off;
  if (off != 0 && w + 1 < words) v |= row[w + 1] << (64 - off);
  return v;
}

/// std::round to int for |v| < 2^23, inline (std::round is a library call
/// without SSE 4.1): v - trunc(v) is exact there.
int round_half_away(float v) {
  const int i = static_cast<int>(v);
  const float f = v - static_cast<float>(i);
  return f >= 0.5f ? i + 1 : f <= -0.5f ? i - 1 : i;
}

std::uint64_t reverse_bits(std::uint64_t v) {
  v = ((v >> 1) & 0x5555555555555555ull) | ((v & 0x5555555555555555ull) << 1);
  v = ((v >> 2) & 0x3333333333333333ull) | ((v & 0x3333333333333333ull) << 2);
  v = ((v >> 4) & 0x0f0f0f0f0f0f0f0full) | ((v & 0x0f0f0f0f0f0f0f0full) << 4);
  return __builtin_bswap64(v);
}

template <class Fn>
void for_each_bit(const std::uint64_t* row, int words, Fn&& fn) {
  for (int w = 0; w < words; ++w)
    for (std::uint64_t v = row[w]; v != 0; v &= v - 1) fn(64 * w + std::countr_zero(v));
}

/// Step 3's march depends only on the lattice, the voxel size and the
/// travel: for every direction d, the cells of the fine offset grid (near A)
/// and the bits of the coarse one that its samples s d fall in, in marching
/// order. Built once per (N, voxel, travel) and shared, so that a cone's
/// march is a walk of table lookups with an early exit.
struct MarchTable {
  int R = 0, side = 0, owords = 0;  ///< Coarse grid: offsets up to R voxels, rows of owords words.
  float near = 0, hf = 0;           ///< Fine grid: offsets up to `near`, cells of hf.
  int RF = 0, sf = 0;
  std::vector<std::uint32_t> fine_begin, fine_items;      // CSR by direction
  std::vector<std::uint32_t> coarse_begin, coarse_items;  // bit index into the coarse grid
};

const MarchTable& march_table(std::size_t n, float g, float L) {
  static std::mutex mutex;
  static std::map<std::tuple<std::size_t, float, float>, MarchTable> cache;
  const std::lock_guard<std::mutex> lock(mutex);
  MarchTable& m = cache[{n, g, L}];
  if (!m.fine_begin.empty()) return m;
  m.R = static_cast<int>(std::ceil((L + g) / g));
  m.side = 2 * m.R + 1;
  m.owords = (m.side + 63) / 64;
  m.near = 6 * g, m.hf = g / 4;
  m.RF = static_cast<int>(std::ceil((m.near + g) / m.hf)) + 1, m.sf = 2 * m.RF + 1;
  const int R = m.R, RF = m.RF, sf = m.sf, side = m.side, owords = m.owords;
  const float near = m.near, hf = m.hf;
  const int steps = static_cast<int>(std::ceil(L / (g / 2)));
  const auto& lattice = SphereLattice::get(n);
  m.fine_begin.push_back(0), m.coarse_begin.push_back(0);
  for (std::size_t i = 0; i < lattice.size(); ++i) {
    const Eigen::Vector3f d = lattice.direction(i).cast<float>();
    const auto push = [](std::vector<std::uint32_t>& items, std::uint32_t begin, std::uint32_t v) {
      if (items.size() == begin || items.back() != v)
        items.push_back(v);  // a repeat says nothing new
    };
    // (the expressions of the sampling are those the march was written
    // with: the same float operations give the same cells)
    for (int s = 1; s * hf / 2 <= std::min(L, near + g); ++s) {
      const Eigen::Vector3f t = d * (s * hf / 2);
      const Eigen::Vector3i q = (t / hf).array().round().cast<int>();
      if ((q.array().abs() > RF).any()) continue;
      push(m.fine_items, m.fine_begin.back(),
           static_cast<std::uint32_t>((std::size_t(q.x() + RF) * sf + (q.y() + RF)) * sf +
                                      (q.z() + RF)));
    }
    for (int s = 1; s <= steps; ++s) {
      const float t = std::min(L, s * g / 2);
      if (!(t > near + g)) continue;
      const Eigen::Vector3i k = ((d * t) / g).array().round().cast<int>();
      if ((k.array().abs() > R).any()) continue;
      push(m.coarse_items, m.coarse_begin.back(),
           static_cast<std::uint32_t>((std::size_t(k.x() + R) * side + (k.y() + R)) * owords * 64 +
                                      (k.z() + R)));
    }
    m.fine_begin.push_back(static_cast<std::uint32_t>(m.fine_items.size()));
    m.coarse_begin.push_back(static_cast<std::uint32_t>(m.coarse_items.size()));
  }
  return m;
}

/// The unseen cells that the surface of `voxels` spans: hidden in every
/// view (none saw them free, or missed them), with voxels at least as high
/// on both sides along one table axis, within hidden_depth. A non-convex
/// object (an L-block, a cup) does not span its own hollow, which some view
/// sees free. Cells on the grid lo + g (k + 1/2) of the box [lo, hi], not
/// lower than `floor` above the table, not within a voxel of `exclude`.
std::vector<Eigen::Vector3f> spanned_hidden_cells(const Observation& obs,
                                                  const std::vector<Eigen::Vector3f>& voxels,
                                                  const Eigen::Vector3f& blo,
                                                  const Eigen::Vector3f& bhi, double floor,
                                                  const PointIndex& exclude, double hidden_depth) {
  std::vector<Eigen::Vector3f> out;
  if (obs.views.empty() || voxels.empty() || !(blo.array() <= bhi.array()).all()) return out;
  const float g = obs.voxel_size;
  const Eigen::Vector3d up = obs.table.normal;
  const Eigen::Vector3d ux = up.unitOrthogonal(), uy = up.cross(ux);
  const auto cell2 = [&](const Eigen::Vector3f& p) {
    return std::pair<int, int>(static_cast<int>(std::floor(ux.dot(p.cast<double>()) / g)),
                               static_cast<int>(std::floor(uy.dot(p.cast<double>()) / g)));
  };
  // The highest voxel per table cell, over the cells the voxels cover
  // (-inf: none).
  constexpr double kNone = -std::numeric_limits<double>::infinity();
  int x0 = std::numeric_limits<int>::max(), y0 = x0, x1 = std::numeric_limits<int>::min(), y1 = x1;
  for (const auto& q : voxels) {
    const auto [cx, cy] = cell2(q);
    x0 = std::min(x0, cx), x1 = std::max(x1, cx), y0 = std::min(y0, cy), y1 = std::max(y1, cy);
  }
  const int wx = x1 - x0 + 1, wy = y1 - y0 + 1;
  std::vector<double> top(std::size_t(wx) * wy, kNone);
  for (const auto& q : voxels) {
    const auto [cx, cy] = cell2(q);
    double& t = top[std::size_t(cx - x0) * wy + (cy - y0)];
    t = std::max(t, obs.table.height(q));
  }
  const auto top_at = [&](int cx, int cy) {
    return cx < x0 || cx > x1 || cy < y0 || cy > y1 ? kNone
                                                    : top[std::size_t(cx - x0) * wy + (cy - y0)];
  };
  // A cell c is spanned when, along one table axis, there is a voxel at least
  // as high as c (less half a voxel) within `span` cells on both sides:
  // when hc <= reach(cx, cy), the larger over the two axes of the smaller
  // of the two sides' highest voxels. Outside the voxels' cells there is no
  // voxel on some side along either axis (-inf).
  const int span = static_cast<int>(std::ceil(hidden_depth / g));
  std::vector<double> level(top.size(), kNone);
  for (int cx = x0; cx <= x1; ++cx)
    for (int cy = y0; cy <= y1; ++cy) {
      double side[4] = {kNone, kNone, kNone, kNone};  // +x, -x, +y, -y
      for (int k = 1; k <= span; ++k) {
        side[0] = std::max(side[0], top_at(cx + k, cy));
        side[1] = std::max(side[1], top_at(cx - k, cy));
        side[2] = std::max(side[2], top_at(cx, cy + k));
        side[3] = std::max(side[3], top_at(cx, cy - k));
      }
      level[std::size_t(cx - x0) * wy + (cy - y0)] =
          std::max(std::min(side[0], side[1]), std::min(side[2], side[3]));
    }
  const auto spanned = [&](const Eigen::Vector3f& c) {
    const auto [cx, cy] = cell2(c);
    if (cx < x0 || cx > x1 || cy < y0 || cy > y1) return false;
    const double hc = obs.table.height(c) - g / 2;
    return hc <= level[std::size_t(cx - x0) * wy + (cy - y0)];
  };
  const Eigen::Vector3i nb = ((bhi - blo) / g).array().floor().cast<int>() + 1;
  for (int x = 0; x < nb.x(); ++x)
    for (int y = 0; y < nb.y(); ++y)
      for (int z = 0; z < nb.z(); ++z) {
        const Eigen::Vector3f c = blo + g * Eigen::Vector3f(x + 0.5f, y + 0.5f, z + 0.5f);
        if (obs.table.height(c) < floor || !spanned(c) || exclude.any_within(c, g)) continue;
        bool free = false;
        for (const auto& v : obs.views) {
          const Seen seen = v.probe(c, g).seen;
          if (seen == Seen::kFree || seen == Seen::kUnseen) {
            free = true;
            break;
          }
        }
        if (!free) out.push_back(c);
      }
  return out;
}

}  // namespace

DirectionSet dilate(const DirectionSet& set, double angle) {
  if (!(angle > 0)) return set;
  const auto& table = neighbours(set.size(), angle);
  DirectionSet out = set;
  for (const std::size_t i : set.indices())
    for (const auto j : table[i]) out.set(j);
  return out;
}

ConeResult free_space_cone(const Observation& obs, int a, int b, const ConeOptions& o,
                           const Supports& supports) {
  const auto& A = obs.objects[static_cast<std::size_t>(a)].voxels;
  const auto& lattice = SphereLattice::get(o.directions);
  ConeResult r{DirectionSet(o.directions, true), {}, A.size()};
  const float g = obs.voxel_size;
  const auto L = static_cast<float>(o.travel);
  const Eigen::Vector3d up = obs.table.normal;

  // Supports (from the SEM): a resting contact is a horizontal face.
  const auto known = [&](int k) {
    return k >= 0 && static_cast<std::size_t>(k) < supports.of.size();
  };
  const bool a_on_b = known(a) && supports.of[a] == b;
  const bool b_on_a = known(b) && supports.of[b] == a;
  // A continues down to the top of its support under it, at most.
  // (an object too slender to stand on its own footprint -- a knife, a
  // pen, a spoon -- is inserted into its support instead: it continues down
  // through the space its support hides).
  const bool a_slender = slender(A, up);
  const double floor_height = known(a) && !a_slender ? supports.rest_height[a] : 0.0;
  // A is inserted into B (a knife into its holder), or B into A.
  const bool a_inserted = a_on_b && a_slender;

  // 0. A as a solid: below each visible voxel, A continues down through
  // space no view saw free (objects stand on something; the part of a knife
  // inside its holder, or of a cup inside a bowl, is hidden by the other
  // object), down to the table or to B's points.
  std::vector<Eigen::Vector3f> samples(A.begin(), A.end());
  {
    static const std::vector<Eigen::Vector3f> kNoVoxels;
    const auto below = solid_below(
        obs, A, b == kTable ? kNoVoxels : obs.objects[static_cast<std::size_t>(b)].voxels,
        floor_height, o.hidden_depth);
    samples.insert(samples.end(), below.begin(), below.end());
  }
  // 0b. (span_own_top) A's own top continues under what stands on it: the
  // unseen cells that A's surface spans, as for B below. Without them a box
  // under a stack is only its visible rim, which can pass under the object
  // at the top of the stack (`big box -> can` in geo2).
  if (o.span_own_top && b != kTable && !obs.views.empty()) {
    const PointIndex ib(obs.objects[static_cast<std::size_t>(b)].voxels, 2 * g);
    Box ab;
    for (const auto& p : A) ab.add(p);
    const auto own =
        spanned_hidden_cells(obs, A, ab.lo, ab.hi, floor_height + g / 2, ib, o.hidden_depth);
    samples.insert(samples.end(), own.begin(), own.end());
  }
  // 0c. A's own back: the cells behind A's visible voxels along the viewing
  // rays that A hides and no view sees free, as for B in step 1, but only
  // as deep as A is wide (its largest visible extent): a ball seen from the
  // front is its front half, and moving away from the sensor its hidden back
  // leads. Without it A reaches B up to A's depth later than it does, and a
  // pair apart on the table gets wrong free directions toward B (the most
  // frequent strict miss of the random tables, docs/benchmarks.md). Not for
  // a pair in contact: the space A hides may then be B's (a cube's shadow
  // falls into the wall of the L-block it stands against), and it is left
  // to neither.
  if (o.own_back && b != kTable && !obs.views.empty() && !a_on_b && !b_on_a &&
      !supports.touch(a, b)) {
    const auto own = hidden_behind(obs, A, obs.objects[static_cast<std::size_t>(a)].label,
                                   obs.objects[static_cast<std::size_t>(b)].voxels,
                                   floor_height + g / 2, o.hidden_depth, L + 2 * g);
    samples.insert(samples.end(), own.begin(), own.end());
  }
  if (b == kTable) {
    if (a_on_b) {  // resting on the table: the lower half-sphere is blocked,
      // widened by the uncertainty of the fitted normal (the true one may
      // be tilted that much).
      const double tilt = std::sin(o.normal_sigmas * obs.table.normal_sigma);
      for (std::size_t i = 0; i < lattice.size(); ++i)
        if (lattice.direction(i).dot(up) < tilt) r.free.set(i, false);
      return r;
    }
    // Otherwise moving down by L sin(angle) must not bring A's lowest
    // point (of A as a solid: a knife's tip inside its holder) into the
    // table's noise band.
    double hmin = std::numeric_limits<double>::max();
    for (const auto& p : samples) hmin = std::min(hmin, obs.table.height(p));
    const double limit = (o.table_margin - hmin) / o.travel;
    for (std::size_t i = 0; i < lattice.size(); ++i)
      if (lattice.direction(i).dot(up) < limit) r.free.set(i, false);
    return r;
  }
  const auto& Bob = obs.objects[static_cast<std::size_t>(b)];
  // B rests on its support, so it does not reach below the support's top
  // under it (unless it is slender and inserted): hidden space lower than
  // that is not B's (it is often A's own top, shadowed by B standing on it).
  const bool b_slender = slender(Bob.voxels, up);
  const double b_floor = known(b) && !b_slender ? supports.rest_height[b] - g / 2 : 0.0;
  const bool b_inserted = b_on_a && b_slender;
  r.samples = samples.size();
  const PointIndex ia(samples, 2 * g);
  // 1. B's obstacle: its voxels themselves (not inflated: at a contact the
  // two surfaces are less than a voxel apart, and an inflated B would block
  // the directions along the contact too), and the cells behind B's voxels
  // along the viewing rays, up to hidden_depth, that no view saw free.
  Box reach;
  for (const auto& p : samples) reach.add(p);
  reach.lo.array() -= L + 2 * g, reach.hi.array() += L + 2 * g;
  const auto inside = [&](const Eigen::Vector3f& p) {
    return (p.array() >= reach.lo.array()).all() && (p.array() <= reach.hi.array()).all();
  };
  // The voxel grid of the reach box (cell k holds [k g, (k + 1) g)).
  const auto origin = (reach.lo / g).array().floor().cast<int>().eval();
  const Eigen::Vector3i n = (reach.hi / g).array().floor().cast<int>() - origin + 1;
  std::vector<Eigen::Vector3f> cells;
  for (const auto& q : Bob.voxels)
    if (inside(q)) cells.push_back(q);
  // B inserted into A is a solid too, as A is in step 0: the blade of a
  // knife inside the holder that moves.
  if (b_inserted)
    for (const auto& q : solid_below(obs, Bob.voxels, A, 0.0, o.hidden_depth))
      if (inside(q)) cells.push_back(q);
  if (!obs.views.empty()) {
    std::vector<bool> tried(std::size_t(n.x()) * n.y() * n.z(), false);
    for (const auto& q : Bob.voxels) {
      const Eigen::Vector3f ray = (q - obs.viewpoint).normalized();
      for (int k = 1; k * g <= o.hidden_depth; ++k) {
        const Eigen::Vector3f c = q + ray * (k * g);
        if (!inside(c)) continue;
        const Eigen::Vector3f cg = (c / g).array().floor();
        const Eigen::Vector3f centre = (cg.array() + 0.5f).matrix() * g;
        // (inside the reach box, so inside its grid)
        const Eigen::Vector3i kc = cg.cast<int>() - origin.matrix();
        const std::size_t id = (std::size_t(kc.x()) * n.y() + kc.y()) * n.z() + kc.z();
        if (tried[id]) continue;
        tried[id] = true;
        if (obs.table.height(centre) >= b_floor && !ia.any_within(centre, g) &&
            hidden_by(obs, Bob.label, centre, g, static_cast<float>(o.hidden_depth)))
          cells.push_back(centre);
      }
    }
  }
  // ... and the unseen cells that B's surface spans: hidden by whoever
  // (the top of a lower box under the one standing on it is hidden by that
  // one), with B's voxels at least as high on both sides along one table
  // axis.
  if (!obs.views.empty()) {
    Box bb;
    for (const auto& q : Bob.voxels) bb.add(q);
    const auto spanned =
        spanned_hidden_cells(obs, Bob.voxels, bb.lo.cwiseMax(reach.lo), bb.hi.cwiseMin(reach.hi),
                             std::max(0.0, b_floor), ia, o.hidden_depth);
    cells.insert(cells.end(), spanned.begin(), spanned.end());
  }
  // 2. The configuration-space obstacle C = B (-) A on a voxel grid: offset
  // t is in C when some cell of B lies at t from some sample of A. Computed
  // on bit rows along z (64-bit words), column pair by column pair: a column
  // of A's samples against a column of B's cells within R of it gives the
  // offset row (xb - xa, yb - ya), the 1-D difference of their bits.
  const MarchTable& march = march_table(o.directions, g, L);
  const int R = march.R, side = march.side, owords = march.owords;
  std::vector<std::uint64_t> cobs(std::size_t(side) * side * owords, 0);
  const int words = (n.z() + 63) / 64;
  std::vector<std::uint64_t> world(std::size_t(n.x()) * n.y() * words, 0);
  std::vector<std::uint64_t> acols(world.size(), 0);  // A's samples, same layout
  const auto snap = [&](const Eigen::Vector3f& p) {
    return ((p / g).array().floor().cast<int>() - origin).matrix().eval();
  };
  const auto mark = [&](std::vector<std::uint64_t>& grid, const Eigen::Vector3f& p) {
    const Eigen::Vector3i k = snap(p);
    if ((k.array() < 0).any() || (k.array() >= n.array()).any()) return;
    grid[(std::size_t(k.x()) * n.y() + k.y()) * words + k.z() / 64] |= std::uint64_t{1}
                                                                       << (k.z() % 64);
  };
  for (const auto& c : cells) mark(world, c);
  for (const auto& p : samples) mark(acols, p);
  const auto column = [&](const std::vector<std::uint64_t>& grid, int x, int y) {
    return &grid[(std::size_t(x) * n.y() + y) * words];
  };
  // The non-empty columns: their bits, count and z range.
  struct Column {
    int y = 0, pop = 0, zlo = 0, zhi = 0;
    const std::uint64_t* bits = nullptr;
  };
  const auto columns = [&](const std::vector<std::uint64_t>& grid) {
    std::vector<std::vector<Column>> by_x(static_cast<std::size_t>(n.x()));
    for (int x = 0; x < n.x(); ++x)
      for (int y = 0; y < n.y(); ++y) {
        Column c{y, 0, -1, -1, column(grid, x, y)};
        for (int w = 0; w < words; ++w) {
          if (c.bits[w] == 0) continue;
          c.pop += std::popcount(c.bits[w]);
          if (c.zlo < 0) c.zlo = 64 * w + std::countr_zero(c.bits[w]);
          c.zhi = 64 * w + 63 - std::countl_zero(c.bits[w]);
        }
        if (c.pop > 0) by_x[x].push_back(c);
      }
    return by_x;
  };
  const auto b_cols = columns(world), a_cols = columns(acols);
  const int zbits = 64 * words;
  std::vector<std::uint64_t> reversed(static_cast<std::size_t>(words));
  for (int xa = 0; xa < n.x(); ++xa)
    for (const Column& ac : a_cols[xa]) {
      const int ya = ac.y;
      // A's column bit-reversed: bit zbits-1-z holds z, so that shifting it
      // by a bit of B gives every z_b - z_a at once.
      for (int w = 0; w < words; ++w) reversed[words - 1 - w] = reverse_bits(ac.bits[w]);
      for (int xb = std::max(0, xa - R); xb <= std::min(n.x() - 1, xa + R); ++xb) {
        const auto& bs = b_cols[xb];
        for (auto it = std::lower_bound(bs.begin(), bs.end(), ya - R,
                                        [](const Column&c, int y) { return c.y < y; });
             it != bs.end() && it->y <= ya + R; ++it) {
          const Column& bc = *it;
          // (z offsets beyond R either way are outside the grid)
          if (bc.zlo - ac.zhi > R || bc.zhi - ac.zlo < -R) continue;
          std::uint64_t* out = &cobs[(std::size_t(xb - xa + R) * side + (bc.y - ya + R)) * owords];
          // Offset bit o (z offset o - R) is set when z_b - z_a = o - R:
          // shift the column with more bits by each bit of the other one.
          if (ac.pop <= bc.pop) {
            for_each_bit(ac.bits, words, [&](int za) {
              for (int w = 0; w < owords; ++w) out[w] |= bits_at(bc.bits, words, za - R + 64 * w);
            });
          } else {
            for_each_bit(bc.bits, words, [&](int zb) {
              for (int w = 0; w < owords; ++w)
                out[w] |= bits_at(reversed.data(), words, 64 * w - (zb + R - zbits + 1));
            });
          }
        }
      }
    }
  const auto bit = [&](int i, int j, int z) -> std::uint64_t& {
    return cobs[(std::size_t(i + R) * side + (j + R)) * owords + (z + R) / 64];
  };
  bit(0, 0, 0) &= ~(std::uint64_t{1} << (R % 64));  // the origin: contacts A already has
  // 2b. Near A (offsets up to `near` long) the voxel grid is too coarse:
  // an obstacle half a voxel below a sample rounds to the sample's own layer
  // and blocks every shallow direction. There the offsets are kept on a grid
  // four times finer, from the exact positions.
  const float near = march.near, hf = march.hf;
  const int RF = march.RF, sf = march.sf;
  std::vector<std::uint8_t> fine(std::size_t(sf) * sf * sf, 0);
  if (!cells.empty()) {
    const PointIndex ic(cells, near);
    Box cb;
    for (const auto& c : cells) cb.add(c);
    std::vector<std::uint32_t> close;
    for (const auto& p : samples) {
      // (a sample farther than near + g from every cell's box has none within it)
      if ((p - p.cwiseMax(cb.lo).cwiseMin(cb.hi)).squaredNorm() > (near + g) * (near + g)) continue;
      ic.within(p, near + g, close);
      for (const auto k : close) {
        const Eigen::Vector3f t = cells[k] - p;
        if (t.norm() < g / 2) continue;  // a contact A already has
        const Eigen::Vector3f u = t / hf;
        const Eigen::Vector3i q(round_half_away(u.x()), round_half_away(u.y()),
                                round_half_away(u.z()));
        fine[(std::size_t(q.x() + RF) * sf + (q.y() + RF)) * sf + (q.z() + RF)] = 1;
      }
    }
  }
  // 3. March every lattice direction through it: the offsets it passes
  // are the march table's (the same for every pair).
  DirectionSet swept(o.directions);
  for (std::size_t i = 0; i < lattice.size(); ++i) {
    bool hit = false;
    for (std::uint32_t k = march.fine_begin[i]; k < march.fine_begin[i + 1] && !hit; ++k)
      hit = fine[march.fine_items[k]] != 0;
    for (std::uint32_t k = march.coarse_begin[i]; k < march.coarse_begin[i + 1] && !hit; ++k) {
      const std::uint32_t b = march.coarse_items[k];
      hit = ((cobs[b / 64] >> (b % 64)) & 1) != 0;
    }
    if (hit) swept.set(i, true);
  }
  // 4. The sweep resolves positions to about a voxel, so directions within
  // asin(sweep_margin * voxel / travel) of a blocked one may be blocked too:
  // they are forbidden (a smaller cone, never a wrong one).
  const double eps = std::asin(std::min(1.0, o.sweep_margin * g / o.travel));
  r.free -= dilate(swept, eps);
  const double tilt = std::sin(o.normal_sigmas * obs.table.normal_sigma);
  // 5. A side contact (SEM: touching, neither rests on the other) whose
  // points may be hidden (seen edge-on): moving A into B's side of the
  // contact plane penetrates at once. The contact normal is the direction
  // between the two objects' voxels near the contact, uncertain by
  // contact_margin_deg, so the half-space is widened by that much.
  const auto& a_vox = obs.objects[static_cast<std::size_t>(a)].voxels;
  std::optional<Eigen::Vector3d> contact;
  if (supports.touch(a, b) && !a_on_b && !b_on_a) {
    const PointIndex ib(Bob.voxels, 2 * g), ia2(a_vox, 2 * g);
    float dmin = std::numeric_limits<float>::max();
    for (const auto& p : a_vox)
      if (auto q = ib.nearest(p, 0.05f)) dmin = std::min(dmin, q->second);
    Eigen::Vector3d ca = Eigen::Vector3d::Zero(), cb = Eigen::Vector3d::Zero();
    int na = 0, nb = 0;
    for (const auto& p : a_vox)
      if (ib.any_within(p, dmin + 2 * g)) ca += p.cast<double>(), ++na;
    for (const auto& q : Bob.voxels)
      if (ia2.any_within(q, dmin + 2 * g)) cb += q.cast<double>(), ++nb;
    if (na > 0 && nb > 0 && (cb / nb - ca / na).norm() > g / 2)
      contact = (cb / nb - ca / na).normalized();
  }
  const double contact_limit = -std::sin(o.contact_margin_deg * std::numbers::pi / 180);
  for (std::size_t i = 0; i < lattice.size(); ++i) {
    if (contact && lattice.direction(i).dot(*contact) > contact_limit) r.free.set(i, false);
    const double du = lattice.direction(i).dot(up);
    if ((a_on_b && du < tilt) || (b_on_a && du > -tilt)) r.free.set(i, false);
  }
  // 6. An inserted object got in along its axis, so it comes out along it:
  // a sweep whose cone does not hold the withdrawal axis (an empty cone, or
  // stray directions through the gaps of interleaved points) has met a fit
  // closer than the sensor resolves. A knife in geo3 has 2 mm of play, which
  // the depth quantisation at 1 m (about 3 mm) exceeds, so its points and
  // the slot's interleave, and its true cone (2 directions within 1.5 deg of
  // the axis) is below the sweep's resolution, asin(voxel / travel). The
  // cone is then the one lattice direction nearest the axis: the smallest
  // cone that is right for every play.
  if (a_inserted || b_inserted) {
    const Eigen::Vector3d axis = withdrawal_axis(a_inserted ? A : Bob.voxels, up, g);
    const std::size_t out = lattice.nearest(a_inserted ? axis : Eigen::Vector3d(-axis));
    if (!r.free.test(out)) {
      r.free = DirectionSet(o.directions);
      r.free.set(out);
    }
  }
  return r;
}

}  // namespace aploop::geometry::detail
