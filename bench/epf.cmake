# EPF reproduction and speed programs (issue 2). The protocol library holds
# the data, noise models, metrics and 1-D peers every EPF program shares, so
# all tables are measured on the same data.
add_library(aploop_epf_protocol STATIC ${CMAKE_CURRENT_LIST_DIR}/epf_protocol.cpp)
target_include_directories(aploop_epf_protocol PUBLIC ${CMAKE_CURRENT_LIST_DIR})
target_link_libraries(aploop_epf_protocol PUBLIC aploop::core OpenCV::core
                                          PRIVATE OpenCV::imgproc OpenCV::imgcodecs aploop_warnings)
# The NLM peer needs OpenCV's photo module (optional, libopencv-contrib-dev's
# neighbour in Debian); without it the NLM rows are left out and said so.
if(TARGET OpenCV::photo)
  target_link_libraries(aploop_epf_protocol PRIVATE OpenCV::photo)
  target_compile_definitions(aploop_epf_protocol PUBLIC APLOOP_HAVE_OPENCV_PHOTO=1)
else()
  target_compile_definitions(aploop_epf_protocol PUBLIC APLOOP_HAVE_OPENCV_PHOTO=0)
endif()

# The programs need the EPF library; while src/epf/ has not landed only the
# protocol library is built (said at configure time, not silently).
if(NOT TARGET aploop::epf)
  message(STATUS "bench/epf.cmake: aploop::epf not available, EPF bench programs skipped")
  return()
endif()

# <program> and the optional OpenCV components it needs beyond the protocol's.
set(APLOOP_EPF_BENCH_epf_probe "")
set(APLOOP_EPF_BENCH_epf_table_1d "")
set(APLOOP_EPF_BENCH_epf_framerate "")
set(APLOOP_EPF_BENCH_epf_table_2d ximgproc photo)
set(APLOOP_EPF_BENCH_epf_speed ximgproc)
foreach(prog epf_probe epf_table_2d epf_table_1d epf_speed epf_framerate)
  if(NOT EXISTS ${CMAKE_CURRENT_LIST_DIR}/${prog}.cpp)
    continue()
  endif()
  set(missing "")
  foreach(component IN LISTS APLOOP_EPF_BENCH_${prog})
    if(NOT TARGET OpenCV::${component})
      list(APPEND missing opencv_${component})
    endif()
  endforeach()
  if(missing)
    message(STATUS "bench/epf.cmake: ${prog} skipped (needs ${missing}: libopencv-contrib-dev)")
    continue()
  endif()
  add_executable(${prog} ${CMAKE_CURRENT_LIST_DIR}/${prog}.cpp)
  target_link_libraries(${prog} PRIVATE aploop_epf_protocol aploop::epf aploop::core OpenCV::core
                                        OpenCV::imgproc CLI11::CLI11 aploop_warnings)
  foreach(component IN LISTS APLOOP_EPF_BENCH_${prog})
    target_link_libraries(${prog} PRIVATE OpenCV::${component})
  endforeach()
endforeach()
