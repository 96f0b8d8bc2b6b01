// Geometric reasoning benchmark (issue 10, docs/benchmarks.md): renders the
// thesis-style scenes geo1..geo3 and random tables with `sim` (10 views,
// exact ground truth with FCL), then measures
//  - access cones per ordered pair of the truth, thesis's method and ours:
//    strict (the computed cone lies inside the true one, and is not empty),
//    relaxed (its centre lies inside), centre angular error and IoU; per
//    single view (the thesis's protocol: one recording per trial) and, for
//    ours, the ten views fused;
//  - SEM precision/recall (touching pairs and supports) at depth noise 0, 1
//    and 2 (x the sensor), from labels and from LCCP / Euclidean segments;
//  - the time of SEM + cones of a 10-object table from one 640x480 view.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <mutex>
#include <numbers>
#include <set>

#include "aploop/core/cpu_time.hpp"
#include "aploop/core/error.hpp"
#include "aploop/core/parallel.hpp"
#include "aploop/core/stopwatch.hpp"
#include "aploop/geometry/access_cone.hpp"
#include "aploop/geometry/perception.hpp"
#include "aploop/sim/tabletop_catalog.hpp"
#include "aploop/sim/tabletop_dataset.hpp"
#include "aploop/sim/tabletop_truth.hpp"
#include "aploop/sim/tabletop_truth_io.hpp"
#include "bench_cli.hpp"

namespace fs = std::filesystem;
using namespace aploop;
using namespace aploop::geometry;

