# Benchmark and reproduction programs: run on demand, never as timed tests.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
file(GLOB APLOOP_BENCH_CMAKE CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(f IN LISTS APLOOP_BENCH_CMAKE)
  include(${f})
endforeach()
