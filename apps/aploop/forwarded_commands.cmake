# Run at build time (apps/aploop/CMakeLists.txt): asks each command's own
# program which subcommands it runs (--aploop-list-commands: name TAB
# description per line) and writes forwarded_commands.inc, the table
# forward.cpp compiles into `aploop`.
# Inputs (-D): PROGRAMS (a ;-list of paths), OUT, EMULATOR (a ;-list, may be
# empty).
cmake_minimum_required(VERSION 3.25)
include(${CMAKE_CURRENT_LIST_DIR}/../../cmake/AploopWriteIfChanged.cmake)
set(content "// Written by apps/aploop/forwarded_commands.cmake.\n")
foreach(program IN LISTS PROGRAMS)
  get_filename_component(name "${program}" NAME)
  execute_process(COMMAND ${EMULATOR} "${program}" --aploop-list-commands
                  TIMEOUT 120 OUTPUT_VARIABLE listing ERROR_VARIABLE errors RESULT_VARIABLE result)
  if(NOT result EQUAL 0 OR listing STREQUAL "")
    message(FATAL_ERROR "${program} --aploop-list-commands failed (${result}): ${errors}")
  endif()
  string(REPLACE ";" "\\;" listing "${listing}")
  string(REPLACE "\n" ";" lines "${listing}")
  foreach(line IN LISTS lines)
    if(line MATCHES "^([a-z][a-z0-9-]*)\t(.*)$")
      string(APPEND content "{\"${CMAKE_MATCH_1}\", \"${name}\", R\"aploop(${CMAKE_MATCH_2})aploop\"},\n")
    elseif(NOT line STREQUAL "")
      message(FATAL_ERROR "${program} --aploop-list-commands: unexpected line '${line}'")
    endif()
  endforeach()
endforeach()
aploop_write_if_changed("${OUT}" "${content}")
