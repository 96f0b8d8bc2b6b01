# Tests of the project as a whole (module tests sit next to their code).

# install: `cmake --install` into a temporary prefix, a separate project
# built against it with find_package(aploop), and the installed CLI run from
# a moved copy of the prefix. Sanitizer builds are skipped: their libraries
# need the sanitizer runtime, which a consumer would not link.
if(APLOOP_SANITIZE)
  message(STATUS "tests: install test skipped (sanitizer build: ${APLOOP_SANITIZE})")
else()
  add_test(NAME install.package
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_BINARY_DIR}
                   ${CMAKE_CURRENT_SOURCE_DIR}/install_consumer ${CMAKE_COMMAND})
  set_tests_properties(install.package PROPERTIES LABELS install TIMEOUT 900)
endif()
