#include "aploop/sim/scene_catalog.hpp"

#include <cmath>
#include <functional>
#include <map>
#include <mutex>
#include <numbers>
#include <random>

#include "aploop/core/error.hpp"

namespace aploop::sim {
namespace {

constexpr double kPi = std::numbers::pi;

// ---------- timing laws ----------

// Minimum-jerk blend 10 s^3 - 15 s^4 + 6 s^5 (Flash & Hogan 1985).
double min_jerk(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return s * s * s * (10.0 + s * (-15.0 + 6.0 * s));
}

// Progress in [0, 1] over [0, T] with a trapezoidal speed whose ramps are
// quintic smoothsteps of length `ramp` (speed C^2, position C^3).
double cruise(double t, double T, double ramp) {
  ramp = std::min(ramp, T / 2.0);
  const double v = 1.0 / (T - ramp);
  auto ramp_area = [&](double x) {  // integral of the smoothstep 6x^5-15x^4+10x^3
    x = std::clamp(x, 0.0, 1.0);
    return x * x * x * x * (2.5 + x * (-3.0 + x));
  };
  if (t <= 0) return 0.0;
  if (t >= T) return 1.0;
  if (t < ramp) return v * ramp * ramp_area(t / ramp);
  if (t > T - ramp) return 1.0 - v * ramp * ramp_area((T - t) / ramp);
  return v * (ramp / 2.0 + (t - ramp));
}

// ---------- designs ----------

struct Move {
  double T;
  Eigen::Vector3d p1;
  double yaw1;
};

// Sequence of min-jerk moves from a start waypoint (hover = a move in place).
struct MoveSequence {
  Waypoint start;
  std::vector<Move> moves;
  double duration() const {
    double d = 0;
    for (const auto& m : moves) d += m.T;
    return d;
  }
  Waypoint operator()(double t) const {
    Waypoint w = start;
    for (const auto& m : moves) {
      if (t <= m.T) {
        const double s = min_jerk(t / m.T);
        return {w.position + s * (m.p1 - w.position), w.yaw + s * (m.yaw1 - w.yaw)};
      }
      t -= m.T;
      w = {m.p1, m.yaw1};
    }
    return w;
  }
};

// Small smooth perturbations of a hand-flown quadcopter: three sinusoids per
// axis (0.2-1.2 Hz), faded in after 0.4 s and out 0.4 s before the end, so
// the smoothed trajectory starts and ends exactly on the design. Seed 0
// flies the exact design.
struct Wobble {
  double amplitude = 0.0, yaw_amplitude = 0.0, duration = 1.0;
  double f[4][3], ph[4][3];
  Wobble(unsigned seed, double amp, double yaw_amp, double T)
      : amplitude(seed == 0 ? 0.0 : amp), yaw_amplitude(seed == 0 ? 0.0 : yaw_amp), duration(T) {
    std::mt19937 rng(seed * 7919u + 13u);
    std::uniform_real_distribution<double> fr(0.2, 1.2), phase(0, 2 * kPi);
    for (auto& axis : f)
      for (double& v : axis) v = fr(rng);
    for (auto& axis : ph)
      for (double& v : axis) v = phase(rng);
  }
  double fade(double t) const { return min_jerk(t - 0.4) * min_jerk(duration - 0.4 - t); }
  double axis(int a, double t) const {
    double s = 0;
    for (int k = 0; k < 3; ++k) s += std::sin(2 * kPi * f[a][k] * t + ph[a][k]) / (k + 1.0);
    return s / 1.83 * fade(t);
  }
  Waypoint apply(Waypoint w, double t) const {
    if (amplitude == 0.0 && yaw_amplitude == 0.0) return w;
    w.position += amplitude * Eigen::Vector3d(axis(0, t), axis(1, t), 0.5 * axis(2, t));
    w.yaw += yaw_amplitude * axis(3, t);
    return w;
  }
};

// ---------- scene building helpers ----------

// Procedural textures are deterministic: build each (kind, seed) once per
// process, since every make_scene would otherwise regenerate them.
std::shared_ptr<Texture> cached(const std::string& key,
                                const std::function<std::shared_ptr<Texture>()>& make) {
  static std::mutex mutex;
  static std::map<std::string, std::shared_ptr<Texture>> cache;
  std::lock_guard<std::mutex> lock(mutex);
  auto it = cache.find(key);
  if (it == cache.end()) it = cache.emplace(key, make()).first;
  return it->second;
}

struct Builder {
  Scene& scene;
  bool fallback = false;
  unsigned tex_seed = 100;
  int photo(const std::string& file, double tile, double albedo = 1.0) {
    const unsigned seed = tex_seed++;
    auto tex = cached("photo:" + file + ":" + std::to_string(seed),
                      [&] { return photo_texture(file, seed, nullptr); });
    fallback = fallback || tex->name() != file;
    return scene.add_material({tex, tile, albedo});
  }
  int procedural(const std::function<cv::Mat()>& make, const std::string& name, double tile,
                 double albedo = 1.0) {
    auto tex = cached("proc:" + name, [&] { return std::make_shared<Texture>(make(), name); });
    return scene.add_material({tex, tile, albedo});
  }
  void box(Eigen::Vector3d lo, Eigen::Vector3d hi, int material) {
    scene.boxes.push_back({lo, hi, material});
  }
  void cylinder(double x, double y, double r, double z0, double z1, int material) {
    scene.cylinders.push_back({{x, y}, r, z0, z1, material});
  }
};

// A closed room [x0,x1] x [y0,y1] x [0,h]: walls as slabs, floor and ceiling planes.
void room(Builder& b, double x0, double x1, double y0, double y1, double h, int wall_a, int wall_b,
          int floor, int ceiling) {
  const double t = 0.2;
  b.box({x0 - t, y0 - t, 0}, {x0, y1 + t, h}, wall_a);
  b.box({x1, y0 - t, 0}, {x1 + t, y1 + t, h}, wall_a);
  b.box({x0, y0 - t, 0}, {x1, y0, h}, wall_b);
  b.box({x0, y1, 0}, {x1, y1 + t, h}, wall_b);
  b.scene.ground_material = floor;
  b.scene.ceiling_height = h;
  b.scene.ceiling_material = ceiling;
  b.scene.sky = false;
}

// A poster on the wall plane x = const (facing +x or -x) or y = const.
void poster_x(Builder& b, double x, double dir, double yc, double zc, double w, double h, int mat) {
  const double d = 0.02 * dir;
  b.box({std::min(x, x + d), yc - w / 2, zc - h / 2}, {std::max(x, x + d), yc + w / 2, zc + h / 2},
        mat);
}
void poster_y(Builder& b, double y, double dir, double xc, double zc, double w, double h, int mat) {
  const double d = 0.02 * dir;
  b.box({xc - w / 2, std::min(y, y + d), zc - h / 2}, {xc + w / 2, std::max(y, y + d), zc + h / 2},
        mat);
}

void furnished_room(Builder& b) {
  const int wall = b.procedural([] { return brick_pattern(512, 11); }, "bricks", 2.0, 0.9);
  const int wall2 = b.procedural([] { return tile_pattern(512, 12); }, "wall panels", 1.8, 0.9);
  const int floor = b.procedural([] { return tile_pattern(512, 13); }, "floor tiles", 2.4, 0.85);
  const int ceiling = b.procedural([] { return tile_pattern(512, 14); }, "ceiling tiles", 4.8, 1.0);
  room(b, -4, 4, -3, 3, 3.0, wall, wall2, floor, ceiling);
  const int p1 = b.photo("baboon.jpg", 1.0), p2 = b.photo("fruits.jpg", 1.2),
            p3 = b.photo("starry_night.jpg", 1.4), p4 = b.photo("graf1.png", 1.6),
            p5 = b.photo("messi5.jpg", 1.2), p6 = b.photo("aero1.jpg", 1.3),
            p7 = b.photo("home.jpg", 1.2), p8 = b.photo("butterfly.jpg", 0.9);
  poster_x(b, -4, 1, -1.0, 1.6, 1.0, 1.0, p1);
  poster_x(b, -4, 1, 1.2, 1.5, 1.2, 0.9, p2);
  poster_x(b, 4, -1, -2.0, 1.7, 1.4, 1.0, p3);
  poster_y(b, -3, 1, -1.5, 1.5, 1.6, 1.1, p4);
  poster_y(b, -3, 1, 1.8, 1.6, 1.2, 0.8, p5);
  poster_y(b, 3, -1, -3.0, 1.6, 1.3, 0.9, p6);
  poster_y(b, 3, -1, 2.2, 1.8, 1.2, 0.9, p7);
  poster_x(b, 4, -1, 0.5, 2.3, 0.9, 0.6, p8);
  const int books = b.photo("box_in_scene.png", 0.8), wood = b.photo("board.jpg", 1.0, 0.7),
            fabric = b.procedural([] { return value_noise(512, 15, 6, 16); }, "fabric", 0.8, 0.6),
            metal = b.procedural([] { return value_noise(512, 16, 5, 4); }, "metal", 1.0, 0.8),
            rug = b.photo("orange.jpg", 1.2), boxes = b.photo("stuff.jpg", 0.7);
  b.box({-3.95, -2.2, 0}, {-3.5, 0.0, 2.0}, books);     // shelf
  b.box({-1.5, 2.25, 0}, {1.0, 2.95, 0.45}, fabric);    // sofa seat
  b.box({-1.5, 2.75, 0.45}, {1.0, 2.95, 0.9}, fabric);  // sofa back
  b.box({2.3, -1.0, 0.70}, {3.5, 0.6, 0.76}, wood);     // table top
  for (double x : {2.35, 3.45})
    for (double y : {-0.95, 0.55}) b.cylinder(x, y, 0.03, 0.0, 0.70, metal);
  b.box({3.4, 1.5, 0}, {3.95, 2.9, 1.2}, wood);  // cabinet
  b.cylinder(-3.3, 2.5, 0.05, 0.0, 1.6, metal);  // lamp
  b.cylinder(-3.3, 2.5, 0.22, 1.6, 1.9, fabric);
  b.cylinder(2.8, -2.4, 0.25, 0.0, 3.0, metal);      // pillar
  b.box({-1.0, -0.7, 0}, {1.0, 0.7, 0.01}, rug);     // rug
  b.box({-2.9, -2.9, 0}, {-2.3, -2.3, 0.6}, boxes);  // stacked boxes
  b.box({-2.8, -2.8, 0.6}, {-2.4, -2.4, 0.95}, boxes);
}

void office_room(Builder& b) {
  const int wall =
      b.procedural([] { return value_noise(512, 21, 7, 4); }, "office wall", 1.5, 0.95);
  const int wall2 = b.procedural([] { return brick_pattern(512, 22); }, "office bricks", 2.2, 0.85);
  const int floor = b.procedural([] { return value_noise(512, 23, 7, 16); }, "carpet", 1.0, 0.7);
  const int ceiling =
      b.procedural([] { return tile_pattern(512, 24); }, "office ceiling tiles", 4.8, 1.0);
  room(b, -6, 6, -4, 4, 3.0, wall, wall2, floor, ceiling);
  const int desk = b.photo("board.jpg", 1.0, 0.75), screen = b.photo("aero1.jpg", 0.5),
            screen2 = b.photo("home.jpg", 0.5), shelf = b.photo("box_in_scene.png", 0.8),
            board = b.photo("notes.png", 1.6), poster = b.photo("graf1.png", 1.5),
            poster2 = b.photo("leuvenA.jpg", 1.5), poster3 = b.photo("baboon.jpg", 1.0),
            pillar = b.procedural([] { return brick_pattern(512, 25); }, "pillar bricks", 1.0, 0.9),
            metal =
                b.procedural([] { return value_noise(512, 26, 5, 4); }, "office metal", 1.0, 0.8);
  b.box({-0.8, -0.4, 0.70}, {0.8, 0.4, 0.75}, desk);  // the desk island under the crossing
  b.box({-0.75, -0.35, 0}, {0.75, 0.35, 0.70}, metal);
  b.cylinder(-1.8, 0.0, 0.3, 0.0, 3.0, pillar);  // the two obstacles the eight loops around
  b.cylinder(1.8, 0.0, 0.3, 0.0, 3.0, pillar);
  for (double x : {-4.5, -2.0, 0.5, 3.0}) {  // desks along the north and south walls
    for (double side : {-1.0, 1.0}) {
      const double y = side * 3.55;
      b.box({x, y - 0.4, 0.72}, {x + 1.6, y + 0.4, 0.76}, desk);
      b.box({x + 0.05, y - 0.35, 0}, {x + 0.1, y + 0.35, 0.72}, metal);
      b.box({x + 1.5, y - 0.35, 0}, {x + 1.55, y + 0.35, 0.72}, metal);
      b.box({x + 0.5, y + side * 0.2 - 0.02, 0.76}, {x + 1.1, y + side * 0.2 + 0.02, 1.15},
            side > 0 ? screen : screen2);
    }
  }
  b.box({-5.95, -1.5, 0}, {-5.5, 1.5, 2.1}, shelf);
  b.box({5.5, -2.5, 0}, {5.95, -0.5, 1.9}, shelf);
  poster_x(b, 6, -1, 1.5, 1.5, 2.0, 1.2, board);
  poster_y(b, -4, 1, -5.2, 1.8, 1.0, 1.2, poster);
  poster_y(b, 4, -1, 5.2, 1.8, 1.2, 1.0, poster2);
  poster_x(b, -6, 1, 2.8, 1.7, 0.9, 0.9, poster3);
}

// Urban canyon: streets along the axis-aligned route, buildings on both
// sides (rejected where they would block any street) and far towers.
struct Street {
  Eigen::Vector2d lo, hi;  // corridor rectangle
};

void urban_city(Builder& b, const std::vector<Eigen::Vector2d>& route, double half_width) {
  std::vector<Street> streets;
  for (std::size_t i = 1; i < route.size(); ++i) {
    const Eigen::Vector2d lo =
        route[i - 1].cwiseMin(route[i]) - Eigen::Vector2d::Constant(half_width);
    const Eigen::Vector2d hi =
        route[i - 1].cwiseMax(route[i]) + Eigen::Vector2d::Constant(half_width);
    streets.push_back({lo, hi});
  }
  auto blocked = [&](const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, double margin) {
    for (const auto& s : streets) {
      if (lo.x() < s.hi.x() + margin && hi.x() > s.lo.x() - margin && lo.y() < s.hi.y() + margin &&
          hi.y() > s.lo.y() - margin)
        return true;
    }
    return false;
  };
  std::vector<int> facades = {
      b.procedural([] { return window_facade(512, 31); }, "facade A", 14.0),
      b.procedural([] { return window_facade(512, 32); }, "facade B", 18.0, 0.9),
      b.procedural([] { return window_facade(512, 33); }, "facade C", 11.0, 0.8),
      b.photo("building.jpg", 20.0),
      b.photo("leuvenA.jpg", 16.0),
      b.procedural([] { return brick_pattern(512, 34); }, "brick facade", 6.0, 0.9),
  };
  b.scene.ground_material =
      b.procedural([] { return value_noise(512, 35, 8, 8); }, "asphalt", 10.0, 0.6);
  b.scene.sky = true;
  b.scene.sky_texture = cached("proc:clouds", [] {
    return std::make_shared<Texture>(value_noise(512, 36, 6, 4), "clouds");
  });
  std::mt19937 rng(2024);  // fixed: the city is the same for every seed
  std::uniform_real_distribution<double> width(8, 22), gap(0.5, 4), depth(10, 22), height(8, 42),
      setback(0.3, 2.0);
  std::uniform_int_distribution<int> pick(0, static_cast<int>(facades.size()) - 1);
  for (std::size_t i = 1; i < route.size(); ++i) {
    const Eigen::Vector2d a = route[i - 1], c = route[i];
    const Eigen::Vector2d dir = (c - a).normalized(), normal(-dir.y(), dir.x());
    const double len = (c - a).norm();
    for (double side : {-1.0, 1.0}) {
      for (double s = -30.0; s < len + 30.0;) {
        const double w = width(rng), dpt = depth(rng), off = half_width + setback(rng);
        const Eigen::Vector2d p0 = a + dir * s + normal * side * off;
        const Eigen::Vector2d p1 = p0 + dir * w + normal * side * dpt;
        const Eigen::Vector2d lo = p0.cwiseMin(p1), hi = p0.cwiseMax(p1);
        if (!blocked(lo, hi, 0.2)) {
          // Named draws, the facade first: the order of a call's arguments
          // is unspecified and this is x86-64 GCC's (docs/development.md,
          // "Raspberry Pi"), so the street is the same on a Pi.
          const int facade = pick(rng);
          const double top = height(rng);
          b.box({lo.x(), lo.y(), 0}, {hi.x(), hi.y(), top}, facades[facade]);
        }
        s += w + gap(rng);
      }
    }
  }
  // Far structure: towers well away from the streets.
  Eigen::Vector2d lo = route.front(), hi = route.front();
  for (const auto& p : route) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  std::uniform_real_distribution<double> fx(lo.x() - 160, hi.x() + 160),
      fy(lo.y() - 160, hi.y() + 160), size(15, 35), tall(45, 130);
  for (int k = 0, placed = 0; k < 2000 && placed < 90; ++k) {
    const double cy = fy(rng), cx = fx(rng);  // y first, as above
    const Eigen::Vector2d c(cx, cy);
    const double s = size(rng);
    const Eigen::Vector2d tlo = c - Eigen::Vector2d::Constant(s / 2),
                          thi = c + Eigen::Vector2d::Constant(s / 2);
    if (blocked(tlo, thi, 28.0)) continue;
    const int facade = pick(rng);
    const double top = tall(rng);
    b.box({tlo.x(), tlo.y(), 0}, {thi.x(), thi.y(), top}, facades[facade]);
    ++placed;
  }
}

// Arc-length path along an axis-aligned polyline with corners rounded by
// quarter circles of radius R.
struct RoundedRoute {
  struct Piece {
    bool arc;
    Eigen::Vector2d a, b;  // line: from a to b; arc: centre a, b = (start angle, signed sweep)
    double r, len;
  };
  std::vector<Piece> pieces;
  double length = 0;
  RoundedRoute(const std::vector<Eigen::Vector2d>& pts, double R) {
    Eigen::Vector2d cur = pts[0];
    for (std::size_t i = 1; i < pts.size(); ++i) {
      const Eigen::Vector2d d = (pts[i] - pts[i - 1]).normalized();
      Eigen::Vector2d end = pts[i];
      if (i + 1 < pts.size()) end -= d * R;
      pieces.push_back({false, cur, end, 0, (end - cur).norm()});
      if (i + 1 < pts.size()) {
        const Eigen::Vector2d d2 = (pts[i + 1] - pts[i]).normalized();
        const double turn = d.x() * d2.y() - d.y() * d2.x();  // +1 left, -1 right
        const Eigen::Vector2d n(-d.y() * turn, d.x() * turn);
        const Eigen::Vector2d centre = end + n * R;
        const double start = std::atan2(end.y() - centre.y(), end.x() - centre.x());
        pieces.push_back({true, centre, {start, turn * kPi / 2}, R, R * kPi / 2});
        cur = pts[i] + d2 * R;
      }
    }
    for (const auto& p : pieces) length += p.len;
  }
  // Position and heading at arc length s.
  std::pair<Eigen::Vector2d, double> at(double s) const {
    s = std::clamp(s, 0.0, length);
    double heading_offset = 0;
    for (const auto& p : pieces) {
      if (s <= p.len || &p == &pieces.back()) {
        if (!p.arc) {
          const Eigen::Vector2d d = (p.b - p.a).normalized();
          return {p.a + d * std::min(s, p.len), std::atan2(d.y(), d.x()) + heading_offset};
        }
        const double ang = p.b.x() + p.b.y() * (s / p.len);
        const Eigen::Vector2d pos = p.a + p.r * Eigen::Vector2d(std::cos(ang), std::sin(ang));
        const double heading = ang + (p.b.y() > 0 ? kPi / 2 : -kPi / 2);
        return {pos, heading + heading_offset};
      }
      s -= p.len;
    }
    return {pieces.back().b, 0};
  }
};

double gerono_length() {
  double len = 0;
  Eigen::Vector2d prev(0, 0);
  for (int i = 1; i <= 20000; ++i) {
    const double phi = 2 * kPi * i / 20000;
    const Eigen::Vector2d p(std::sin(phi), std::sin(phi) * std::cos(phi));
    len += (p - prev).norm();
    prev = p;
  }
  return len;
}

}  // namespace

Preset parse_preset(const std::string& name) {
  if (name == "short") return Preset::kShort;
  if (name == "full") return Preset::kFull;
  throw Error("unknown preset '" + name + "' (choose short or full)");
}

std::vector<std::string> scene_names() {
  return {"urban-canyon",   "indoor",       "office",         "line",        "liftoff",
          "square-heading", "square-fixed", "circle-heading", "circle-fixed"};
}

SceneSpec make_scene(const std::string& name, Preset preset, unsigned seed, bool with_world) {
  SceneSpec spec;
  spec.name = name;
  Builder b{spec.scene};
  const bool is_short = preset == Preset::kShort;
  const double hover = is_short ? 0.2 : 1.0;
  double wobble = 0.01, yaw_wobble = 0.01;
  PathDesign design;
  double T = 0, length = 0;
  if (name == "indoor" || name == "circle-heading" || name == "circle-fixed") {
    if (with_world) furnished_room(b);
    const bool indoor = name == "indoor";
    const double r = indoor ? 1.5 : 1.0, z = indoor ? 1.2 : 1.0, laps = indoor ? 3 : 1;
    const double move = indoor ? 40.0 : 12.0;
    const bool heading = name != "circle-fixed";
    T = hover + move + 1.0;
    length = 2 * kPi * r * laps;
    design = [=](double t) {
      const double phi = 2 * kPi * laps * cruise(t - hover, move, indoor ? 3.0 : 2.0);
      return Waypoint{{r * std::cos(phi), r * std::sin(phi), z}, heading ? phi + kPi / 2 : 0.0};
    };
    spec.description = indoor ? "furnished room, 3 m diameter circle flown 3 times at 1.2 m"
                              : std::string("lab room, 2 m diameter circle, heading ") +
                                    (heading ? "along the path" : "fixed");
  } else if (name == "line" || name == "liftoff" || name == "square-heading" ||
             name == "square-fixed") {
    if (with_world) furnished_room(b);
    MoveSequence seq;
    if (name == "line") {
      seq.start = {{-std::sqrt(0.5), -std::sqrt(0.5), 1.0}, 0.0};
      seq.moves = {{hover, seq.start.position, 0},
                   {5.0, {std::sqrt(0.5), std::sqrt(0.5), 1.0}, 0},
                   {1.0, {std::sqrt(0.5), std::sqrt(0.5), 1.0}, 0}};
      spec.description = "lab room, 2 m line in x-y at 1 m";
    } else if (name == "liftoff") {
      seq.start = {{0, 0, 0.08}, 0.0};
      seq.moves = {{hover, seq.start.position, 0}, {5.0, {0, 0, 1.58}, 0}, {1.5, {0, 0, 1.58}, 0}};
      spec.description = "lab room, 1.5 m lift-off from the floor";
    } else {
      const bool heading = name == "square-heading";
      const Eigen::Vector3d c[4] = {{-1, -1, 1}, {1, -1, 1}, {1, 1, 1}, {-1, 1, 1}};
      seq.start = {c[0], 0.0};
      seq.moves.push_back({hover, c[0], 0});
      double yaw = 0;
      for (int k = 1; k <= 4; ++k) {
        seq.moves.push_back({3.5, c[k % 4], yaw});
        if (heading && k < 4) {
          yaw += kPi / 2;
          seq.moves.push_back({2.0, c[k % 4], yaw});
        } else {
          seq.moves.push_back({0.5, c[k % 4], yaw});
        }
      }
      seq.moves.push_back({1.0, c[0], yaw});
      spec.description = std::string("lab room, 2 m square at 1 m, heading ") +
                         (heading ? "along the path (turns at the corners)" : "fixed");
    }
    T = seq.duration();
    length = name == "line" ? 2.0 : name == "liftoff" ? 1.5 : 8.0;
    design = seq;
  } else if (name == "office") {
    if (with_world) office_room(b);
    // Take-off 1.15 m, figure-of-eight 17.1 m, landing 1.15 m: 19.4 m.
    const double A = 17.1 / gerono_length(), z0 = 0.05, z1 = 1.2;
    const double rest = 0.5, takeoff = 3.5, eight = 29.4, landing = 4.5;
    const double yaw0 = -kPi / 2;  // tangent at phi = pi/2
    T = rest + takeoff + eight + landing + rest;
    length = 19.4;
    design = [=](double t) {
      const Eigen::Vector3d start(A, 0, z0);
      if (t < rest + takeoff) {
        return Waypoint{start + Eigen::Vector3d(0, 0, (z1 - z0) * min_jerk((t - rest) / takeoff)),
                        yaw0};
      }
      if (t > rest + takeoff + eight) {
        const double s = min_jerk((t - rest - takeoff - eight) / landing);
        return Waypoint{{A, 0, z1 - (z1 - z0) * s}, yaw0};
      }
      const double phi = kPi / 2 + 2 * kPi * cruise(t - rest - takeoff, eight, 3.0);
      const double yaw = std::atan2(std::cos(2 * phi), std::cos(phi));
      // Unwrap against the start heading (the eight's total turning is 0).
      double y = yaw;
      while (y - yaw0 > kPi) y -= 2 * kPi;
      while (y - yaw0 < -kPi) y += 2 * kPi;
      return Waypoint{{A * std::sin(phi), A * std::sin(phi) * std::cos(phi), z1}, y};
    };
    // The tangent heading of the eight sweeps more than +-pi around yaw0:
    // keep it continuous by tracking the previous value along the design.
    auto raw = design;
    design = [raw, T](double t) {
      Waypoint w = raw(t);
      double prev = raw(0).yaw;
      const int steps = static_cast<int>(std::ceil(t / 0.01));
      for (int i = 1; i <= steps; ++i) {
        double y = raw(std::min(t, i * 0.01)).yaw;
        while (y - prev > kPi) y -= 2 * kPi;
        while (y - prev < -kPi) y += 2 * kPi;
        prev = y;
      }
      w.yaw = prev;
      (void)T;
      return w;
    };
    spec.description =
        "office, figure-of-eight around two pillars over a desk island, 19.4 m in 38.4 s, lands at "
        "the start";
  } else if (name == "urban-canyon") {
    const std::vector<Eigen::Vector2d> route = {{0, 0}, {130, 0}, {130, 90}, {250, 90}, {250, 163}};
    if (with_world) urban_city(b, route, 9.0);
    const RoundedRoute path(route, 10.0);
    const double move = path.length / 5.0 + 4.0;
    T = hover + move + 1.0;
    length = path.length;
    wobble = 0.05;
    yaw_wobble = 0.02;
    design = [path, hover, move](double t) {
      const double s = path.length * cruise(t - hover, move, 4.0);
      const auto [p, heading] = path.at(s);
      const double z = 6.0 - 2.0 * std::cos(2 * kPi * s / 160.0);
      return Waypoint{{p.x(), p.y(), z}, heading};
    };
    spec.description =
        "urban canyon: street of facades with far towers, ~400 m, 3 turns, 4-8 m height, ~5 m/s";
  } else {
    std::string names;
    for (const auto& n : scene_names()) names += (names.empty() ? "" : ", ") + n;
    throw Error("unknown scene '" + name + "' (choose " + names + ")");
  }
  spec.design_duration = T;
  spec.design_length_m = length;
  spec.duration = is_short ? std::min(T, hover + 3.0) : T;
  const Wobble w(seed, wobble, yaw_wobble, T);
  spec.design = [design, w](double t) { return w.apply(design(t), t); };
  spec.used_procedural_fallback = b.fallback;
  spec.scene.build();
  return spec;
}

}  // namespace aploop::sim
