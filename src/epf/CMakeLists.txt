aploop_module(epf
  SOURCES array.cpp options.cpp grid.cpp planes.cpp kernels.cpp filter.cpp image.cpp signal.cpp
          stream.cpp noise_model.cpp
  DEPS aploop::core aploop::opencv
  PRIVATE_DEPS PkgConfig::HWY Threads::Threads
  TESTS epf_properties_test.cpp reference_test.cpp improved_test.cpp stream_test.cpp image_test.cpp)
