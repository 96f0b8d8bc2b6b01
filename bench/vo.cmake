# EVO benchmark programs (issue 4): per-stage timing on one core, and the
# accuracy tables over the rendered sequences.
if(NOT TARGET aploop::vo)
  message(STATUS "bench/vo.cmake: aploop::vo not available, EVO bench programs skipped")
  return()
endif()
foreach(prog vo_timing vo_accuracy vo_vi_init)
  if(EXISTS ${CMAKE_CURRENT_LIST_DIR}/${prog}.cpp)
    add_executable(${prog} ${CMAKE_CURRENT_LIST_DIR}/${prog}.cpp)
    target_link_libraries(${prog} PRIVATE aploop::vo aploop::camera aploop::eval aploop::core
                                          OpenCV::core OpenCV::imgcodecs
                                          nlohmann_json::nlohmann_json aploop_warnings)
  endif()
endforeach()
