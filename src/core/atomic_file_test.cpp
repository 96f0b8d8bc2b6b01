#include "aploop/core/atomic_file.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "aploop/core/error.hpp"

namespace aploop {
namespace {
namespace fs = std::filesystem;

TEST(AtomicFile, FailedWriteLeavesNothing) {
  const fs::path dir = fs::temp_directory_path() / "aploop_atomic_test";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path target = dir / "out.txt";
  EXPECT_THROW(write_atomically(target,
                                [](const fs::path& tmp) {
                                  std::ofstream(tmp) << "half";
                                  throw Error("writer failed");
                                }),
               Error);
  EXPECT_FALSE(fs::exists(target));
  EXPECT_TRUE(fs::is_empty(dir));
  write_text_atomically(target, "whole");
  std::ifstream in(target);
  std::string s;
  in >> s;
  EXPECT_EQ(s, "whole");
  EXPECT_THROW(write_text_atomically(dir / "missing" / "x.txt", "a"), Error);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace aploop
