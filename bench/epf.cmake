# EPF reproduction and speed programs (issue 2). The protocol library holds
# the data, noise models, metrics and 1-D peers every EPF program shares, so
# all tables are measured on the same data.
add_library(aploop_epf_protocol STATIC ${CMAKE_CURRENT_LIST_DIR}/epf_protocol.cpp)
target_include_directories(aploop_epf_protocol PUBLIC ${CMAKE_CURRENT_LIST_DIR}
                                                      ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(aploop_epf_protocol PUBLIC aploop::core aploop::opencv
                                          PRIVATE aploop_warnings)

# The programs need the EPF library; while src/epf/ has not landed only the
# protocol library is built (said at configure time, not silently).
if(NOT TARGET aploop::epf)
  message(STATUS "bench/epf.cmake: aploop::epf not available, EPF bench programs skipped")
  return()
endif()

foreach(prog epf_probe epf_table_2d epf_table_1d epf_speed epf_framerate)
  if(EXISTS ${CMAKE_CURRENT_LIST_DIR}/${prog}.cpp)
    add_executable(${prog} ${CMAKE_CURRENT_LIST_DIR}/${prog}.cpp)
    target_link_libraries(${prog} PRIVATE aploop_epf_protocol aploop::epf aploop::core
                                          aploop::opencv Threads::Threads aploop_warnings)
  endif()
endforeach()
