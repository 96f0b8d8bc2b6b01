aploop_module(epf
  SOURCES array.cpp options.cpp grid.cpp planes.cpp kernels.cpp filter.cpp image.cpp signal.cpp
          stream.cpp noise_model.cpp
  DEPS aploop::core OpenCV::core
  PRIVATE_DEPS PkgConfig::HWY
  TEST_DEPS OpenCV::imgproc
  TESTS epf_properties_test.cpp reference_test.cpp improved_test.cpp stream_test.cpp image_test.cpp)
