# Fleet map merging benchmark (issue 13): three robots on overlapping paths
# in the office and indoor worlds; frame errors, merged-map error, time to
# merge, seeded runs with similar-looking rooms. build/bench/fleet_merge --help
if(NOT TARGET aploop::fleet)
  message(STATUS "bench/fleet_merge.cmake: aploop::fleet not available, fleet_merge skipped")
  return()
endif()
add_executable(fleet_merge ${CMAKE_CURRENT_LIST_DIR}/fleet_merge.cpp)
target_link_libraries(fleet_merge PRIVATE aploop::fleet aploop::vo aploop::sim aploop::camera
                                          aploop::core OpenCV::core OpenCV::imgproc CLI11::CLI11
                                          aploop_warnings)
# The robots of bench/fleet_scaling.sh fed to one Merger without the
# middleware: CPU per keyframe and a single-core node model of the merge time.
add_executable(fleet_merge_scaling ${CMAKE_CURRENT_LIST_DIR}/fleet_merge_scaling.cpp)
target_link_libraries(fleet_merge_scaling PRIVATE aploop::fleet aploop::core CLI11::CLI11
                                                  aploop_warnings)
