# Each subcommand is a cmd_*.cpp that registers itself (command.hpp); the glob
# lets modules add commands without editing this file.
file(GLOB APLOOP_CLI_COMMANDS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
add_executable(aploop main.cpp command.cpp ${APLOOP_CLI_COMMANDS})
target_link_libraries(aploop PRIVATE CLI11::CLI11 nlohmann_json::nlohmann_json OpenCV::core
                                     OpenCV::imgcodecs aploop_warnings)
foreach(module IN LISTS APLOOP_ENABLED_MODULES)
  target_link_libraries(aploop PRIVATE aploop::${module})
endforeach()
# CLI11 and nlohmann/json are header-only and slow to parse; every cmd_*.cpp
# includes both, so they are parsed once for the program.
target_precompile_headers(aploop PRIVATE <CLI/CLI.hpp> <nlohmann/json.hpp>)
# Commands are compiled in unity batches like the modules (a fresh CI build
# compiles the CLI twice, release and sanitizers); each cmd_<name>.cpp keeps
# its helpers in its own namespace aploop::cli::cmd_<name>, so two commands'
# `run` or `setup` never meet in a batch.
set_target_properties(aploop PROPERTIES UNITY_BUILD ${APLOOP_UNITY_BUILD})
install(TARGETS aploop RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# End-to-end CLI checks (exit codes, one-line errors, no partial outputs):
# every apps/aploop/tests/<name>_test.sh is one ctest, called with the CLI
# binary and the source directory.
if(APLOOP_BUILD_TESTS)
  file(GLOB APLOOP_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/*_test.sh)
  foreach(script IN LISTS APLOOP_CLI_TESTS)
    get_filename_component(name ${script} NAME_WE)
    add_test(NAME cli.${name} COMMAND bash ${script} $<TARGET_FILE:aploop> ${PROJECT_SOURCE_DIR})
    # The scripts take 10-200 s where a unit test takes one; a high COST
    # makes a parallel ctest start them first, so that a fresh run (no
    # timing history yet) does not end with two of them running alone.
    # A script that cannot run here (no root for network namespaces) prints
    # "SKIPPED: <reason>" and exits 77, which ctest reports as a skip.
    set_tests_properties(cli.${name} PROPERTIES LABELS cli TIMEOUT 600 COST 1000
                                                SKIP_RETURN_CODE 77)
  endforeach()
endif()
