# EKF cost per IMU sample and per VO update (Google Benchmark): build/bench/ekf_bench
if(TARGET aploop::vo AND TARGET aploop::sim)
  add_executable(ekf_bench ${CMAKE_CURRENT_LIST_DIR}/ekf_bench.cpp)
  target_link_libraries(ekf_bench PRIVATE aploop::vo aploop::sim benchmark::benchmark
                                          aploop_warnings)
endif()
