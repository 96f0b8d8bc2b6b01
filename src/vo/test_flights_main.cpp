// aploop_vo_testdata: renders the VO test flights into the test-data cache
// (the ctest fixture vo.render_test_flights), so each flight is rendered
// once per ctest run instead of once per test process.
#include <exception>
#include <iostream>

#include "aploop/core/stopwatch.hpp"
#include "test_flights.hpp"

int main() {
  try {
    for (const auto& spec : aploop::vo::testing::test_flights()) {
      const aploop::Stopwatch watch;
      const auto s = aploop::vo::testing::cached_sequence(spec, /*refresh=*/true);
      std::cout << spec.name << ": " << s.frames.size() << " frames in "
                << (aploop::vo::testing::test_data_dir() / spec.name).string() << " ("
                << watch.elapsed_seconds() << " s)\n";
    }
  } catch (const std::exception& e) {
    std::cerr << "aploop_vo_testdata: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
