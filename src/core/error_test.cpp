#include "aploop/core/error.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "aploop/core/parallel.hpp"

namespace aploop {
namespace {

TEST(Error, CheckThrowsInternalErrorWithLocation) {
  try {
    APLOOP_CHECK(1 + 1 == 3, "arithmetic");
    FAIL();
  } catch (const InternalError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("src/core/error_test.cpp:"), std::string::npos) << what;
    EXPECT_NE(what.find("internal error: 1 + 1 == 3 failed: arithmetic"), std::string::npos);
  }
  EXPECT_THROW(APLOOP_CHECK(false), InternalError);
  EXPECT_NO_THROW(APLOOP_CHECK(true));
}

TEST(Error, RequireBuildsItsMessageOnlyOnFailure) {
  int built = 0;
  auto message = [&] {
    ++built;
    return std::string("bad");
  };
  for (int i = 0; i < 100; ++i) require(true, message);
  EXPECT_EQ(built, 0);
  EXPECT_THROW(require(false, message), Error);
  EXPECT_EQ(built, 1);
}

TEST(Parallel, VisitsEveryIndexOnceAndRethrows) {
  std::vector<int> hits(1000, 0);
  parallel_for(hits.size(), 4, [&](std::size_t i) { ++hits[i]; });
  for (int h : hits) EXPECT_EQ(h, 1);
  EXPECT_THROW(parallel_for(100, 4,
                            [](std::size_t i) {
                              if (i == 37) throw Error("item 37");
                            }),
               Error);
  std::size_t calls = 0;
  parallel_for(0, 4, [&](std::size_t) { ++calls; });
  EXPECT_EQ(calls, 0u);
}

}  // namespace
}  // namespace aploop
