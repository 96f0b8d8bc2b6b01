# libFuzzer targets (configure with the 'fuzz' preset, clang). Run e.g.
#   build-fuzz/bin/csv_fuzz -max_total_time=60
file(GLOB APLOOP_FUZZERS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_fuzz.cpp)
foreach(src IN LISTS APLOOP_FUZZERS)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  foreach(module IN LISTS APLOOP_ENABLED_MODULES)
    target_link_libraries(${name} PRIVATE aploop::${module})
  endforeach()
endforeach()
