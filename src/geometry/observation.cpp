#include "aploop/geometry/observation.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "aploop/core/error.hpp"
#include "aploop/core/text.hpp"
#include "aploop/core/validate.hpp"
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
  // Objects per label, in label order.
  std::map<std::uint32_t, std::vector<Eigen::Vector3f>> by_label;
  for (std::size_t i = 0; i < all.size(); ++i)
    if (labels[i] != 0 && labels[i] != obs.table_label) by_label[labels[i]].push_back(all[i]);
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
    ob.voxels = voxel_centroids(ob.points, o.voxel_size);
    obs.objects.push_back(std::move(ob));
  }

  // Organized views for occlusion reasoning, labelled like the objects.
  std::vector<std::vector<std::uint32_t>> per_view(views.size());
  for (std::size_t v = 0; v < views.size(); ++v) per_view[v].resize(views[v].size(), 0);
  for (std::size_t i = 0; i < all.size(); ++i) {
    std::uint32_t l = labels[i];
    if (!o.use_labels && std::abs(obs.table.height(all[i])) <= o.plane.inlier_distance) l = 0;
    per_view[origin[i].first][origin[i].second] = l;
  }
  for (std::size_t v = 0; v < views.size(); ++v) {
    auto dv = DepthView::fit(views[v]);
    if (!dv) continue;
    dv->set_labels(views[v], per_view[v]);
    obs.views.push_back(std::move(*dv));
  }
  return obs;
}

}  // namespace aploop::geometry
