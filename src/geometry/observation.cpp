#include "aploop/geometry/observation.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "aploop/core/error.hpp"
#include "aploop/core/text.hpp"
#include "aploop/core/validate.hpp"
#include "aploop/geometry/sensor_noise.hpp"
#include "aploop/geometry/voxels.hpp"

namespace aploop::geometry {

std::optional<std::size_t> Observation::find(std::string_view name) const {
  for (std::size_t i = 0; i < objects.size(); ++i)
    if (objects[i].name == name) return i;
  return std::nullopt;
}

std::string ObserveOptions::validate(std::string_view owner) const {
  Validator v(owner);
  v.positive("voxel_size", voxel_size);
  v.positive("min_object_points", min_object_points);
  v.positive("max_table_extent", max_table_extent);
  v.non_negative("average_sigmas", average_sigmas);
  v.non_negative("noise_scale", noise_scale);
  v.nested(plane.validate(v.child("plane")));
  v.nested(segmentation.validate(v.child("segmentation")));
  return v.message();
}

namespace {

/// Largest distance between the table's points along its two in-plane axes
/// (robust: 1st to 99th percentile), to tell metres from millimetres.
double table_extent(const std::vector<Eigen::Vector3f>& pts, const Plane& plane) {
  if (pts.size() < 2) return 0;
  Eigen::Vector3d a = plane.normal.unitOrthogonal(), b = plane.normal.cross(a);
  std::vector<double> ua, ub;
  ua.reserve(pts.size()), ub.reserve(pts.size());
  for (const auto& p : pts)
    ua.push_back(a.dot(p.cast<double>())), ub.push_back(b.dot(p.cast<double>()));
  const auto span = [](std::vector<double>& v) {  // the two order statistics, no full sort
    const auto hi = v.begin() + static_cast<std::ptrdiff_t>(v.size() * 99 / 100);
    const auto lo = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 100);
    std::nth_element(v.begin(), hi, v.end());
    std::nth_element(v.begin(), lo, hi);
    return *hi - *lo;
  };
  return std::max(span(ua), span(ub));
}

/// Fused views: each object point (label not 0 or `table`) averaged with
/// the surfaces the other views measured on its line of sight that carry its
/// label and lie within the gate of its depth; with k views agreeing, the
/// noise drops by sqrt(k). Pooling the views' points instead spreads every
/// surface over the noise tails of all views. A point where more views
/// measure another object's surface within the gate than its own is dropped
/// (nullopt): lateral noise at an occlusion edge puts one object's depth on
/// the neighbour's pixel, and ten views pile such points up in the crevice
/// of a contact. A point no other view confirms is dropped when some other
/// view sees the table or the background in front of it by more than the
/// gate (`drop_unconfirmed`): it lies under the table, where no object can
/// be. (Dropping also the points another view sees through cost geo2's
/// big box -> ball fused cone its strict success.) These are single-view
/// noise tails: at twice the sensor's noise a lone
/// point 10 mm under the table plane made a cup reach lower than the box
/// beside it, and the box was put on the cup. `views[k]` is the fitted view
/// of cloud `of_view[k]` (a cloud that is not organized has none: its
/// points are kept as measured).
std::vector<std::optional<Eigen::Vector3f>> averaged_over_views(
    const std::vector<Eigen::Vector3f>& all, const std::vector<std::uint32_t>& labels,
    const std::vector<std::pair<std::size_t, std::size_t>>& origin,
    const std::vector<DepthView>& views, const std::vector<std::size_t>& of_view,
    std::uint32_t table, const ObserveOptions& o) {
  std::vector<std::optional<Eigen::Vector3f>> out(all.begin(), all.end());
  if (views.size() < 2) return out;
  std::vector<std::ptrdiff_t> fitted(origin.empty() ? 0 : origin.back().first + 1, -1);
  for (std::size_t k = 0; k < of_view.size(); ++k)
    fitted[of_view[k]] = static_cast<std::ptrdiff_t>(k);
  for (std::size_t i = 0; i < all.size(); ++i) {
    const std::uint32_t l = labels[i];
    const std::ptrdiff_t own = fitted[origin[i].first];
    if (l == 0 || l == table || own < 0) continue;
    Eigen::Vector3d sum = all[i].cast<double>();
    int same = 1, other = 0, contradicted = 0;
    for (std::size_t w = 0; w < views.size(); ++w) {
      if (static_cast<std::ptrdiff_t>(w) == own) continue;
      const auto m = views[w].measure(all[i]);
      if (!m) continue;
      const double gate =
          o.average_sigmas * std::sqrt(2.0) * o.noise_scale * axial_sigma(m->point_depth) + 0.001;
      const double behind = m->point_depth - m->surface_depth;  // > 0: hidden in view w
      if (std::abs(behind) > gate) {
        contradicted += behind > 0 && (m->label == 0 || m->label == table);
        continue;
      }
      if (m->label == l)
        sum += m->surface.cast<double>(), ++same;
      else
        ++other;
    }
    if (other > same || (o.drop_unconfirmed && same == 1 && contradicted > 0))
      out[i].reset();
    else
      out[i] = (sum / same).cast<float>();
  }
  return out;
}

}  // namespace