namespace {

struct Tally {
  int n = 0, strict = 0, relaxed = 0;
  int empty = 0;  ///< strict failures with an empty cone (the others hold a wrong direction)
  double iou = 0, centre_deg = 0;
  int centres = 0;
  void add(const DirectionSet& c, const DirectionSet& t) {
    ++n;
    empty += c.empty();
    const auto cc = c.centre();
    strict += !c.empty() && c.is_subset_of(t);
    relaxed += cc && t.contains(*cc);
    iou += geometry_iou(c, t);
    if (cc && t.centre())
      centre_deg += angular_distance(*cc, *t.centre()) * 180 / std::numbers::pi, ++centres;
  }
  Tally& operator+=(const Tally& o) {
    n += o.n, strict += o.strict, relaxed += o.relaxed, iou += o.iou, empty += o.empty;
    centre_deg += o.centre_deg, centres += o.centres;
    return *this;
  }
  static double geometry_iou(const DirectionSet& a, const DirectionSet& b) {
    return aploop::iou(a, b);
  }
  void print(const std::string& what, std::ostream& out = std::cout) const {
    out << std::fixed << std::setprecision(1) << "  " << std::left << std::setw(44) << what
        << std::right << std::setw(5) << n << "  strict " << std::setw(5)
        << (n ? 100.0 * strict / n : 0) << " %  relaxed " << std::setw(5)
        << (n ? 100.0 * relaxed / n : 0) << " %  IoU " << std::setprecision(2) << (n ? iou / n : 0)
        << "  centre err " << std::setprecision(1) << (centres ? centre_deg / centres : 0)
        << " deg  (strict misses: " << n - strict - empty << " wrong, " << empty << " empty)\n";
  }
};

struct PR {
  int tp = 0, fp = 0, fn = 0;
  PR& operator+=(const PR& o) {
    tp += o.tp, fp += o.fp, fn += o.fn;
    return *this;
  }
  void add(const std::set<std::pair<std::string, std::string>>& got,
           const std::set<std::pair<std::string, std::string>>& truth) {
    for (const auto& g : got) (truth.count(g) ? tp : fp)++;
    for (const auto& t : truth) fn += !got.count(t);
  }
  [[nodiscard]] std::string text() const {
    std::ostringstream s;
    s << std::fixed << std::setprecision(1) << "P " << std::setw(5)
      << (tp + fp ? 100.0 * tp / (tp + fp) : 100) << " % R " << std::setw(5)
      << (tp + fn ? 100.0 * tp / (tp + fn) : 100) << " %";
    return s.str();
  }
};

std::pair<std::string, std::string> sorted(std::string a, std::string b) {
  if (b < a) std::swap(a, b);
  return {a, b};
}

fs::path render(const sim::TabletopWorld& world, double noise, bool access, std::uint64_t seed,
                const fs::path& dir, int threads = 0) {
  sim::TabletopDatasetOptions o;
  o.render.threads = o.truth.threads = threads;  // (the results do not depend on it)
  o.render.noise.factor = noise;
  o.truth.access_sets = access;
  o.seed = seed;
  o.overwrite = true;
  write_tabletop_dataset(world, o, dir);
  return dir;
}

/// Renames segmented objects after the truth label most of their points
/// carry (a segment that is mostly table or shares its label with a larger
/// segment keeps its own name and counts as a wrong object).
void name_segments(Observation& obs, const SceneInput& in) {
  std::map<std::tuple<float, float, float>, std::uint32_t> label_of;
  for (const auto& v : in.views)
    for (std::size_t i = 0; i < v.size(); ++i)
      label_of[{v.points[i].x(), v.points[i].y(), v.points[i].z()}] = v.labels[i];
  std::map<std::uint32_t, std::size_t> best_size;
  std::vector<std::pair<std::uint32_t, std::size_t>> major(obs.objects.size());
  for (std::size_t k = 0; k < obs.objects.size(); ++k) {
    std::map<std::uint32_t, std::size_t> count;
    for (const auto& p : obs.objects[k].points) ++count[label_of[{p.x(), p.y(), p.z()}]];
    auto it = std::max_element(count.begin(), count.end(),
                               [](const auto& a, const auto& b) { return a.second < b.second; });
    major[k] = {it->first, obs.objects[k].points.size()};
    if (2 * it->second > obs.objects[k].points.size())
      best_size[it->first] = std::max(best_size[it->first], obs.objects[k].points.size());
    else
      major[k].first = 0;
  }
  for (std::size_t k = 0; k < obs.objects.size(); ++k) {
    const auto* info = in.labels->find(major[k].first);
    if (info != nullptr && !info->is_table() && best_size[major[k].first] == major[k].second)
      obs.objects[k].name = info->name;
  }
}

/// The closest voxel pair of objects a and b of `obs` (b = -1: the table
/// plane, the lowest voxel's height) and tau at its depth, for --sem-details.
std::pair<double, double> closest_approach(const Observation& obs, int a, int b,
                                           const SemOptions& o) {
  double best = std::numeric_limits<double>::infinity();
  Eigen::Vector3f at = Eigen::Vector3f::Zero();
  for (const auto& p : obs.objects[a].voxels) {
    if (b < 0) {
      const double z = obs.table.height(p);
      if (z < best) best = z, at = p;
      continue;
    }
    for (const auto& q : obs.objects[b].voxels) {
      const double d = (p - q).norm();
      if (d < best) best = d, at = 0.5f * (p + q);
    }
  }
  if (!std::isfinite(best)) return {best, 0.0};
  return {best, touching_threshold((at - obs.viewpoint).norm(), obs.voxel_size, o)};
}

/// One line per wrong or missed relation of a SEM run (--sem-details): the
/// true distance of the bodies, the closest voxels' distance and tau there.
void sem_details(std::ostream& out, const std::string& where, const sim::TabletopWorld& world,
                 const Observation& obs, const SemOptions& o, const SemResult& sem,
                 const std::set<std::pair<std::string, std::string>>& got_touch,
                 const std::set<std::pair<std::string, std::string>>& truth_touch,
                 const std::set<std::pair<std::string, std::string>>& got_sup,
                 const std::set<std::pair<std::string, std::string>>& truth_sup) {
  const auto body = [&](const std::string& name) {
    if (name == "table") return 0;
    for (std::size_t i = 0; i < world.objects.size(); ++i)
      if (world.objects[i].name == name) return static_cast<int>(i + 1);
    return -1;
  };
  const auto object = [&](const std::string& name) {
    if (name == "table") return std::optional<int>(-1);
    const auto k = obs.find(name);
    return k ? std::optional<int>(static_cast<int>(*k)) : std::nullopt;
  };
  const auto line = [&](const char* what, const std::pair<std::string, std::string>& r) {
    out << std::fixed << std::setprecision(1) << "  " << where << ": " << what << " " << r.first
        << " / " << r.second;
    const int ba = body(r.first), bb = body(r.second);
    if (ba >= 0 && bb >= 0)
      out << ": true distance " << 1e3 * sim::body_distance(world, ba, bb) << " mm";
    auto a = object(r.first), b = object(r.second);
    if (a && *a < 0) std::swap(a, b);
    if (!a || !b) {
      out << ", not both seen\n";
      return;
    }
    const auto [d, tau] = closest_approach(obs, *a, *b, o);
    out << ", closest voxels " << 1e3 * d << " mm, tau " << 1e3 * tau << " mm";
    for (const auto& c : sem.contacts)
      if (c.resting && c.a == *a && c.b == *b)
        out << " (resting rule, gap " << 1e3 * c.distance << " mm)";
    out << "\n";
  };
  // Every pair of objects seen closer than 3 cm in truth: the separation
  // between touching and near pairs that the threshold has to make.
  for (std::size_t i = 0; i < world.objects.size(); ++i)
    for (std::size_t j = i + 1; j < world.objects.size(); ++j) {
      const auto a = obs.find(world.objects[i].name), b = obs.find(world.objects[j].name);
      const double t = sim::body_distance(world, static_cast<int>(i + 1), static_cast<int>(j + 1));
      if (!a || !b || t > 0.03) continue;
      const auto [d, tau] = closest_approach(obs, static_cast<int>(*a), static_cast<int>(*b), o);
      out << std::fixed << std::setprecision(1) << "  " << where << ": gap "
          << world.objects[i].name << " / " << world.objects[j].name << " true " << 1e3 * t
          << " measured " << 1e3 * d << " tau " << 1e3 * tau << "\n";
    }
  for (const auto& t : truth_touch)
    if (!got_touch.count(t)) line("missed touching", t);
  for (const auto& g : got_touch)
    if (!truth_touch.count(g)) line("false touching", g);
  for (const auto& t : truth_sup)
    if (!got_sup.count(t)) line("missed support", t);
  for (const auto& g : got_sup)
    if (!truth_sup.count(g)) line("false support", g);
}

/// Where a table's time goes: CPU seconds of the thread that runs it.
struct Times {
  double truth = 0, perceive = 0, thesis = 0, ours = 0, fused = 0, sem = 0;
  int thesis_n = 0, ours_n = 0, fused_n = 0;
  Times& operator+=(const Times& o) {
    truth += o.truth, perceive += o.perceive, thesis += o.thesis, ours += o.ours;
    fused += o.fused, sem += o.sem;
    thesis_n += o.thesis_n, ours_n += o.ours_n, fused_n += o.fused_n;
    return *this;
  }
};

/// A thread's CPU clock, for the Times.
class CpuClock {
 public:
  void restart() { start_ = thread_cpu_seconds(); }
  [[nodiscard]] double elapsed_seconds() const { return thread_cpu_seconds() - start_; }

