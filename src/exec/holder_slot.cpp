#include "aploop/exec/holder_slot.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "aploop/exec/primitives.hpp"

namespace aploop::exec {
namespace {

constexpr double kCell = 0.001;        // height map resolution [m]
constexpr double kMinDepth = 0.02;     // shallower is a dent, not a slot [m]
constexpr double kNarrowSlot = 0.01;   // half-width of a knife slot at most [m]
constexpr int kMaxCellsPerSide = 600;  // 0.6 m at 1 mm: bigger bodies hold no knife slot

}  // namespace

std::optional<HolderSlot> find_slot(const PhysicsBody& body,
                                    const Eigen::Isometry3d& T_world_body) {
  if (body.shapes.empty()) return std::nullopt;
  const BodyExtent extent = body_extent(body);
  const Eigen::Vector3d lo = extent.center_body - extent.half;
  const Eigen::Vector3d hi = extent.center_body + extent.half;
  const int nx = static_cast<int>(std::ceil((hi.x() - lo.x()) / kCell));
  const int ny = static_cast<int>(std::ceil((hi.y() - lo.y()) / kCell));
  if (nx < 3 || ny < 3 || nx > kMaxCellsPerSide || ny > kMaxCellsPerSide) return std::nullopt;
  // Each shape's box in the body frame.
  std::vector<BodyExtent> boxes;
  for (const auto& s : body.shapes) {
    PhysicsBody one;
    one.shapes = {s};
    boxes.push_back(body_extent(one));
  }
  const double none = -std::numeric_limits<double>::infinity();
  std::vector<double> height(static_cast<std::size_t>(nx * ny), none);
  const auto at = [nx](int i, int j) { return static_cast<std::size_t>(j * nx + i); };
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const double x = lo.x() + (i + 0.5) * kCell;
      const double y = lo.y() + (j + 0.5) * kCell;
      for (const auto& b : boxes) {
        if (std::abs(x - b.center_body.x()) < b.half.x() &&
            std::abs(y - b.center_body.y()) < b.half.y()) {
          height[at(i, j)] = std::max(height[at(i, j)], b.center_body.z() + b.half.z());
        }
      }
    }
  }
  const double top = hi.z();
  std::vector<char> low(height.size());
  for (std::size_t k = 0; k < height.size(); ++k) low[k] = height[k] < top - kMinDepth ? 1 : 0;
  // Low cells connected to the border are outside the body (around a
  // compound's parts), not a slot: flood them away.
  std::vector<int> label(height.size(), 0);  // 0 unvisited, -1 outside, >0 hollow number
  std::vector<std::pair<int, int>> stack;
  const auto flood = [&](int i0, int j0, int mark) {
    std::vector<std::pair<int, int>> cells;
    stack.assign(1, {i0, j0});
    label[at(i0, j0)] = mark;
    while (!stack.empty()) {
      const auto [i, j] = stack.back();
      stack.pop_back();
      cells.emplace_back(i, j);
      const std::array<std::pair<int, int>, 4> next = {
          {{i + 1, j}, {i - 1, j}, {i, j + 1}, {i, j - 1}}};
      for (const auto& [a, b] : next) {
        if (a < 0 || b < 0 || a >= nx || b >= ny || !low[at(a, b)] || label[at(a, b)] != 0)
          continue;
        label[at(a, b)] = mark;
        stack.emplace_back(a, b);
      }
    }
    return cells;
  };
  for (int i = 0; i < nx; ++i) {
    for (int j : {0, ny - 1}) {
      if (low[at(i, j)] && label[at(i, j)] == 0) flood(i, j, -1);
    }
  }
  for (int j = 0; j < ny; ++j) {
    for (int i : {0, nx - 1}) {
      if (low[at(i, j)] && label[at(i, j)] == 0) flood(i, j, -1);
    }
  }
  std::vector<std::pair<int, int>> best;
  int mark = 0;
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      if (!low[at(i, j)] || label[at(i, j)] != 0) continue;
      auto cells = flood(i, j, ++mark);
      if (cells.size() > best.size()) best = std::move(cells);
    }
  }
  if (best.empty()) return std::nullopt;
  int i0 = nx, i1 = -1, j0 = ny, j1 = -1;
  double floor = none;
  for (const auto& [i, j] : best) {
    i0 = std::min(i0, i);
    i1 = std::max(i1, i);
    j0 = std::min(j0, j);
    j1 = std::max(j1, j);
    floor = std::max(floor, height[at(i, j)]);
  }
  if (!std::isfinite(floor)) floor = lo.z();  // a hole through: the floor is what it stands on
  const double x0 = lo.x() + i0 * kCell, x1 = lo.x() + (i1 + 1) * kCell;
  const double y0 = lo.y() + j0 * kCell, y1 = lo.y() + (j1 + 1) * kCell;
  Eigen::Isometry3d T_body_slot = Eigen::Isometry3d::Identity();
  T_body_slot.translation() = Eigen::Vector3d(0.5 * (x0 + x1), 0.5 * (y0 + y1), floor);
  HolderSlot slot;
  slot.half_long = 0.5 * (x1 - x0);
  slot.half_narrow = 0.5 * (y1 - y0);
  if (slot.half_narrow > slot.half_long) {
    // The long side along the body's y: the slot's x is the body's y.
    std::swap(slot.half_long, slot.half_narrow);
    T_body_slot.linear() =
        Eigen::AngleAxisd(0.5 * std::numbers::pi, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  }
  slot.depth = top - floor;
  slot.T_world_slot = T_world_body * T_body_slot;
  return slot;
}

std::optional<HolderSlot> holder_slot(const PhysicsWorld& world, std::string_view holder) {
  const PhysicsBody* b = world.find_body(holder);
  if (b == nullptr) return std::nullopt;
  return find_slot(*b, b->fixed ? b->T_world_body : world.pose(holder));
}

const Shape* blade_for(const PhysicsBody& tool, const HolderSlot& slot) {
  const Shape* best = nullptr;
  double thinnest = std::numeric_limits<double>::infinity();
  for (const auto& s : tool.shapes) {
    if (s.kind != ShapeKind::box) continue;
    std::array<double, 3> h = {s.size.x(), s.size.y(), s.size.z()};
    std::sort(h.begin(), h.end());
    if (h[0] < slot.half_narrow && h[1] < slot.half_long && h[0] < thinnest) {
      thinnest = h[0];
      best = &s;
    }
  }
  return best;
}

bool fits_into_slot(const PhysicsWorld& world, std::string_view tool, std::string_view holder) {
  const PhysicsBody* t = world.find_body(tool);
  if (t == nullptr || t->name == holder) return false;
  const auto slot = holder_slot(world, holder);
  return slot && slot->half_narrow < kNarrowSlot && blade_for(*t, *slot) != nullptr;
}

}  // namespace aploop::exec
