#include "aploop/geometry/sem_extraction.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <unordered_map>

#include "aploop/core/error.hpp"
#include "aploop/core/text.hpp"
#include "aploop/core/validate.hpp"
#include "aploop/geometry/depth_view.hpp"
#include "aploop/geometry/point_index.hpp"
#include "aploop/geometry/sensor_noise.hpp"

namespace aploop::geometry {

std::string SemOptions::validate(std::string_view owner) const {
  Validator v(owner);
  v.non_negative("noise_scale", noise_scale);
  v.non_negative("noise_sigmas", noise_sigmas);
  v.non_negative("rest_gap", rest_gap);
  v.in_range("bottom_fraction", bottom_fraction, 0.0, 1.0);
  return v.message();
}

bool Supports::touch(int a, int b) const {
  if (b < a) std::swap(a, b);
  return std::find(touching.begin(), touching.end(), std::make_pair(a, b)) != touching.end();
}

double touching_threshold(double depth, float voxel_size, const SemOptions& o) {
  return std::sqrt(3.0) * voxel_size +
         o.noise_sigmas * std::sqrt(2.0) * o.noise_scale * axial_sigma(depth);
}

namespace {

struct Heights {
  double min = 0, max = 0, centroid = 0;
};

Heights heights(const ObservedObject& ob, const Plane& table) {
  Heights h{std::numeric_limits<double>::max(), -std::numeric_limits<double>::max(), 0};
  for (const auto& v : ob.voxels) {
    const double z = table.height(v);
    h.min = std::min(h.min, z), h.max = std::max(h.max, z), h.centroid += z;
  }
  h.centroid /= static_cast<double>(ob.voxels.size());
  return h;
}

/// The closest pair of two objects' voxels and the contact voxels of each.
struct PairContact {
  double distance = std::numeric_limits<double>::infinity();
  double threshold = 0;
  std::vector<std::size_t> on_a, on_b;  ///< Voxels within threshold of the other object.
};

PairContact pair_contact(const ObservedObject& A, const PointIndex& ib, const ObservedObject& B,
                         const PointIndex& ia, const Observation& obs, const SemOptions& o,
                         double search) {
  PairContact c;
  Eigen::Vector3f mid = Eigen::Vector3f::Zero();
  for (const auto& a : A.voxels) {
    const auto n = ib.nearest(a, static_cast<float>(search));
    if (n && n->second < c.distance) c.distance = n->second, mid = 0.5f * (a + B.voxels[n->first]);
  }
  if (!std::isfinite(c.distance)) return c;
  c.threshold = touching_threshold((mid - obs.viewpoint).norm(), obs.voxel_size, o);
  const auto tau = static_cast<float>(c.threshold);
  for (std::size_t k = 0; k < A.voxels.size(); ++k)
    if (ib.any_within(A.voxels[k], tau)) c.on_a.push_back(k);
  for (std::size_t k = 0; k < B.voxels.size(); ++k)
    if (ia.any_within(B.voxels[k], tau)) c.on_b.push_back(k);
  return c;
}

/// True when every pair of A's and B's voxels closer than tau has its
/// midpoint seen open in some view: in front of the measured surface by
/// more than tau (the ray passes through the gap), or on the surface of a
/// third body (the table seen between them). Two objects a few millimetres
/// apart at the sensor's noise (10 mm at 1 m) come within tau through their
/// ragged silhouette edges (lateral noise, Nguyen et al. 2012 eq. 3: 0.8 px
/// = 1.4 mm at 1 m, up to 3 sigma on each side), but the sensor sees
/// through the gap between them; the midpoint of two surfaces in contact
/// lies on them or behind them in every view. Unorganized clouds (no views)
/// are never open.
bool gap_seen_open(const ObservedObject& A, const ObservedObject& B, const PointIndex& ib,
                   const Observation& obs, float tau) {
  if (obs.views.empty()) return false;
  bool any = false;
  std::vector<std::uint32_t> near;
  for (const auto& a : A.voxels) {
    const auto n = ib.nearest(a, tau);
    if (!n) continue;
    {
      const auto k = n->first;
      any = true;
      const Eigen::Vector3f mid = 0.5f * (a + B.voxels[k]);
      bool seen_open = false;
      for (const auto& v : obs.views) {
        const Probe p = v.probe(mid, 0.5f * tau);
        seen_open = p.seen == Seen::kFree || (p.seen == Seen::kSurface && p.label != 0 &&
                                              p.label != A.label && p.label != B.label);
        if (seen_open) break;
      }
      if (!seen_open) return false;
    }
  }
  return any;
}

}  // namespace

SemResult extract_sem(const Observation& obs, const SemOptions& o, const sec::Scene* prior) {
  require_valid(o.validate());
  const std::size_t n = obs.objects.size();
  require(n + 1 <= sec::kMaxSceneObjects, [&] {
    return obs.source + ": " + std::to_string(n) + " objects, at most " +
           std::to_string(sec::kMaxSceneObjects - 1) + " besides the table";
  });
  SemResult r;
  std::vector<PointIndex> index;
  index.reserve(n);
  for (const auto& ob : obs.objects) index.emplace_back(ob.voxels, 2 * obs.voxel_size);
  std::vector<Heights> h;
  for (const auto& ob : obs.objects) h.push_back(heights(ob, obs.table));
  // Widest threshold of this scene: at its farthest voxel.
  double far = 0;
  for (const auto& ob : obs.objects)
    for (const auto& v : ob.voxels) far = std::max(far, double((v - obs.viewpoint).norm()));
  const double search = touching_threshold(far, obs.voxel_size, o);

  // Touching pairs among objects.
  std::vector<std::vector<bool>> touch(n, std::vector<bool>(n, false));
  std::vector<Eigen::AlignedBox3f> box(n);
  for (std::size_t i = 0; i < n; ++i)
    for (const auto& v : obs.objects[i].voxels) box[i].extend(v);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      if (box[i].exteriorDistance(box[j]) > search) continue;
      const PairContact c =
          pair_contact(obs.objects[i], index[j], obs.objects[j], index[i], obs, o, search);
      if (!(c.distance <= c.threshold)) continue;
      if (o.open_gaps && gap_seen_open(obs.objects[i], obs.objects[j], index[j], obs,
                                       static_cast<float>(c.threshold))) {
        r.notes.push_back(obs.objects[i].name + " and " + obs.objects[j].name + ": " +
                          format_number(std::round(c.distance * 1000)) +
                          " mm apart, but the gap between them is seen open: not touching");
        continue;
      }
      touch[i][j] = touch[j][i] = true;
      r.supports.touching.emplace_back(static_cast<int>(i), static_cast<int>(j));
      r.contacts.push_back(
          {static_cast<int>(i), static_cast<int>(j), c.distance, c.threshold, false});
    }
  // The table.
  std::vector<bool> on_table(n, false);
  std::vector<double> tau_low(n, 0);  // tau at each object's lowest voxel
  for (std::size_t i = 0; i < n; ++i) {
    const auto& ob = obs.objects[i];
    std::size_t lowest = 0;
    for (std::size_t k = 0; k < ob.voxels.size(); ++k)
      if (obs.table.height(ob.voxels[k]) < obs.table.height(ob.voxels[lowest])) lowest = k;
    tau_low[i] = touching_threshold((ob.voxels[lowest] - obs.viewpoint).norm(), obs.voxel_size, o);
    if (h[i].min <= tau_low[i]) {
      on_table[i] = true;
      r.contacts.push_back({static_cast<int>(i), -1, h[i].min, tau_low[i], false});
    }
  }
  // Supports: the highest surface right under A's footprint (an object that
  // reaches lower than A, or the table), when it is within rest_gap of A's
  // lowest voxel. A contact along a side (a cup next to a box, a cube
  // against the wall of an L-block) is not under the footprint.
  r.supports.of.assign(n, -1);
  r.supports.rest_height.assign(n, 0.0);
  const Eigen::Vector3d ax = obs.table.normal.unitOrthogonal(), ay = obs.table.normal.cross(ax);
  const float cell = 2 * obs.voxel_size;
  const auto cell_of = [&](const Eigen::Vector3f& p, int du, int dw) {
    const auto q = [&](const Eigen::Vector3d& axis, int d) {
      return static_cast<std::int64_t>(std::floor(axis.dot(p.cast<double>()) / cell)) + d +
             (1 << 20);
    };
    return (q(ax, du) << 24) ^ q(ay, dw);
  };
  // Per object, the height of its highest voxel in each cell of the table plane.
  std::vector<std::unordered_map<std::int64_t, double>> top_in(n);
  for (std::size_t j = 0; j < n; ++j)
    for (const auto& v : obs.objects[j].voxels) {
      const double z = obs.table.height(v);
      auto [it, added] = top_in[j].try_emplace(cell_of(v, 0, 0), z);
      if (!added) it->second = std::max(it->second, z);
    }
  for (std::size_t i = 0; i < n; ++i) {
    // A's footprint: per cell, A's lowest voxel there.
    std::unordered_map<std::int64_t, double> low;
    for (const auto& v : obs.objects[i].voxels) {
      const double z = obs.table.height(v);
      auto [it, added] = low.try_emplace(cell_of(v, 0, 0), z);
      if (!added) it->second = std::min(it->second, z);
    }
    int best = -1;
    double best_top = 0;  // the table's top
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i) continue;
      // B must reach lower than A. By tau, or, for a support thinner than
      // the noise band (a plate's base, an L-block's floor: 5-15 mm against
      // tau = 16 mm at the sensor's noise), by more than one voxel when B
      // lies under A column by column (below). The lowest voxels of two
      // objects on one plane lie within a voxel of it.
      const double reach = h[i].min - h[j].min;
      if (!(reach > tau_low[i]) && !(reach > obs.voxel_size)) continue;
      double top = -std::numeric_limits<double>::infinity();
      for (const auto& v : obs.objects[j].voxels) {
        const double z = obs.table.height(v);
        if (!(z <= h[i].min + tau_low[i] && z > top)) continue;
        const std::int64_t c = cell_of(v, 0, 0);
        const auto a_low = low.find(c);
        if (a_low == low.end()) continue;  // not under A's footprint
        // B is under A in this cell only if it does not rise beside A there
        // (a wall next to A, a neighbour's side): B's top in the cell is not
        // above A's lowest voxel in it by more than tau.
        if (!(reach > tau_low[i]) && top_in[j].at(c) > a_low->second + tau_low[i]) continue;
        top = z;
      }
      if (top > best_top) best_top = top, best = static_cast<int>(j);
    }
    const double gap = h[i].min - best_top;
    r.supports.of[i] = best;
    if (best >= 0 && gap > o.rest_gap) r.supports.of[i] = best = -1;
    r.supports.rest_height[i] = best >= 0 ? best_top : 0.0;
    const bool seen = best >= 0 ? touch[i][best] : on_table[i];
    if (!seen) {
      const double g = best >= 0 ? gap : h[i].min;
      r.contacts.push_back({static_cast<int>(i), best, g, o.rest_gap, true});
      if (g > o.rest_gap)
        r.notes.push_back(obs.objects[i].name + ": no support seen (lowest point " +
                          format_number(std::round(g * 1000)) +
                          " mm above the table); assumed to rest on the table");
    }
    if (best >= 0) {
      touch[i][best] = touch[best][i] = true;
      // A's voxels near the table are explained by its support under it
      // (an apple 5 mm up on a plate's base, a cube on an L-block's 15 mm
      // floor, both within tau of the table at the sensor's noise): A also
      // touches the table only if it reaches below its support's top by
      // more than tau.
      if (on_table[i] && !(h[i].min < best_top - tau_low[i])) {
        on_table[i] = false;
        std::erase_if(r.contacts,
                      [&](const Contact& c) { return c.a == static_cast<int>(i) && c.b == -1; });
      }
    } else {
      on_table[i] = true;
    }
  }

  // The scene: table, observed objects, then what only the prior knows.
  sec::Scene& s = r.scene;
  std::set<int> used_ids;
  const auto prior_info = [&](const std::string& name) -> std::optional<sec::ObjectInfo> {
    if (prior == nullptr) return std::nullopt;
    const auto k = prior->find(name);
    if (!k) return std::nullopt;
    return prior->object(*k);
  };
  int next_id = 0;
  if (prior != nullptr)
    for (std::size_t k = 0; k < prior->size(); ++k)
      next_id = std::max(next_id, prior->object(k).id + 1);
  const auto add = [&](sec::ObjectInfo info, bool present) {
    if (used_ids.count(info.id)) info.id = next_id++;
    used_ids.insert(info.id);
    next_id = std::max(next_id, info.id + 1);
    return s.add_object(std::move(info), present);
  };
  {
    sec::ObjectInfo t;
    std::optional<sec::ObjectInfo> p = prior_info(obs.table_name);
    if (!p && prior != nullptr)
      for (std::size_t k = 0; k < prior->size(); ++k)
        if (prior->is_global_support(k)) p = prior->object(k);
    if (p) {
      require(p->is_global_support(), [&] {
        return obs.source + ": prior object '" + p->name + "' is the table here but not a support";
      });
      t = *p;
    } else {
      t.id = 0, t.name = obs.table_name, t.kinds = {std::string(sec::kGlobalSupportKind)};
    }
    r.table_index = add(t, true);
  }
  r.scene_index.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& ob = obs.objects[i];
    sec::ObjectInfo info;
    if (auto p = prior_info(ob.name)) {
      info = *p;
      require(!info.is_global_support(), [&] {
        return obs.source + ": prior object '" + ob.name + "' is a global support but rests here";
      });
    } else {
      info.id = prior == nullptr ? static_cast<int>(i + 1) : next_id;
      info.name = ob.name;
      if (!ob.kind.empty() && ob.kind != "table") info.kinds = {ob.kind};
    }
    r.scene_index[i] = add(info, true);
  }
  if (prior != nullptr) {
    for (std::size_t k = 0; k < prior->size(); ++k) {
      if (s.find(prior->name(k)) || prior->is_global_support(k)) continue;
      add(prior->object(k), false);  // known from the earlier scene, not visible now
    }
    for (std::size_t k = 0; k < prior->size(); ++k) {
      if (prior->content(k) == sec::kNone) continue;
      const auto box = s.find(prior->name(k));
      const auto inside = s.find(prior->name(static_cast<std::size_t>(prior->content(k))));
      if (box && inside && s.present(*box) && !s.present(*inside))
        s.set_content(*box, static_cast<int>(*inside));
    }
  }
  const auto scene_of = [&](int k) { return k < 0 ? r.table_index : r.scene_index[k]; };
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j)
      if (touch[i][j]) s.set_rel(r.scene_index[i], r.scene_index[j], sec::Rel::kT);
    if (on_table[i]) s.set_rel(r.scene_index[i], r.table_index, sec::Rel::kT);
    const std::size_t sup = scene_of(r.supports.of[i]);
    s.set_rel(r.scene_index[i], sup, sec::Rel::kT);
    s.set_support(r.scene_index[i], static_cast<int>(sup));
  }
  s.validate(obs.source);
  return r;
}

}  // namespace aploop::geometry
