# Each subcommand is a cmd_*.cpp that registers itself (command.hpp); the glob
# lets modules add commands without editing this file.
file(GLOB APLOOP_CLI_COMMANDS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
# A command needs the modules whose headers it includes ("aploop/<module>/"),
# read from the file itself so that no list can fall out of date; one whose
# modules are not all built (APLOOP_SKIP_MODULES: the arm64 build leaves out
# sec, geometry, exec and fleet) is left out of the program. Includes inside
# an `#if APLOOP_CLI_<MODULE>` block are optional: the command is built
# either way, with APLOOP_CLI_<MODULE> 0 or 1 (cmd_robot's ROS 2 topic nodes
# and cmd_vo's --mcap need fleet).
set(APLOOP_CLI_SOURCES)
foreach(source IN LISTS APLOOP_CLI_COMMANDS)
  file(STRINGS ${source} lines REGEX "^#(if|endif|include \"aploop/)")
  set(optional OFF)
  set(missing)
  foreach(line IN LISTS lines)
    if(line MATCHES "^#if APLOOP_CLI_")
      set(optional ON)
    elseif(line MATCHES "^#endif")
      set(optional OFF)
    elseif(NOT optional AND line MATCHES "^#include \"aploop/([a-z_]+)/")
      if(NOT CMAKE_MATCH_1 IN_LIST APLOOP_ENABLED_MODULES)
        list(APPEND missing ${CMAKE_MATCH_1})
      endif()
    endif()
  endforeach()
  get_filename_component(name ${source} NAME_WE)
  if(missing)
    list(REMOVE_DUPLICATES missing)
    list(JOIN missing ", " missing)
    message(STATUS "aploop CLI: ${name} left out (needs ${missing})")
  else()
    list(APPEND APLOOP_CLI_SOURCES ${source})
  endif()
endforeach()
add_executable(aploop main.cpp command.cpp ${APLOOP_CLI_SOURCES})
target_link_libraries(aploop PRIVATE CLI11::CLI11 nlohmann_json::nlohmann_json OpenCV::core
                                     OpenCV::imgcodecs aploop_warnings)
foreach(module IN LISTS APLOOP_ENABLED_MODULES)
  target_link_libraries(aploop PRIVATE aploop::${module})
endforeach()
if(fleet IN_LIST APLOOP_ENABLED_MODULES)
  target_compile_definitions(aploop PRIVATE APLOOP_CLI_FLEET=1)
else()
  target_compile_definitions(aploop PRIVATE APLOOP_CLI_FLEET=0)
endif()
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
