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

#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <numbers>
#include <set>

#include "aploop/core/error.hpp"
#include "aploop/core/stopwatch.hpp"
#include "aploop/geometry/access_cone.hpp"
#include "aploop/geometry/perception.hpp"
#include "aploop/sim/tabletop_catalog.hpp"
#include "aploop/sim/tabletop_dataset.hpp"
#include "aploop/sim/tabletop_truth_io.hpp"
#include "bench_cli.hpp"

namespace fs = std::filesystem;
using namespace aploop;
using namespace aploop::geometry;

namespace {

struct Tally {
  int n = 0, strict = 0, relaxed = 0;
  double iou = 0, centre_deg = 0;
  int centres = 0;
  void add(const DirectionSet& c, const DirectionSet& t) {
    ++n;
    const auto cc = c.centre();
    strict += !c.empty() && c.is_subset_of(t);
    relaxed += cc && t.contains(*cc);
    iou += geometry_iou(c, t);
    if (cc && t.centre())
      centre_deg += angular_distance(*cc, *t.centre()) * 180 / std::numbers::pi, ++centres;
  }
  static double geometry_iou(const DirectionSet& a, const DirectionSet& b) {
    return aploop::iou(a, b);
  }
  void print(const std::string& what) const {
    std::cout << std::fixed << std::setprecision(1) << "  " << std::left << std::setw(44) << what
              << std::right << std::setw(5) << n << "  strict " << std::setw(5)
              << (n ? 100.0 * strict / n : 0) << " %  relaxed " << std::setw(5)
              << (n ? 100.0 * relaxed / n : 0) << " %  IoU " << std::setprecision(2)
              << (n ? iou / n : 0) << "  centre err " << std::setprecision(1)
              << (centres ? centre_deg / centres : 0) << " deg\n";
  }
};

struct PR {
  int tp = 0, fp = 0, fn = 0;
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
                const fs::path& dir) {
  sim::TabletopDatasetOptions o;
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
  bool speed_only = false;
  app.add_flag("--speed-only", speed_only, "Only the speed of a 10-object table");
  int reps = 3;
  app.add_option("--reps", reps, "Repetitions of the speed measurement (the best counts)")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  std::string dump_path;
  app.add_option("--dump", dump_path,
                 "Write a 64-bit hash of every computed cone (world, pair, view, method) to "
                 "this file, to check that a faster implementation gives the same cones");
  app.footer("Example:\n  build/bench/geometry_cones --random 20");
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

    std::map<std::string, Tally> thesis_pair, ours_pair;  // geo scenes, per ordered pair
    Tally thesis_all, ours_all, fused_all, thesis_geo, ours_geo, fused_geo;
    std::map<std::string, PR> sem_touch, sem_support;
    PerceiveOptions po;
    po.esec = false;
    int failures = 0;
    if (speed_only) worlds.clear();
    std::ofstream dump;
    if (!dump_path.empty()) {
      dump.open(dump_path);
      require(dump.good(), dump_path + ": cannot write");
    }
    const auto hash = [](const DirectionSet& d) {
      std::uint64_t h = 1469598103934665603ull;  // FNV-1a 64 of the text form
      for (const char c : d.to_text()) h = (h ^ static_cast<unsigned char>(c)) * 1099511628211ull;
      return h;
    };
    // Where a table's time goes (seconds, summed over the tables).
    struct Times {
      double truth = 0, perceive = 0, thesis = 0, ours = 0, fused = 0, sem = 0;
      int thesis_n = 0, ours_n = 0, fused_n = 0;
    } total;
    std::size_t done_tables = 0;
    const Stopwatch all_clock;
    for (const auto& [wname, world] : worlds) {
      Times times;
      Stopwatch clock;
      const bool geo = wname.rfind("geo", 0) == 0;
      // --- cones at the sensor's noise ---
      const fs::path dir = render(world, 1.0, true, 7, tmp / "n1");
      const sim::TruthFile truth = sim::read_tabletop_truth(dir / "truth.json");
      times.truth = clock.elapsed_seconds();
      po.cones.travel = truth.options.sweep_distance;
      CloudReadOptions ro;
      const SceneInput in = read_scene_input(dir, ro);
      try {
        clock.restart();
        const auto fused = perceive(in, nullptr, po);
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
        for (const auto& acc : truth.access) {
          const std::string key = wname + ": " + acc.from + " -> " + acc.to;
          const auto cone = [&](const Perception& p, ConeMethod m, const std::string& view,
                                double& seconds, int& count) -> std::optional<DirectionSet> {
            const auto& obs = p.observation;
            const auto a = obs.find(acc.from);
            const int b = acc.to == obs.table_name ? kTable
                          : obs.find(acc.to)       ? static_cast<int>(*obs.find(acc.to))
                                                   : -2;
            if (!a || b == -2) return std::nullopt;  // not seen in this view
            const Stopwatch cone_clock;
            DirectionSet free =
                access_cone(obs, static_cast<int>(*a), b, m, po.cones, p.sem.supports).free;
            seconds += cone_clock.elapsed_seconds(), ++count;
            if (dump.is_open())
              dump << key << " | " << view << " | "
                   << (m == ConeMethod::kThesis ? "thesis" : "ours") << " " << std::hex
                   << hash(free) << std::dec << "\n";
            return free;
          };
          if (auto c = cone(fused, ConeMethod::kFreeSpace, "fused", times.fused, times.fused_n)) {
            fused_all.add(*c, acc.free);
            if (geo) fused_geo.add(*c, acc.free);
          }
          for (std::size_t v = 0; v < single.size(); ++v) {
            const auto& s = single[v];
            if (!s) continue;
            const std::string view = "view " + std::to_string(v);
            if (auto c = cone(*s, ConeMethod::kThesis, view, times.thesis, times.thesis_n)) {
              thesis_all.add(*c, acc.free);
              if (geo) thesis_geo.add(*c, acc.free), thesis_pair[key].add(*c, acc.free);
            }
            if (auto c = cone(*s, ConeMethod::kFreeSpace, view, times.ours, times.ours_n)) {
              ours_all.add(*c, acc.free);
              if (geo) ours_geo.add(*c, acc.free), ours_pair[key].add(*c, acc.free);
            }
          }
        }
      } catch (const Error& e) {
        ++failures;
        std::cerr << "  " << wname << ": " << e.what() << "\n";
      }
      // --- SEM at noise 0, 1, 2 ---
      clock.restart();
      std::set<std::pair<std::string, std::string>> t_touch, t_sup;
      for (const auto& [a, b] : truth.touching) t_touch.insert(sorted(a, b));
      for (const auto& s : truth.supports) t_sup.insert(s);
      for (double noise : {0.0, 1.0, 2.0}) {
        const fs::path d = noise == 1.0 ? dir : render(world, noise, false, 7, tmp / "nx");
        const SceneInput sin = noise == 1.0 ? in : read_scene_input(d, ro);
        for (const std::string mode : {"labels", "lccp", "euclidean"}) {
          if (skip_segmented && mode != "labels") continue;
          const std::string key = mode + " noise " + std::to_string(static_cast<int>(noise));
          try {
            PerceiveOptions so = po;
            so.sem.noise_scale = noise;
            so.observe.use_labels = mode == "labels";
            so.observe.segment = mode == "lccp" ? SegmentMethod::kLccp : SegmentMethod::kEuclidean;
            Observation obs = observe(sin.views, &*sin.labels, so.observe, sin.source);
            if (mode != "labels") name_segments(obs, sin);
            const SemResult sem = extract_sem(obs, so.sem);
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
            sem_touch[key].add(g_touch, t_touch);
            sem_support[key].add(g_sup, t_sup);
          } catch (const Error& e) {
            ++failures;
            std::cerr << "  " << wname << " " << key << ": " << e.what() << "\n";
            sem_touch[key].fn += static_cast<int>(t_touch.size());
            sem_support[key].fn += static_cast<int>(t_sup.size());
          }
        }
      }
      times.sem = clock.elapsed_seconds();
      total.truth += times.truth, total.perceive += times.perceive, total.sem += times.sem;
      total.thesis += times.thesis, total.ours += times.ours, total.fused += times.fused;
      total.thesis_n += times.thesis_n, total.ours_n += times.ours_n,
          total.fused_n += times.fused_n;
      ++done_tables;
      // One line per table (stderr): progress, and where the time goes.
      const auto ms_per = [](double s, int n) { return n ? 1e3 * s / n : 0.0; };
      std::cerr << std::fixed << std::setprecision(1) << "[" << done_tables << "/" << worlds.size()
                << " " << all_clock.elapsed_seconds() << " s] " << wname << " ("
                << truth.access.size() << " pairs): render+truth " << times.truth << " s, perceive "
                << times.perceive << " s, cones thesis " << times.thesis << " s ("
                << ms_per(times.thesis, times.thesis_n) << " ms each), ours " << times.ours
                << " s (" << ms_per(times.ours, times.ours_n) << " ms), fused " << times.fused
                << " s (" << ms_per(times.fused, times.fused_n) << " ms), SEM renders+runs "
                << times.sem << " s\n";
    }

    if (!speed_only) {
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
      std::cout << "SEM (10 views fused), touching pairs | supports:\n";
      for (const auto& [key, pr] : sem_touch)
        std::cout << "  " << std::left << std::setw(20) << key << std::right << pr.text() << " | "
                  << sem_support[key].text() << "\n";
      std::cout << failures << " run(s) refused with an error (listed on stderr)\n";
      const auto ms_per = [](double s, int n) { return n ? 1e3 * s / n : 0.0; };
      std::cout << std::fixed << std::setprecision(1) << "Time over " << done_tables
                << " tables (wall, this machine's load): render+truth " << total.truth
                << " s, perceive " << total.perceive << " s, cones: thesis "
                << ms_per(total.thesis, total.thesis_n) << " ms x " << total.thesis_n << ", ours "
                << ms_per(total.ours, total.ours_n) << " ms x " << total.ours_n << ", fused "
                << ms_per(total.fused, total.fused_n) << " ms x " << total.fused_n
                << "; SEM renders+runs " << total.sem << " s; all " << all_clock.elapsed_seconds()
                << " s\n";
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
              << in10.views[0].size() << " points), one core, best of " << reps << ": observe "
              << best_obs << " ms, SEM " << best_sem << " ms, " << cones << " cones (ours) "
              << best_cones << " ms\n";
  } catch (const Error& e) {
    std::cerr << "geometry_cones: error: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
