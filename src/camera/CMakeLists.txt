aploop_module(camera
  SOURCES camera_model.cpp hyperbolic.cpp unified.cpp polynomial.cpp pinhole.cpp
          equidistant.cpp equirectangular.cpp calibration_io.cpp catalog.cpp model_fit.cpp
  TESTS camera_properties_test.cpp hyperbolic_test.cpp polynomial_test.cpp
        calibration_io_test.cpp model_fit_test.cpp
  DEPS aploop::core Eigen3::Eigen OpenCV::core)
