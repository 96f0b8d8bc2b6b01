aploop_module(sec
  SOURCES relation.cpp scene.cpp scene_json.cpp dot.cpp effect.cpp ontology.cpp binding.cpp
          structure.cpp simulate.cpp affordance.cpp planner.cpp rules.cpp task.cpp replan.cpp
          random_scene.cpp plan_format.cpp chain.cpp pddl.cpp json_input.cpp
  TESTS scene_test.cpp ontology_test.cpp affordance_test.cpp planner_test.cpp task_test.cpp
        property_test.cpp chain_test.cpp pddl_test.cpp
  DEPS aploop::core Eigen3::Eigen
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
