# Camera model and renderer speed (Google Benchmark): build/bench/camera_sim_bench
if(TARGET aploop::sim AND TARGET aploop::camera)
  add_executable(camera_sim_bench ${CMAKE_CURRENT_LIST_DIR}/camera_sim_bench.cpp)
  target_link_libraries(camera_sim_bench PRIVATE aploop::camera aploop::sim benchmark::benchmark
                                                 aploop_warnings)
endif()
