#include "aploop/core/log.hpp"

#include <gtest/gtest.h>

#include "aploop/core/error.hpp"

namespace aploop {
namespace {

TEST(Log, MessagesAreBuiltOnlyWhenTheLevelIsOn) {
  const log::Level saved = log::level();
  int built = 0;
  auto message = [&] {
    ++built;
    return std::string("visible");
  };
  log::set_level(log::Level::warn);
  APLOOP_LOG(debug, message());
  EXPECT_EQ(built, 0);
  log::set_level(log::Level::debug);
  ::testing::internal::CaptureStderr();
  APLOOP_LOG(debug, message());
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(built, 1);
  EXPECT_NE(err.find("[aploop] [debug] visible"), std::string::npos) << err;
  log::set_level(saved);
}

TEST(Log, ParsesLevelNames) {
  EXPECT_EQ(log::parse_level("info"), log::Level::info);
  EXPECT_EQ(log::parse_level("off"), log::Level::off);
  EXPECT_THROW((void)log::parse_level("loud"), Error);
}

}  // namespace
}  // namespace aploop