 private:
  double start_ = thread_cpu_seconds();
};

std::uint64_t hash(const DirectionSet& d) {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a 64 of the text form
  for (const char c : d.to_text()) h = (h ^ static_cast<unsigned char>(c)) * 1099511628211ull;
  return h;
}

/// What one table gives.
struct TableResult {
  std::map<std::string, Tally> thesis_pair, ours_pair;  // per ordered pair
  std::map<std::string, Tally> ours_class;  // ours, single view, per kind of pair (--breakdown)
  std::map<std::string, Tally> fused_pair;  // ours, 10 views fused, per ordered pair (--breakdown)
  Tally thesis, ours, fused;
  std::map<std::string, PR> sem_touch, sem_support;
  /// The same against the relations among objects some view shows (an
  /// object no view shows, a ball inside a cup, cannot be perceived), and
  /// how many relations had an object no view shows.
  std::map<std::string, PR> seen_touch, seen_support;
  std::map<std::string, int> unseen;
  std::vector<std::string> errors;  ///< runs refused with an error
  std::string dump;                 ///< --dump lines
  std::string sem_details;          ///< --sem-details lines
  Times times;
  std::size_t pairs = 0;
};

/// CPU ms (this thread, best of `reps`) of observe, SEM and the cones that
/// perceive() computes (every pair within esec_radius, ours) on `in`.
struct PhaseCpu {
  double observe = 1e18, sem = 1e18, cones = 1e18;
  std::size_t points = 0, objects = 0, pairs = 0;
};
PhaseCpu phase_cpu(const SceneInput& in, const PerceiveOptions& po, int reps) {
  PhaseCpu r;
  for (const auto& v : in.views) r.points += v.size();
  for (int rep = 0; rep < reps; ++rep) {
    CpuClock c;
    const Observation obs =
        observe(in.views, in.labels ? &*in.labels : nullptr, po.observe, in.source);
    r.observe = std::min(r.observe, 1e3 * c.elapsed_seconds());
    c.restart();
    const SemResult sem = extract_sem(obs, po.sem);
    r.sem = std::min(r.sem, 1e3 * c.elapsed_seconds());
    c.restart();
    std::size_t pairs = 0;
    const int n = static_cast<int>(obs.objects.size());
    for (int a = 0; a < n; ++a)
      for (int b = kTable; b < n; ++b)
        if (a != b && within_distance(obs, a, b, po.esec_radius)) {
          (void)access_cone(obs, a, b, ConeMethod::kFreeSpace, po.cones, sem.supports);
          ++pairs;
        }
    r.cones = std::min(r.cones, 1e3 * c.elapsed_seconds());
    r.objects = obs.objects.size(), r.pairs = pairs;
  }
  return r;
}

/// Renders one table, computes its cones (both methods, single views and
/// fused) and its SEM at noise 0, 1, 2; `tmp` is its own scratch folder.
TableResult run_table(const std::string& wname, const sim::TabletopWorld& world, PerceiveOptions po,
                      bool skip_segmented, bool sensor_noise_only, bool dumping, int threads,
                      double cone_noise, bool sem_only, bool details, const fs::path& tmp) {
  TableResult result;
  Times& times = result.times;
  std::ostringstream dump;
  CpuClock clock;
  // --- cones at the sensor's noise ---
  const fs::path dir = render(world, cone_noise, !sem_only, 7, tmp / "n1", threads);
  po.sem.noise_scale = cone_noise;  // (the SEM that feeds the cones)
  const sim::TruthFile truth = sim::read_tabletop_truth(dir / "truth.json");
  times.truth = clock.elapsed_seconds();
  po.cones.travel = truth.options.sweep_distance;
  CloudReadOptions ro;
  const SceneInput in = read_scene_input(dir, ro);
  result.pairs = truth.access.size();
  std::optional<Perception> fused_perception;  // its SEM = the run from labels at noise 1
  if (!sem_only) try {
      clock.restart();
      fused_perception = perceive(in, nullptr, po);
      const Perception& fused = *fused_perception;
      // Per single view.
      std::vector<std::optional<Perception>> single(in.views.size());
      for (std::size_t v = 0; v < in.views.size(); ++v) {
        SceneInput one{in.source + " view " + std::to_string(v), {in.views[v]}, in.labels};
        try {
          single[v] = perceive(one, nullptr, po);
        } catch (const Error&) {
          // an object with too few points in this view: no trial from it
        }
      }
      times.perceive = clock.elapsed_seconds();
      const auto kind_of = [&](const std::string& name) {
        for (const auto& ob : truth.objects)
          if (ob.name == name) return ob.kind;
        return std::string("?");
      };
      const auto has = [](const auto& list, const std::string& a, const std::string& b) {
        return std::find(list.begin(), list.end(), std::pair(a, b)) != list.end();
      };
      for (const auto& acc : truth.access) {
        const std::string key = wname + ": " + acc.from + " -> " + acc.to;
        // The kind of pair: the kinds, and how they touch in the truth.
        const std::string relation =
            has(truth.supports, acc.from, acc.to)   ? "rests on"
            : has(truth.supports, acc.to, acc.from) ? "carries"
            : has(truth.touching, acc.from, acc.to) || has(truth.touching, acc.to, acc.from)
                ? "touches"
                : "near";
        const std::string kind_key = kind_of(acc.from) + " " + relation + " " + kind_of(acc.to);
        const auto cone = [&](const Perception& p, ConeMethod m, const std::string& view,
                              double& seconds, int& count) -> std::optional<DirectionSet> {
          const auto& obs = p.observation;
          const auto a = obs.find(acc.from);
          const int b = acc.to == obs.table_name ? kTable
                        : obs.find(acc.to)       ? static_cast<int>(*obs.find(acc.to))
                                                 : -2;
          if (!a || b == -2) return std::nullopt;  // not seen in this view
          const CpuClock cone_clock;
          DirectionSet free =
              access_cone(obs, static_cast<int>(*a), b, m, po.cones, p.sem.supports).free;
          seconds += cone_clock.elapsed_seconds(), ++count;
          if (dumping)
            dump << key << " | " << view << " | " << (m == ConeMethod::kThesis ? "thesis" : "ours")
                 << " " << std::hex << hash(free) << std::dec << "\n";
          return free;
        };
        if (auto c = cone(fused, ConeMethod::kFreeSpace, "fused", times.fused, times.fused_n)) {
          result.fused.add(*c, acc.free), result.fused_pair[key].add(*c, acc.free);
        }
        for (std::size_t v = 0; v < single.size(); ++v) {
          const auto& s = single[v];
          if (!s) continue;
          const std::string view = "view " + std::to_string(v);
          if (auto c = cone(*s, ConeMethod::kThesis, view, times.thesis, times.thesis_n)) {
            result.thesis.add(*c, acc.free), result.thesis_pair[key].add(*c, acc.free);
          }
          if (auto c = cone(*s, ConeMethod::kFreeSpace, view, times.ours, times.ours_n)) {
            result.ours.add(*c, acc.free), result.ours_pair[key].add(*c, acc.free);
            result.ours_class[kind_key].add(*c, acc.free);
          }
        }
      }
    } catch (const Error& e) {
      result.errors.push_back(wname + ": " + e.what());
    }
  // --- SEM at noise 0, 1, 2 ---
  clock.restart();
  std::set<std::pair<std::string, std::string>> t_touch, t_sup;
  for (const auto& [a, b] : truth.touching) t_touch.insert(sorted(a, b));
  for (const auto& s : truth.supports) t_sup.insert(s);
  for (double noise : {0.0, 1.0, 2.0}) {
    if (sensor_noise_only && noise != cone_noise) continue;
    const fs::path d =
        noise == cone_noise ? dir : render(world, noise, false, 7, tmp / "nx", threads);
    // (at noise 1 from labels the fused perception above is this very run)
    const SceneInput sin = noise == cone_noise ? in : read_scene_input(d, ro);
    // The objects some view shows: at least 20 points over all views (what
    // observe() needs to judge a label).
    std::map<std::uint32_t, std::size_t> points_of;
    for (const auto& v : sin.views)
      for (const auto l : v.labels) ++points_of[l];
    std::set<std::string> shown{"table"};
    for (const auto& [label, count] : points_of)
      if (const auto* info = sin.labels->find(label); info != nullptr && count >= 20)
        shown.insert(info->name);
    const auto among_shown = [&](const std::set<std::pair<std::string, std::string>>& all) {
      std::set<std::pair<std::string, std::string>> out;
      for (const auto& r : all)
        if (shown.count(r.first) && shown.count(r.second)) out.insert(r);
      return out;
    };
    const auto s_touch = among_shown(t_touch), s_sup = among_shown(t_sup);
    for (const std::string mode : {"labels", "lccp", "euclidean"}) {
      if (skip_segmented && mode != "labels") continue;
      const std::string key = mode + " noise " + std::to_string(static_cast<int>(noise));
      try {
        PerceiveOptions so = po;
        so.sem.noise_scale = noise;
        so.observe.noise_scale = noise;  // as perceive() does: the views' gate at this noise
        so.observe.use_labels = mode == "labels";
        so.observe.segment = mode == "lccp" ? SegmentMethod::kLccp : SegmentMethod::kEuclidean;
        std::optional<SemResult> run;
        std::optional<Observation> seen;
        const Observation* obs = nullptr;
        if (mode == "labels" && noise == cone_noise && fused_perception) {
          run = fused_perception->sem, obs = &fused_perception->observation;
        } else {
          seen = observe(sin.views, &*sin.labels, so.observe, sin.source);
          if (mode != "labels") name_segments(*seen, sin);
          run = extract_sem(*seen, so.sem), obs = &*seen;
        }
        const SemResult& sem = *run;
        std::set<std::pair<std::string, std::string>> g_touch, g_sup;
        const auto& s = sem.scene;
        const auto tname = [&](std::size_t i) {
          return s.is_global_support(i) ? std::string("table") : s.name(i);
        };
        for (std::size_t i = 0; i < s.size(); ++i) {
          for (std::size_t j = i + 1; j < s.size(); ++j)
            if (s.touching(i, j)) g_touch.insert(sorted(tname(i), tname(j)));
          if (s.support(i) != sec::kNone) g_sup.insert({tname(i), tname(s.support(i))});
        }
        result.sem_touch[key].add(g_touch, t_touch);
        result.sem_support[key].add(g_sup, t_sup);
        result.seen_touch[key].add(g_touch, s_touch);
        result.seen_support[key].add(g_sup, s_sup);
        result.unseen[key] +=
            static_cast<int>(t_touch.size() - s_touch.size() + t_sup.size() - s_sup.size());
        if (details) {
          std::ostringstream d;
          sem_details(d, wname + " " + key, world, *obs, so.sem, sem, g_touch, t_touch, g_sup,
                      t_sup);
          result.sem_details += d.str();
        }
      } catch (const Error& e) {
        result.errors.push_back(wname + " " + key + ": " + e.what());
        result.sem_touch[key].fn += static_cast<int>(t_touch.size());
        result.sem_support[key].fn += static_cast<int>(t_sup.size());
        result.seen_touch[key].fn += static_cast<int>(s_touch.size());
        result.seen_support[key].fn += static_cast<int>(s_sup.size());
      }
    }
  }
  times.sem = clock.elapsed_seconds();
  result.dump = dump.str();
  return result;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("Access cones and SEM extraction against the exact ground truth (issue 10)");
  int random_tables = 20;
  std::uint64_t seed = 1;
  bool skip_segmented = false;
  app.add_option("--random", random_tables, "Random tables besides geo1..geo3")
      ->capture_default_str();
  app.add_option("--seed", seed, "First random table's seed")->capture_default_str();
  app.add_flag("--no-segmented", skip_segmented, "Skip the LCCP / Euclidean SEM runs");
  bool no_span_own_top = false;
  app.add_flag(
      "--no-span-own-top", no_span_own_top,
      "Ours without ConeOptions::span_own_top (A's top spans what is hidden under a stack)");
  double cone_noise = 1.0;
  app.add_option("--cone-noise", cone_noise,
                 "Depth noise of the cone renders (x the sensor's: 0, 1 or 2)")
      ->capture_default_str()
      ->check(CLI::IsMember({0.0, 1.0, 2.0}));
  bool no_own_back = false;
  app.add_flag("--no-own-back", no_own_back,
               "Ours without ConeOptions::own_back (A's hidden back is not A's)");
  bool sensor_noise_only = false;
  app.add_flag("--sensor-noise-only", sensor_noise_only,
               "SEM only at the cones' noise (--cone-noise; no other renders): for long cone runs");
  bool breakdown = false;
  app.add_flag("--breakdown", breakdown,
               "Ours per kind of pair and the worst pairs over all tables (single views)");
  bool sem_only = false;
  app.add_flag("--sem-only", sem_only,
               "Only SEM (no access sets, no cones, no speed): the SEM table at noise 0, 1, 2");
  bool details = false;
  app.add_flag("--sem-details", details,
               "Print every missed or wrong SEM relation with its true distance, the closest "
               "voxels' distance and tau");
  bool no_open_gaps = false;
  app.add_flag("--no-open-gaps", no_open_gaps,
               "SEM without SemOptions::open_gaps (a gap seen through is not a contact)");
  bool speed_only = false, speed_scaling = false;
  app.add_flag("--speed-scaling", speed_scaling,
               "Only how SEM and cones grow with objects (2-20) and points (one view thinned)");
  bool keep_unconfirmed = false;
  app.add_flag("--keep-unconfirmed", keep_unconfirmed,
               "Fused views without ObserveOptions::drop_unconfirmed (lone contradicted points "
               "kept)");
  app.add_flag("--speed-only", speed_only, "Only the speed of a 10-object table");
  int jobs = 1;
  app.add_option("--jobs", jobs, "Tables rendered and measured at once (each on one thread)")
      ->capture_default_str()
      ->check(CLI::Range(1, 64));
  int reps = 3;
  app.add_option("--reps", reps, "Repetitions of the speed measurement (the best counts)")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  std::string dump_path;
  app.add_option("--dump", dump_path,
                 "Write a 64-bit hash of every computed cone (world, pair, view, method) to "
                 "this file, to check that a faster implementation gives the same cones");
  app.footer(
      "Example:\n  build/bench/geometry_cones --random 20\n  build/bench/geometry_cones --random "
      "200 --no-segmented --jobs 2");
  if (auto code = bench::parse_command_line(app, argc, argv)) return *code;
  try {
    const fs::path tmp =
        fs::temp_directory_path() / ("aploop-geometry-bench-" + std::to_string(::getpid()));
    fs::create_directories(tmp);
    struct Cleanup {
      fs::path p;
      ~Cleanup() {
        std::error_code ec;
        fs::remove_all(p, ec);
      }
    } cleanup{tmp};

    std::vector<std::pair<std::string, sim::TabletopWorld>> worlds;
    for (const char* n : {"geo1", "geo2", "geo3"})
      worlds.emplace_back(n, sim::load_tabletop_world(n));
    for (int k = 0; k < random_tables; ++k)
      worlds.emplace_back("random" + std::to_string(seed + k),
                          sim::resolve_tabletop_world("random", seed + k));

    PerceiveOptions po;
    po.esec = false;
    po.cones.span_own_top = !no_span_own_top;
    po.cones.own_back = !no_own_back;
    po.sem.open_gaps = !no_open_gaps;
    po.observe.drop_unconfirmed = !keep_unconfirmed;
    if (speed_only || speed_scaling) worlds.clear();
    std::ofstream dump;
    if (!dump_path.empty()) {
      dump.open(dump_path);
      require(dump.good(), dump_path + ": cannot write");
    }
    // Tables on `jobs` workers (each renders on its own thread); results
    // are merged in table order, so the figures do not depend on --jobs.
    std::vector<TableResult> results(worlds.size());
    std::mutex progress;
    std::size_t done_tables = 0;
    Tally running;
    const Stopwatch all_clock;
    parallel_for(worlds.size(), jobs, [&](std::size_t k) {
      results[k] = run_table(worlds[k].first, worlds[k].second, po, skip_segmented,
                             sensor_noise_only, !dump_path.empty(), jobs > 1 ? 1 : 0, cone_noise,
                             sem_only, details, tmp / std::to_string(k));
      const std::lock_guard<std::mutex> lock(progress);
      ++done_tables;
      const Times& t = results[k].times;
      const auto ms_per = [](double s, int n) { return n ? 1e3 * s / n : 0.0; };
      // One line per table (stderr): progress, and where its CPU time goes.
      std::cerr << std::fixed << std::setprecision(1) << "[" << done_tables << "/" << worlds.size()
                << ", " << all_clock.elapsed_seconds() << " s] " << worlds[k].first << " ("
                << results[k].pairs << " pairs), CPU s: render+truth " << t.truth << ", perceive "
                << t.perceive << ", cones thesis " << t.thesis << " ("
                << ms_per(t.thesis, t.thesis_n) << " ms each), ours " << t.ours << " ("
                << ms_per(t.ours, t.ours_n) << " ms), fused " << t.fused << " ("
                << ms_per(t.fused, t.fused_n) << " ms), SEM renders+runs " << t.sem << "\n";
      for (const auto& e : results[k].errors) std::cerr << "  " << e << "\n";
      // A running figure now and then, so that a long run shows where it goes.
      running += results[k].ours;
      if (done_tables % 25 == 0)
        running.print("so far, ours, single view, " + std::to_string(done_tables) + " tables",
                      std::cerr);
    });
    std::map<std::string, Tally> thesis_pair, ours_pair;  // geo scenes, per ordered pair
    Tally thesis_all, ours_all, fused_all, thesis_geo, ours_geo, fused_geo;
    std::map<std::string, PR> sem_touch, sem_support, seen_touch, seen_support;
    std::map<std::string, int> unseen;
    std::map<std::string, Tally> ours_class, ours_every_pair, fused_every_pair;
    Times total;
    int failures = 0;
    for (std::size_t k = 0; k < worlds.size(); ++k) {
      const TableResult& r = results[k];
      const bool geo = worlds[k].first.rfind("geo", 0) == 0;
      thesis_all += r.thesis, ours_all += r.ours, fused_all += r.fused;
      if (geo) {
        thesis_geo += r.thesis, ours_geo += r.ours, fused_geo += r.fused;
        for (const auto& [key, t] : r.thesis_pair) thesis_pair[key] += t;
        for (const auto& [key, t] : r.ours_pair) ours_pair[key] += t;
      }
      for (const auto& [key, t] : r.ours_class) ours_class[key] += t;
      for (const auto& [key, t] : r.ours_pair) ours_every_pair[key] += t;
      for (const auto& [key, t] : r.fused_pair) fused_every_pair[key] += t;
      for (const auto& [key, pr] : r.sem_touch) sem_touch[key] += pr;
      for (const auto& [key, pr] : r.sem_support) sem_support[key] += pr;
      for (const auto& [key, pr] : r.seen_touch) seen_touch[key] += pr;
      for (const auto& [key, pr] : r.seen_support) seen_support[key] += pr;
      for (const auto& [key, k] : r.unseen) unseen[key] += k;
      failures += static_cast<int>(r.errors.size());
      total += r.times;
      if (dump.is_open()) dump << r.dump;
    }
    if (details) {
      std::cout << "SEM relations missed or wrong:\n";
      for (const auto& r : results) std::cout << r.sem_details;
    }

    if (!speed_only && !speed_scaling && !sem_only) {
      std::cout
          << "Access cones, per ordered pair of the thesis-style scenes (10 single views each):\n";
      for (const auto& [key, t] : thesis_pair) {
        t.print("thesis " + key);
        ours_pair[key].print("ours   " + key);
      }
      std::cout << "Overall (geo1-3):\n";
      thesis_geo.print("thesis, single view");
      ours_geo.print("ours, single view");
      fused_geo.print("ours, 10 views fused");
      std::cout << "Overall (geo1-3 and " << random_tables << " random tables):\n";
      thesis_all.print("thesis, single view");
      ours_all.print("ours, single view");
      fused_all.print("ours, 10 views fused");
      if (breakdown) {
        // Where the strict misses are: by kind of pair, most misses first,
        // and the 30 pairs with most misses.
        const auto by_misses = [](const std::map<std::string, Tally>& m) {
          std::vector<std::pair<std::string, Tally>> v(m.begin(), m.end());
          std::stable_sort(v.begin(), v.end(), [](const auto& a, const auto& b) {
            return a.second.n - a.second.strict > b.second.n - b.second.strict;
          });
          return v;
        };
        std::cout << "Ours, single view, per kind of pair (most strict misses first):\n";
        for (const auto& [key, t] : by_misses(ours_class)) t.print(key);
        std::cout << "Ours, single view, the 30 pairs with most strict misses:\n";
        const auto worst = by_misses(ours_every_pair);
        for (std::size_t k = 0; k < std::min<std::size_t>(30, worst.size()); ++k)
          worst[k].second.print(worst[k].first);
        // Every pair the fused views miss (strict or relaxed), beside the
        // same pair's single views: fusing should not lose what one view has.
        std::cout << "Ours, 10 views fused, every pair missed (fused, then its single views):\n";
        for (const auto& [key, t] : fused_every_pair) {
          if (t.strict == t.n && t.relaxed == t.n) continue;
          t.print("fused  " + key);
          ours_every_pair[key].print("single " + key);
        }
      }
    }
    if (!speed_only && !speed_scaling) {
      std::cout << "SEM (10 views fused), touching pairs | supports; all relations of the truth, "
                   "then those among objects some view shows:\n";
      for (const auto& [key, pr] : sem_touch)
        std::cout << "  " << std::left << std::setw(20) << key << std::right << pr.text() << " | "
                  << sem_support[key].text() << "   shown: " << seen_touch[key].text() << " | "
                  << seen_support[key].text() << " (" << unseen[key]
                  << " with an object no view shows)\n";
      std::cout << failures << " run(s) refused with an error (listed on stderr)\n";
      const auto ms_per = [](double s, int n) { return n ? 1e3 * s / n : 0.0; };
      std::cout << std::fixed << std::setprecision(1) << "Time over " << done_tables
                << " tables (CPU seconds, all threads of the tables' workers): render+truth "
                << total.truth << " s, perceive " << total.perceive << " s, cones: thesis "
                << ms_per(total.thesis, total.thesis_n) << " ms x " << total.thesis_n << ", ours "
                << ms_per(total.ours, total.ours_n) << " ms x " << total.ours_n << ", fused "
                << ms_per(total.fused, total.fused_n) << " ms x " << total.fused_n
                << "; SEM renders+runs " << total.sem << " s; all " << all_clock.elapsed_seconds()
                << " s\n";
    }

    if (sem_only) return 0;
    if (speed_scaling) {
      // --- how the time grows with objects (random tables of N objects)
      // and with points (one 10-object view thinned to every k-th point,
      // which keeps it organized) ---
      std::cout << "Speed scaling, one 640x480 view, CPU of this thread, best of " << reps << ":\n";
      const auto row = [&](const std::string& what, const PhaseCpu& c) {
        std::cout << std::fixed << std::setprecision(1) << "  " << std::left << std::setw(22)
                  << what << std::right << " points " << c.points << ", objects " << c.objects
                  << ", cones " << c.pairs << ": observe " << c.observe << " ms, SEM " << c.sem
                  << " ms, cones " << c.cones << " ms, SEM + cones " << c.sem + c.cones << " ms\n";
      };
      for (int n_objects : {2, 5, 10, 15, 20}) {
        sim::RandomTableOptions ro;
        ro.min_objects = ro.max_objects = n_objects;
        const fs::path d = render(sim::random_tabletop_world(seed, ro), 1.0, false, 7,
                                  tmp / ("scale" + std::to_string(n_objects)));
        SceneInput in = read_scene_input(d, {});
        in.views.resize(1);
        row(std::to_string(n_objects) + " objects", phase_cpu(in, po, reps));
      }
      sim::RandomTableOptions ten;
      ten.min_objects = ten.max_objects = 10;
      SceneInput in = read_scene_input(
          render(sim::random_tabletop_world(seed, ten), 1.0, false, 7, tmp / "scale-points"), {});
      in.views.resize(1);
      for (int every : {1, 2, 4, 8}) {
        SceneInput thin = in;
        Cloud& c = thin.views[0];
        Cloud t = c;
        t.points.clear(), t.rgb.clear(), t.labels.clear(), t.pixel.clear();
        for (std::size_t i = 0; i < c.size(); ++i) {
          const auto u = c.pixel[i] % static_cast<std::uint32_t>(c.width),
                     v = c.pixel[i] / static_cast<std::uint32_t>(c.width);
          if (u % every || v % every) continue;
          t.points.push_back(c.points[i]), t.rgb.push_back(c.rgb[i]);
          t.labels.push_back(c.labels[i]), t.pixel.push_back(c.pixel[i]);
        }
        c = std::move(t);
        const std::string what = "10 objects, 1/" + std::to_string(every * every) + " px";
        try {
          row(what, phase_cpu(thin, po, reps));
        } catch (const Error& e) {  // too thin for some object: say so, keep the rows above
          std::cout << "  " << what << ": refused (" << e.what() << ")\n";
        }
      }
      return 0;
    }
    // --- speed: a 10-object table, one view, one core ---
    sim::RandomTableOptions ten;
    ten.min_objects = ten.max_objects = 10;
    const auto big = sim::random_tabletop_world(seed, ten);
    const fs::path d10 = render(big, 1.0, false, 7, tmp / "ten");
    SceneInput in10 = read_scene_input(d10, {});
    in10.views.resize(1);
    PerceiveOptions t = po;
    t.esec = true;
    double best_sem = 1e9, best_cones = 1e9, best_obs = 1e9;
    std::size_t cones = 0;
    for (int rep = 0; rep < reps; ++rep) {
      const auto p = perceive(in10, nullptr, t);
      best_sem = std::min(best_sem, p.sem_ms), best_cones = std::min(best_cones, p.cones_ms);
      best_obs = std::min(best_obs, p.observe_ms);
      cones = p.cones;
    }
    std::cout << std::fixed << std::setprecision(1) << "Speed, 10-object table, one 640x480 view ("
              << in10.views[0].size() << " points), best of " << reps
              << " (wall, perceive end to end): observe " << best_obs << " ms, SEM " << best_sem
              << " ms, " << cones << " cones with ESEC vectors (ours) " << best_cones << " ms\n";
    // The cones alone, on the pairs perceive() computes (within esec_radius),
    // ours and the thesis's method (the peer), wall and this thread's CPU
    // time: on a loaded machine the CPU time is the steadier figure.
    const auto base = perceive(in10, nullptr, po);
    const auto& obs = base.observation;
    std::vector<std::pair<int, int>> pairs;
    for (int a = 0; a < static_cast<int>(obs.objects.size()); ++a)
      for (int b = kTable; b < static_cast<int>(obs.objects.size()); ++b)
        if (a != b && within_distance(obs, a, b, po.esec_radius)) pairs.emplace_back(a, b);
    const auto time_cones = [&](ConeMethod m) {
      double wall = 1e18, cpu = 1e18;
      for (int rep = 0; rep < reps; ++rep) {
        const Stopwatch w;
        const double c0 = thread_cpu_seconds();
        for (const auto& [a, b] : pairs)
          (void)access_cone(obs, a, b, m, po.cones, base.sem.supports);
        cpu = std::min(cpu, thread_cpu_seconds() - c0), wall = std::min(wall, w.elapsed_seconds());
      }
      return std::pair(1e3 * wall, 1e3 * cpu);
    };
    const auto [ours_wall, ours_cpu] = time_cones(ConeMethod::kFreeSpace);
    const auto [thesis_wall, thesis_cpu] = time_cones(ConeMethod::kThesis);
    std::cout << std::fixed << std::setprecision(1) << "Cones alone, the same " << pairs.size()
              << " pairs, best of " << reps << ": ours " << ours_wall << " ms wall, " << ours_cpu
              << " ms CPU (" << std::setprecision(2)
              << ours_cpu / std::max<std::size_t>(1, pairs.size()) << " ms per cone); thesis "
              << std::setprecision(1) << thesis_wall << " ms wall, " << thesis_cpu
              << " ms CPU; CPU ratio ours / thesis " << std::setprecision(2)
              << ours_cpu / thesis_cpu << "\n";
  } catch (const Error& e) {
    std::cerr << "geometry_cones: error: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
