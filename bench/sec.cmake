# SEC planner speed: the four thesis scenarios and random tabletop scenes.
add_executable(sec_planner_bench ${CMAKE_CURRENT_LIST_DIR}/sec_planner.cpp)
target_link_libraries(sec_planner_bench PRIVATE aploop::sec aploop::core CLI11::CLI11 aploop_warnings)