Observation observe(std::span<const Cloud> views, const LabelTable* names, const ObserveOptions& o,
                    const std::string& source) {
  require_valid(o.validate());
  require(!views.empty(), source + ": no cloud");
  Observation obs;
  obs.source = source;
  obs.voxel_size = o.voxel_size;
  std::vector<Eigen::Vector3f> all;
  std::vector<std::uint32_t> labels;
  std::vector<std::pair<std::size_t, std::size_t>> origin;  // (view, point) of each fused point
  Eigen::Vector3d vp = Eigen::Vector3d::Zero();
  std::size_t total = 0;
  for (const auto& c : views) total += c.size();
  all.reserve(total), origin.reserve(total);
  if (o.use_labels) labels.reserve(total);
  for (std::size_t v = 0; v < views.size(); ++v) {
    const Cloud& c = views[v];
    if (o.use_labels)
      require(c.labelled(), c.source + ": no label field (use segmentation for unlabelled clouds)");
    for (std::size_t i = 0; i < c.size(); ++i) {
      all.push_back(c.points[i]);
      origin.emplace_back(v, i);
      if (o.use_labels) labels.push_back(c.labels[i]);
    }
    vp += c.viewpoint().cast<double>();
  }
  obs.viewpoint = (vp / static_cast<double>(views.size())).cast<float>();

  // Table: the table label's points when the label table names one, else
  // the dominant plane of the whole cloud.
  std::vector<Eigen::Vector3f> table_pts;
  if (o.use_labels && names != nullptr) {
    for (const auto& e : names->entries)
      if (e.is_table()) obs.table_label = e.id, obs.table_name = e.name;
    if (obs.table_label != 0)
      for (std::size_t i = 0; i < all.size(); ++i)
        if (labels[i] == obs.table_label) table_pts.push_back(all[i]);
    require(obs.table_label == 0 || table_pts.size() >= 3,
            [&] { return source + ": table '" + obs.table_name + "' has no points"; });
  }
  const PlaneFit fit =
      fit_table_plane(table_pts.empty() ? std::span<const Eigen::Vector3f>(all) : table_pts,
                      obs.viewpoint, o.plane, source);
  obs.table = fit.plane;
  std::vector<Eigen::Vector3f> inliers;
  const auto& fitted = table_pts.empty() ? all : table_pts;
  for (auto i : fit.inliers) inliers.push_back(fitted[i]);
  obs.table_voxels = voxel_centroids(inliers, o.voxel_size);
  const double extent = table_extent(inliers, obs.table);
  require(extent <= o.max_table_extent, [&] {
    return source + ": the table is " + format_number(std::round(extent)) +
           " units across: the cloud looks like millimetres, metres are expected";
  });

  if (!o.use_labels) {
    labels = segment_objects(all, obs.table, o.segment, o.segmentation);
    obs.table_label = 0;
  }
  // Organized views for occlusion reasoning, labelled like the objects.
  std::vector<std::vector<std::uint32_t>> per_view(views.size());
  for (std::size_t v = 0; v < views.size(); ++v) per_view[v].resize(views[v].size(), 0);
  for (std::size_t i = 0; i < all.size(); ++i) {
    std::uint32_t l = labels[i];
    if (!o.use_labels && std::abs(obs.table.height(all[i])) <= o.plane.inlier_distance) l = 0;
    per_view[origin[i].first][origin[i].second] = l;
  }
  std::vector<std::size_t> of_view;  // the cloud of each fitted view
  for (std::size_t v = 0; v < views.size(); ++v) {
    auto dv = DepthView::fit(views[v]);
    if (!dv) continue;
    dv->set_labels(views[v], per_view[v]);
    obs.views.push_back(std::move(*dv));
    of_view.push_back(v);
  }
  const std::vector<std::optional<Eigen::Vector3f>> averaged =
      o.average_views
          ? averaged_over_views(all, labels, origin, obs.views, of_view, obs.table_label, o)
          : std::vector<std::optional<Eigen::Vector3f>>(all.begin(), all.end());

  // Objects per label, in label order.
  std::map<std::uint32_t, std::vector<Eigen::Vector3f>> by_label, averaged_by_label;
  for (std::size_t i = 0; i < all.size(); ++i)
    if (labels[i] != 0 && labels[i] != obs.table_label) {
      by_label[labels[i]].push_back(all[i]);
      if (averaged[i]) averaged_by_label[labels[i]].push_back(*averaged[i]);
    }
  for (auto& [label, pts] : by_label) {
    ObservedObject ob;
    ob.label = label;
    const LabelInfo* info = names != nullptr && o.use_labels ? names->find(label) : nullptr;
    if (o.use_labels && names != nullptr)
      require(info != nullptr, [&] {
        return source + ": label " + std::to_string(label) + " is not in the label table";
      });
    ob.name = info != nullptr ? info->name
                              : (o.use_labels ? "object" : "segment") + std::to_string(label);
    ob.kind = info != nullptr ? info->kind : "";
    require(pts.size() >= o.min_object_points, [&] {
      return source + ": label " + std::to_string(label) + " (" + ob.name + ") has only " +
             std::to_string(pts.size()) + " point(s), at least " +
             std::to_string(o.min_object_points) + " are needed to judge it";
    });
    ob.points = std::move(pts);
    // (an object the views' labels all contradict keeps its measured points)
    const auto& fused = averaged_by_label[label];
    ob.voxels =
        voxel_centroids(fused.size() >= o.min_object_points ? fused : ob.points, o.voxel_size);
    obs.objects.push_back(std::move(ob));
  }

  return obs;
}

}  // namespace aploop::geometry
