// Plans the thesis's scenario 2 ("put the cutting board on the plate") with an
// installed aploop, through the public sec API only; prints the best plan.
// Exit 0 with a plan, 1 without one, 2 on bad input.
#include <filesystem>
#include <iostream>

#include "aploop/core/error.hpp"
#include "aploop/sec/ontology.hpp"
#include "aploop/sec/plan_format.hpp"
#include "aploop/sec/planner.hpp"
#include "aploop/sec/scene_json.hpp"
#include "aploop/sec/task.hpp"

int main() try {
  namespace sec = aploop::sec;
  const std::filesystem::path data = CONSUMER_DATA_DIR;
  const sec::Ontology ontology = sec::Ontology::load(data / "sec");
  const std::string scene_file = (data / "scenarios" / "scenario2.json").string();
  const sec::Scene scene = sec::load_scene(scene_file);
  const sec::Planner planner(ontology);
  const std::vector<sec::Target> targets = {{"put on top", "cutting board", "", "plate"}};
  const auto result = sec::plan_task(planner, scene, targets, nullptr, {}, scene_file);
  std::cout << sec::result_text(result, "scenario 2: put on top cutting board -> plate", 1);
  return result.plans.empty() ? 1 : 0;
} catch (const aploop::Error& e) {
  std::cerr << "plan_scenario2: " << e.what() << "\n";
  return 2;
}
