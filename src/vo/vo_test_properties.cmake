# Included by ctest after the discovered aploop_vo_tests (TEST_INCLUDE_FILES,
# see CMakeLists.txt). The end-to-end tests run on the rendered test flights,
# so they need the fixture that renders them once per ctest run; they and the
# test that renders a whole dataset are the slow ones (`ctest -LE slow` is the
# quick loop).
foreach(test IN LISTS aploop_vo_tests_TESTS)
  if(test MATCHES "^vo\\.(Odometry|OdometryRobustness|RunVo|RunVoWindow)\\.")
    set_tests_properties("${test}" PROPERTIES LABELS "vo;slow" FIXTURES_REQUIRED vo_flights)
  elseif(test STREQUAL "vo.EurocDataset.RenderedShortDatasetReadsBack")
    set_tests_properties("${test}" PROPERTIES LABELS "vo;slow")
  endif()
endforeach()
