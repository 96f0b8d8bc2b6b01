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
# What every program of the CLI shares: main(), the command registry, the
# parsers' headers (CLI11 and nlohmann/json are header-only and slow to
# parse; every cmd_*.cpp includes both, so they are parsed once, here, and
# the programs reuse the precompiled header).
add_library(aploop_cli_common OBJECT main.cpp command.cpp)
target_link_libraries(aploop_cli_common PUBLIC CLI11::CLI11 nlohmann_json::nlohmann_json
                                               aploop::core aploop_warnings)
target_include_directories(aploop_cli_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_precompile_headers(aploop_cli_common PRIVATE <CLI/CLI.hpp> <nlohmann/json.hpp>)
if(fleet IN_LIST APLOOP_ENABLED_MODULES)
  target_compile_definitions(aploop_cli_common PUBLIC APLOOP_CLI_FLEET=1)
else()
  target_compile_definitions(aploop_cli_common PUBLIC APLOOP_CLI_FLEET=0)
endif()
# The commands' own programs: <bin>/<APLOOP_CLI_LIBEXEC_FROM_BIN> both in the
# build tree and installed.
file(RELATIVE_PATH APLOOP_CLI_LIBEXEC_FROM_BIN ${CMAKE_INSTALL_FULL_BINDIR}
     ${CMAKE_INSTALL_FULL_LIBEXECDIR}/aploop)
get_filename_component(APLOOP_CLI_BUILD_LIBEXEC
                       ${PROJECT_BINARY_DIR}/bin/${APLOOP_CLI_LIBEXEC_FROM_BIN} ABSOLUTE)

# A command that needs one of APLOOP_CLI_OWN_PROGRAM_MODULES (PCL, FCL and
# MuJoCo behind them) is built as a program of its own,
# libexec/aploop/aploop-<name>, which `aploop` runs for it (forward.cpp):
# those libraries double the start-up of every process that loads them, and
# most calls of `aploop` never need them.
set(APLOOP_CLI_OWN_PROGRAM_MODULES geometry exec)
set(APLOOP_CLI_SOURCES)
set(APLOOP_CLI_MODULES)
set(APLOOP_CLI_PROGRAMS)
foreach(source IN LISTS APLOOP_CLI_COMMANDS)
  file(STRINGS ${source} lines REGEX "^#(if|endif|include \"aploop/)")
  set(optional OFF)
  set(missing)
  set(modules)
  set(own_program OFF)
  foreach(line IN LISTS lines)
    if(line MATCHES "^#if APLOOP_CLI_")
      set(optional ON)
    elseif(line MATCHES "^#endif")
      set(optional OFF)
    elseif(line MATCHES "^#include \"aploop/([a-z_]+)/")
      set(module ${CMAKE_MATCH_1})
      if(module IN_LIST APLOOP_ENABLED_MODULES)
        list(APPEND modules ${module})
        if(NOT optional AND module IN_LIST APLOOP_CLI_OWN_PROGRAM_MODULES)
          set(own_program ON)
        endif()
      elseif(NOT optional)
        list(APPEND missing ${module})
      endif()
    endif()
  endforeach()
  get_filename_component(name ${source} NAME_WE)
  string(REGEX REPLACE "^cmd_" "" name ${name})
  if(missing)
    list(REMOVE_DUPLICATES missing)
    list(JOIN missing ", " missing)
    message(STATUS "aploop CLI: ${name} left out (needs ${missing})")
  elseif(own_program)
    set(program aploop-${name})
    add_executable(${program} ${source})
    list(REMOVE_DUPLICATES modules)
    list(TRANSFORM modules PREPEND aploop::)
    target_link_libraries(${program} PRIVATE aploop_cli_common ${modules})
    target_precompile_headers(${program} REUSE_FROM aploop_cli_common)
    set_target_properties(${program} PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                                                ${APLOOP_CLI_BUILD_LIBEXEC})
    install(TARGETS ${program} RUNTIME DESTINATION ${CMAKE_INSTALL_LIBEXECDIR}/aploop)
    list(APPEND APLOOP_CLI_PROGRAMS ${program})
  else()
    list(APPEND APLOOP_CLI_SOURCES ${source})
    list(APPEND APLOOP_CLI_MODULES ${modules})
  endif()
endforeach()

# The table of the commands with their own program, from the programs.
set(program_files)
foreach(program IN LISTS APLOOP_CLI_PROGRAMS)
  list(APPEND program_files $<TARGET_FILE:${program}>)
endforeach()
string(REPLACE ";" "$<SEMICOLON>" program_files "${program_files}")
string(REPLACE ";" "$<SEMICOLON>" emulator "${CMAKE_CROSSCOMPILING_EMULATOR}")
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/forwarded_commands.inc
  COMMAND ${CMAKE_COMMAND} "-DPROGRAMS=${program_files}"
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/forwarded_commands.inc "-DEMULATOR=${emulator}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/forwarded_commands.cmake
  DEPENDS ${APLOOP_CLI_PROGRAMS} ${CMAKE_CURRENT_SOURCE_DIR}/forwarded_commands.cmake
  COMMENT "Listing the commands of ${APLOOP_CLI_PROGRAMS}"
  VERBATIM)

add_executable(aploop forward.cpp ${CMAKE_CURRENT_BINARY_DIR}/forwarded_commands.inc
                      ${APLOOP_CLI_SOURCES})
list(REMOVE_DUPLICATES APLOOP_CLI_MODULES)
list(TRANSFORM APLOOP_CLI_MODULES PREPEND aploop::)
target_link_libraries(aploop PRIVATE aploop_cli_common OpenCV::core OpenCV::imgcodecs
                                     ${APLOOP_CLI_MODULES})
target_include_directories(aploop PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
target_compile_definitions(aploop PRIVATE
                           APLOOP_CLI_LIBEXEC_FROM_BIN="${APLOOP_CLI_LIBEXEC_FROM_BIN}")
target_precompile_headers(aploop REUSE_FROM aploop_cli_common)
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
