# libFuzzer targets (configure with the 'fuzz' preset, clang). Run e.g.
#   build-fuzz/bin/csv_fuzz -max_total_time=60
# A target <prefix>_..._fuzz.cpp links only the module its prefix names, so
# `make fuzz` does not build the whole tree with sanitizers.
set(APLOOP_FUZZ_MODULE_csv core)
set(APLOOP_FUZZ_MODULE_calib camera)
set(APLOOP_FUZZ_MODULE_tum eval)
set(APLOOP_FUZZ_MODULE_sec sec)
add_custom_target(fuzzers)
file(GLOB APLOOP_FUZZERS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_fuzz.cpp)
foreach(src IN LISTS APLOOP_FUZZERS)
  get_filename_component(name ${src} NAME_WE)
  string(REGEX MATCH "^[a-z]+" prefix ${name})
  set(module ${APLOOP_FUZZ_MODULE_${prefix}})
  if(NOT module OR NOT TARGET aploop::${module})
    message(STATUS "fuzz: skipping ${name} (no module for prefix '${prefix}')")
    continue()
  endif()
  add_executable(${name} ${src})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${name} PRIVATE aploop::${module})
  add_dependencies(fuzzers ${name})
endforeach()
