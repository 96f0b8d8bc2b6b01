// aploop scene: check a scene file, print its SEM and structure, export DOT.
#include <iostream>
#include <memory>

#include "aploop/core/output.hpp"
#include "aploop/sec/dot.hpp"
#include "aploop/sec/scene_json.hpp"
#include "aploop/sec/structure.hpp"
#include "command.hpp"

namespace aploop::cli::cmd_scene {
namespace {

struct SceneArgs {
  std::string scene, dot;
};

void run(const SceneArgs& a) {
  const auto s = sec::load_scene(a.scene);
  std::cout << a.scene << ": " << s.size() << " object(s), valid\nSEM:\n";
  for (std::size_t i = 0; i < s.size(); ++i) {
    std::cout << "  " << sec::sem_row(s, i) << "   " << s.object(i).id << ": " << s.name(i);
    if (s.support(i) != sec::kNone) std::cout << " (on " << s.name(s.support(i)) << ")";
    if (s.content(i) != sec::kNone) std::cout << " (contains " << s.name(s.content(i)) << ")";
    std::cout << "\n";
  }
  std::cout << "structure:\n";
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (!s.present(i) || s.is_global_support(i)) continue;
    std::cout << "  " << s.name(i) << ":";
    for (const auto& g : sec::decompose(s, i)) {
      std::cout << " [" << g.shape << ": " << s.name(i) << "+" << s.name(g.support)
                << (g.other == sec::kNone ? "" : "+" + s.name(g.other)) << "]";
    }
    std::cout << "\n";
  }
  if (!a.dot.empty()) {
    write_text_atomically(a.dot, sec::scene_to_dot(s, a.scene));
    std::cerr << "aploop: wrote " << a.dot << "\n";
  }
}

void setup(CLI::App& app, Context&) {
  auto args = std::make_shared<SceneArgs>();
  auto* cmd = app.add_subcommand("scene", "Check a scene file, print its SEM and structure");
  cmd->add_option("scene", args->scene, "Scene file (aploop.scene/1 JSON)")->required();
  cmd->add_option("--dot", args->dot, "Write the scene graph as Graphviz DOT to this file");
  cmd->footer(
      "Example:\n"
      "  aploop scene data/scenarios/scenario3.json --dot scene3.dot && dot -Tpng scene3.dot -o "
      "s3.png");
  cmd->callback([args]() { run(*args); });
}

}  // namespace

APLOOP_COMMAND("scene", setup);

}  // namespace aploop::cli::cmd_scene
