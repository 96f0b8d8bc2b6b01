# Included by ctest after the discovered aploop_robot_tests (TEST_INCLUDE_FILES,
# see CMakeLists.txt): the flights on EVO render the office for every frame
# (10-20 s of CPU each), so they carry the label `slow` (`ctest -LE slow` is
# the quick loop).
foreach(test IN LISTS aploop_robot_tests_TESTS)
  if(test MATCHES "^robot\\.SimFlight\\..*Evo")
    set_tests_properties("${test}" PROPERTIES LABELS "robot;slow")
  endif()
endforeach()
