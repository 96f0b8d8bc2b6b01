# Run at build time (POST_BUILD of a module's test program, see
# aploop_module): lists the program's GoogleTest tests and writes the ctest
# file that runs them, one ctest entry per test suite.
#
# Why not gtest_discover_tests' one entry per test: every entry is a process,
# and each process loads the test program's shared libraries (OpenCV, PCL,
# VTK, GStreamer, ...: 120-380 ms of CPU, docs/development.md "CI"). One
# process per suite runs the same tests with a fifth of the start-ups.
#
# Tests whose full name matches ALONE get an entry of their own, named
# <module>.<Suite>.<Test>: the slow ones (their own labels and fixtures, set by
# the module's TEST_INCLUDE_FILES) and the ones that may GTEST_SKIP. Only those
# entries report a skip as skipped; in a suite entry a skip fails the entry
# (ctest would otherwise show the suite as passed and hide the skip, or, with
# a skip pattern, show a whole suite as skipped and hide its failures).
#
# Inputs (-D): EXE, MODULE, OUT (the ctest file), WORKDIR, ALONE (a regex, may
# be empty), EMULATOR (a ;-list, may be empty), TIMEOUT (seconds for listing).
cmake_minimum_required(VERSION 3.25)
include(${CMAKE_CURRENT_LIST_DIR}/AploopWriteIfChanged.cmake)

execute_process(COMMAND ${EMULATOR} "${EXE}" --gtest_list_tests
                WORKING_DIRECTORY "${WORKDIR}"
                TIMEOUT ${TIMEOUT}
                OUTPUT_VARIABLE listing
                ERROR_VARIABLE listing_errors
                RESULT_VARIABLE result)
if(NOT result EQUAL 0)
  message(FATAL_ERROR "listing the tests of ${EXE} failed (${result}): ${listing_errors}")
endif()

# --gtest_list_tests prints "Suite." lines, then the suite's tests indented by
# two spaces; parameterised ones carry a "  # GetParam() = ..." comment.
string(REPLACE ";" "\\;" listing "${listing}")
string(REPLACE "\n" ";" lines "${listing}")
set(suites "")
set(current "")
foreach(line IN LISTS lines)
  string(REGEX REPLACE " *#.*$" "" line "${line}")
  if(line MATCHES "^([^ ].*)\\.$")
    set(current "${CMAKE_MATCH_1}")
    list(APPEND suites "${current}")
    set(tests_${current} "")
  elseif(line MATCHES "^  ([^ ]+)$" AND NOT current STREQUAL "")
    list(APPEND tests_${current} "${CMAKE_MATCH_1}")
  endif()
endforeach()

function(quoted out value)
  set(${out} "[==[${value}]==]" PARENT_SCOPE)
endfunction()

set(emulator_args "")
foreach(part IN LISTS EMULATOR)
  quoted(q "${part}")
  string(APPEND emulator_args "${q} ")
endforeach()
quoted(exe_q "${EXE}")
quoted(dir_q "${WORKDIR}")
quoted(label_q "${MODULE}")

set(content "# Written by cmake/AploopTestSuites.cmake from ${EXE} --gtest_list_tests.\n")
set(names "")
# One ctest entry: `name` runs the tests `filter` selects; gtest's skip line
# marks it skipped (SKIP_REGULAR_EXPRESSION) or failed (FAIL_REGULAR_EXPRESSION).
macro(add_entry name filter on_skip)
  quoted(name_q "${name}")
  quoted(filter_q "--gtest_filter=${filter}")
  string(APPEND content
         "add_test(${name_q} ${emulator_args}${exe_q} ${filter_q})\n"
         "set_tests_properties(${name_q} PROPERTIES WORKING_DIRECTORY ${dir_q} LABELS ${label_q}"
         " ${on_skip} [==[\\[  SKIPPED \\]]==])\n")
  list(APPEND names "${name}")
endmacro()
foreach(suite IN LISTS suites)
  set(alone "")
  foreach(test IN LISTS tests_${suite})
    if(NOT ALONE STREQUAL "" AND "${suite}.${test}" MATCHES "${ALONE}")
      list(APPEND alone "${test}")
    endif()
  endforeach()
  foreach(test IN LISTS alone)
    add_entry("${MODULE}.${suite}.${test}" "${suite}.${test}" SKIP_REGULAR_EXPRESSION)
  endforeach()
  list(LENGTH alone n_alone)
  list(LENGTH tests_${suite} n_all)
  if(n_alone EQUAL n_all)
    continue()
  endif()
  set(filter "${suite}.*")
  if(n_alone GREATER 0)
    list(TRANSFORM alone PREPEND "${suite}.")
    list(JOIN alone ":" excluded)
    string(APPEND filter ":-${excluded}")
  endif()
  add_entry("${MODULE}.${suite}" "${filter}" FAIL_REGULAR_EXPRESSION)
endforeach()
list(JOIN names "\" \"" names_joined)
string(APPEND content "set(aploop_${MODULE}_tests_TESTS \"${names_joined}\")\n")

aploop_write_if_changed("${OUT}" "${content}")
