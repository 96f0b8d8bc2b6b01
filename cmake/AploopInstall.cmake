# `cmake --install build --prefix P` puts in place:
#   P/bin/aploop                         the CLI
#   P/lib/libaploop_<module>.a           the module libraries
#   P/include/aploop/<module>/*.hpp      their public headers
#   P/lib/cmake/aploop/                  the package: find_package(aploop) gives aploop::<module>
#   P/share/aploop/data/                 ontology, effects, rules, scenarios, camera files
# The installed CLI finds P/share/aploop/data relative to itself
# (aploop/core/data_dir.hpp); tests/install_test.sh checks all of it.
include(CMakePackageConfigHelpers)

set(APLOOP_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/aploop)
set(APLOOP_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/aploop/data)

install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/aploop
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.hpp"
        PATTERN "testing" EXCLUDE)  # test-only helpers (gtest fixtures) stay in the tree
install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/ DESTINATION ${APLOOP_INSTALL_DATADIR})

install(EXPORT aploopTargets NAMESPACE aploop:: DESTINATION ${APLOOP_INSTALL_CMAKEDIR})
get_property(APLOOP_EXPORTED_MODULES GLOBAL PROPERTY APLOOP_EXPORTED_MODULES)
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/aploopConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/aploopConfig.cmake
                              INSTALL_DESTINATION ${APLOOP_INSTALL_CMAKEDIR}
                              PATH_VARS APLOOP_INSTALL_DATADIR CMAKE_INSTALL_INCLUDEDIR)
# 0.x: a minor version may change the API.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/aploopConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/aploopConfig.cmake
              ${PROJECT_BINARY_DIR}/aploopConfigVersion.cmake
        DESTINATION ${APLOOP_INSTALL_CMAKEDIR})
