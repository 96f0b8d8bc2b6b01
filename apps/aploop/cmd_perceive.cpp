// aploop perceive: point clouds -> aploop.scene/1 (SEM, supports, ESEC
// vectors) for `aploop plan`; aploop cones: one access cone, printed and
// drawn (docs/geometry.md).
#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include "aploop/core/error.hpp"
#include "aploop/core/image_io.hpp"
#include "aploop/core/output.hpp"
#include "aploop/core/text.hpp"
#include "aploop/core/validate.hpp"
#include "aploop/geometry/perception.hpp"
#include "aploop/geometry/pictures.hpp"
#include "aploop/sec/scene_json.hpp"
#include "aploop/sim/tabletop_truth_io.hpp"
#include "command.hpp"

namespace aploop::cli::cmd_perceive {
namespace {

using geometry::ConeMethod;

struct PerceptionArgs {
  std::string input, labels = "label", segment, prior, out, png, method = "ours";
  double voxel = 0.005, noise_scale = 1.0;
};

geometry::PerceiveOptions options_of(const PerceptionArgs& a) {
  geometry::PerceiveOptions o;
  o.observe.use_labels = a.segment.empty();
  if (!a.segment.empty()) {
    require(a.segment == "lccp" || a.segment == "euclidean",
            "--segment '" + printable(a.segment) + "': must be lccp or euclidean");
    o.observe.segment =
        a.segment == "lccp" ? geometry::SegmentMethod::kLccp : geometry::SegmentMethod::kEuclidean;
  }
  require(a.method == "ours" || a.method == "thesis",
          "--method '" + printable(a.method) + "': must be ours or thesis");
  o.method = a.method == "ours" ? ConeMethod::kFreeSpace : ConeMethod::kThesis;
  o.observe.voxel_size = static_cast<float>(a.voxel);
  o.sem.noise_scale = a.noise_scale;
  require(std::isfinite(a.voxel) && a.voxel > 0 && a.voxel <= 0.1,
          "--voxel: must be in (0, 0.1] m");
  require_valid(o.validate());
  return o;
}

geometry::SceneInput input_of(const PerceptionArgs& a) {
  geometry::CloudReadOptions ro;
  ro.label_field = a.segment.empty() ? a.labels : "";
  ro.labels_optional = !a.segment.empty();
  return geometry::read_scene_input(a.input, ro);
}

void check_png(const std::string& png, const OutputRules& rules) {
  if (png.empty()) return;
  require(is_image_path(png), "--png " + png + ": not an image file name (.png, .jpg, ...)");
  check_output_file(png, rules);
}

void run_perceive(const PerceptionArgs& a) {
  const auto o = options_of(a);
  OutputRules rules;
  rules.inputs = {a.input};
  if (!a.prior.empty()) rules.inputs.emplace_back(a.prior);
  if (!a.out.empty()) check_output_file(a.out, rules);
  check_png(a.png, rules);
  std::optional<sec::Scene> prior;
  if (!a.prior.empty()) prior = sec::load_scene(a.prior);
  const auto in = input_of(a);
  const auto p = geometry::perceive(in, prior ? &*prior : nullptr, o);
  const auto& s = p.sem.scene;
  std::cout << a.input << ": " << in.views.size() << " view(s), " << p.observation.objects.size()
            << " object(s) from " << (a.segment.empty() ? "labels" : a.segment) << "\nSEM:\n";
  for (std::size_t i = 0; i < s.size(); ++i) {
    std::cout << "  " << sec::sem_row(s, i) << "   " << s.object(i).id << ": " << s.name(i);
    if (!s.present(i)) std::cout << " (absent)";
    if (s.support(i) != sec::kNone) std::cout << " (on " << s.name(s.support(i)) << ")";
    std::cout << "\n";
  }
  for (const auto& n : p.sem.notes) std::cout << "note: " << n << "\n";
  std::cout << std::fixed << std::setprecision(1) << "time: observe " << p.observe_ms << " ms, SEM "
            << p.sem_ms << " ms, " << p.cones << " cone(s) " << p.cones_ms << " ms\n";
  StagedFiles files(rules);
  if (!a.out.empty()) {
    write_text_atomically(files.stage(a.out), sec::scene_to_json(s));
  }
  if (!a.png.empty()) write_image(files.stage(a.png), geometry::draw_scene(p.observation, p.sem));
  files.commit();
  if (!a.out.empty()) std::cerr << "aploop: wrote " << a.out << "\n";
  if (!a.png.empty()) std::cerr << "aploop: wrote " << a.png << "\n";
}

struct ConesArgs : PerceptionArgs {
  std::string from, to, truth;
};

std::string vec(const Eigen::Vector3d& v) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(3) << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return s.str();
}

void run_cones(const ConesArgs& a) {
  auto o = options_of(a);
  o.esec = false;
  require(a.from != a.to, "--from and --to name the same object '" + printable(a.from) + "'");
  OutputRules rules;
  rules.inputs = {a.input};
  if (!a.truth.empty()) rules.inputs.emplace_back(a.truth);
  check_png(a.png, rules);
  std::optional<sim::TruthFile> truth;
  if (!a.truth.empty()) {
    truth = sim::read_tabletop_truth(a.truth);
    o.cones.travel = truth->options.sweep_distance;
  }
  const auto in = input_of(a);
  const auto p = geometry::perceive(in, nullptr, o);
  const auto& obs = p.observation;
  const auto index = [&](const std::string& name, const char* option) {
    if (name == obs.table_name) return geometry::kTable;
    const auto k = obs.find(name);
    require(k.has_value(), [&] {
      std::string known = obs.table_name;
      for (const auto& ob : obs.objects) known += ", " + ob.name;
      return std::string(option) + " '" + printable(name) + "': no such object in " + a.input +
             " (" + known + ")";
    });
    return static_cast<int>(*k);
  };
  const int from = index(a.from, "--from"), to = index(a.to, "--to");
  require(from != geometry::kTable, "--from: the table does not move; name an object");
  const auto c = geometry::access_cone(obs, from, to, o.method, o.cones, p.sem.supports);
  const DirectionSet forbidden = ~c.free;
  std::cout << a.from << " -> " << a.to << " (" << a.method << ", travel " << o.cones.travel
            << " m, " << c.free.size() << " directions)\n";
  std::cout << std::fixed << std::setprecision(1) << "forbidden: " << 100 * forbidden.fraction()
            << " % of the sphere; blocking directions:";
  for (const auto& b : c.blocking) std::cout << " " << vec(b);
  std::cout << "\nfree:      " << 100 * c.free.fraction() << " %";
  if (auto centre = c.free.centre()) std::cout << ", centre " << vec(*centre);
  std::cout << "\n";
  const sim::TruthFile::Access* t = nullptr;
  if (truth) {
    t = truth->find_access(a.from, a.to);
    require(t != nullptr, a.truth + ": no access set " + a.from + " -> " + a.to);
    require(t->free.size() == c.free.size(),
            a.truth + ": access set of " + std::to_string(t->free.size()) + " directions, not " +
                std::to_string(c.free.size()));
    const auto centre = c.free.centre();
    const bool strict = !c.free.empty() && c.free.is_subset_of(t->free);
    const bool relaxed = centre && t->free.contains(*centre);
    std::cout << "truth:     " << 100 * t->free.fraction() << " % free; strict "
              << (strict ? "yes" : "no") << ", relaxed " << (relaxed ? "yes" : "no")
              << std::setprecision(3) << ", IoU " << iou(c.free, t->free);
    const DirectionSet wrong = c.free - t->free;
    if (!wrong.empty())
      std::cout << ", " << wrong.count() << " free direction(s) truly blocked, around "
                << vec(*wrong.centre());
    if (centre && t->free.centre())
      std::cout << std::setprecision(1) << ", centre error "
                << angular_distance(*centre, *t->free.centre()) * 180 / 3.14159265358979 << " deg";
    std::cout << "\n";
  }
  if (!a.png.empty()) {
    const Eigen::Vector3d up = obs.table.normal;
    Eigen::Vector3d front =
        (obs.objects[from].voxels.front().cast<double>() - obs.viewpoint.cast<double>());
    front -= front.dot(up) * up;
    front = front.norm() > 1e-9 ? front.normalized() : up.unitOrthogonal();
    write_image(a.png,
                geometry::draw_sphere_map(c.free, t ? &t->free : nullptr, c.blocking, up, front),
                {}, rules);
    std::cerr << "aploop: wrote " << a.png << "\n";
  }
}

void common_options(CLI::App* cmd, PerceptionArgs& a) {
  cmd->add_option("input", a.input, "Cloud (.pcd, .ply) or output folder of 'aploop sim tabletop'")
      ->required();
  auto* labels = cmd->add_option("--labels", a.labels, "Label field naming the objects")
                     ->capture_default_str();
  cmd->add_option("--segment", a.segment, "Segment an unlabelled cloud: lccp or euclidean")
      ->excludes(labels);
  cmd->add_option("--voxel", a.voxel, "Voxel size [m]")->capture_default_str();
  cmd->add_option("--noise-scale", a.noise_scale,
                  "Sensor noise in units of the Nguyen et al. 2012 model (0 = noiseless)")
      ->capture_default_str();
  cmd->add_option("--method", a.method, "Access cones: ours or thesis")->capture_default_str();
}

void setup(CLI::App& app, Context&) {
  auto pa = std::make_shared<PerceptionArgs>();
  auto* p = app.add_subcommand("perceive", "Point clouds to a scene (SEM, supports, ESEC vectors)");
  common_options(p, *pa);
  p->add_option("--prior", pa->prior, "Earlier scene: objects not seen now are kept absent");
  p->add_option("--out", pa->out, "Write the scene (aploop.scene/1) to this file");
  p->add_option("--png", pa->png, "Draw the labelled cloud with touching edges");
  p->footer(
      "Examples:\n"
      "  aploop sim tabletop --world scenario2 --out s2 && aploop perceive s2 --out s2.json "
      "--png s2.png && aploop plan s2.json ...\n"
      "  aploop perceive cloud.pcd --segment lccp --out scene.json");
  p->callback([pa]() { run_perceive(*pa); });

  auto ca = std::make_shared<ConesArgs>();
  auto* c = app.add_subcommand("cones", "The access cone of one object with respect to another");
  common_options(c, *ca);
  c->add_option("--from", ca->from, "Object that moves")->required();
  c->add_option("--to", ca->to, "Object (or the table) it must not touch")->required();
  c->add_option("--truth", ca->truth, "Ground truth (truth.json of aploop sim tabletop)");
  c->add_option("--png", ca->png, "Draw a sphere map of forbidden and free directions");
  c->footer(
      "Example:\n"
      "  aploop cones geo1 --from apple --to cup --method thesis --truth geo1/truth.json --png "
      "cones.png");
  c->callback([ca]() { run_cones(*ca); });
}

}  // namespace

APLOOP_COMMAND("perceive", setup);

}  // namespace aploop::cli::cmd_perceive
