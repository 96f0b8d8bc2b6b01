# Shared target helpers: every module is a library aploop::<name> with public
# headers in include/aploop/<name>/ and one test binary aploop_<name>_tests.
include(GNUInstallDirs)

# Warnings and sanitizers for our own code only. Linked as
# $<BUILD_INTERFACE:aploop_warnings> so the exported (installed) targets do
# not carry them to a consumer.
add_library(aploop_warnings INTERFACE)
target_compile_options(aploop_warnings INTERFACE -Wall -Wextra -Wpedantic -Wno-unused-parameter)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # GCC 12 reports false -Wrestrict positives inside libstdc++'s std::string.
  target_compile_options(aploop_warnings INTERFACE -Wno-restrict)
  # In a unity batch only the first file is the "main file", so GCC reports
  # every pimpl holding a type from its own file's anonymous namespace.
  target_compile_options(aploop_warnings INTERFACE $<$<COMPILE_LANGUAGE:CXX>:-Wno-subobject-linkage>)
endif()
if(APLOOP_SANITIZE)
  target_compile_options(aploop_warnings INTERFACE -fsanitize=${APLOOP_SANITIZE} -fno-omit-frame-pointer)
  target_link_options(aploop_warnings INTERFACE -fsanitize=${APLOOP_SANITIZE})
  if(APLOOP_SANITIZE MATCHES "undefined")
    # A UB finding fails the test instead of printing a line and going on.
    target_compile_options(aploop_warnings INTERFACE -fno-sanitize-recover=all)
  endif()
  if(APLOOP_SANITIZE MATCHES "address")
    # Eigen switches to its own aligned malloc when it sees ASan
    # (__SANITIZE_ADDRESS__), while the Debian libraries built without ASan
    # (Ceres) use plain malloc: an Eigen matrix allocated inside libceres and
    # freed in our code (ceres::GradientChecker::ProbeResults) is then freed
    # with the wrong function and ASan reports a heap-buffer-overflow. glibc's
    # and ASan's malloc both align to 16 bytes, Eigen's default without AVX,
    # so telling Eigen so keeps one allocator on both sides.
    target_compile_definitions(aploop_warnings INTERFACE EIGEN_MALLOC_ALREADY_ALIGNED=1)
  endif()
endif()

# aploop_module(<name> SOURCES ... [TESTS ...] [DEPS ...] [PRIVATE_DEPS ...] [TEST_DEPS ...])
#   DEPS          what the public headers in include/aploop/<name>/ use (PUBLIC)
#   PRIVATE_DEPS  what only the sources use (PRIVATE; a static library still
#                 carries them as link dependencies, see aploopConfig.cmake.in)
#   TEST_DEPS     what only the tests use
#   ALONE         a regex of full test names (Suite.Test) that get a ctest entry
#                 of their own: slow tests, and tests that may GTEST_SKIP. The
#                 others run one process per suite (cmake/AploopTestSuites.cmake).
# The library is installed and exported as aploop::<name> (cmake/AploopInstall.cmake).
function(aploop_module name)
  cmake_parse_arguments(M "" "ALONE" "SOURCES;TESTS;DEPS;PRIVATE_DEPS;TEST_DEPS" ${ARGN})
  add_library(aploop_${name} STATIC ${M_SOURCES})
  add_library(aploop::${name} ALIAS aploop_${name})
  target_include_directories(aploop_${name}
    PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(aploop_${name} PUBLIC ${M_DEPS}
                                       PRIVATE ${M_PRIVATE_DEPS} $<BUILD_INTERFACE:aploop_warnings>)
  set_target_properties(aploop_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME ${name}
                                                  UNITY_BUILD ${APLOOP_UNITY_BUILD})
  set_property(GLOBAL APPEND PROPERTY APLOOP_EXPORTED_MODULES ${name})
  install(TARGETS aploop_${name} EXPORT aploopTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  if(APLOOP_BUILD_TESTS AND M_TESTS)
    add_executable(aploop_${name}_tests ${M_TESTS})
    set_target_properties(aploop_${name}_tests PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                                                          ${PROJECT_BINARY_DIR}/tests
                                                          UNITY_BUILD ${APLOOP_UNITY_BUILD})
    target_include_directories(aploop_${name}_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(aploop_${name}_tests PRIVATE aploop_${name} ${M_TEST_DEPS}
                                                       GTest::gtest GTest::gtest_main aploop_warnings)
    # GoogleTest's header is the heaviest thing every test file includes:
    # parse it once per test program (a fresh CI build compiles ~170 test
    # files twice, release and sanitizers).
    target_precompile_headers(aploop_${name}_tests PRIVATE <gtest/gtest.h>)
    target_compile_definitions(aploop_${name}_tests PRIVATE
                               APLOOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    # One ctest entry per suite, listed after every build of the program.
    set(suites_file ${CMAKE_CURRENT_BINARY_DIR}/aploop_${name}_tests_suites.cmake)
    set(include_file ${CMAKE_CURRENT_BINARY_DIR}/aploop_${name}_tests_include.cmake)
    file(WRITE ${include_file}
         "if(EXISTS [==[${suites_file}]==])\n"
         "  include([==[${suites_file}]==])\n"
         "else()\n"
         "  add_test(${name}.NOT_BUILT aploop_${name}_tests-NOT-BUILT)\n"
         "endif()\n")
    string(REPLACE ";" "$<SEMICOLON>" emulator "${CMAKE_CROSSCOMPILING_EMULATOR}")
    add_custom_command(TARGET aploop_${name}_tests POST_BUILD
                       COMMAND ${CMAKE_COMMAND} -D EXE=$<TARGET_FILE:aploop_${name}_tests>
                               -D MODULE=${name} -D OUT=${suites_file}
                               -D WORKDIR=${CMAKE_CURRENT_BINARY_DIR} -D "ALONE=${M_ALONE}"
                               -D "EMULATOR=${emulator}" -D TIMEOUT=120
                               -P ${PROJECT_SOURCE_DIR}/cmake/AploopTestSuites.cmake
                       VERBATIM)
    set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${include_file})
  endif()
endfunction()
