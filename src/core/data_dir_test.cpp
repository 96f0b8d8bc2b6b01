#include "aploop/core/data_dir.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "aploop/core/error.hpp"
#include "aploop/core/testing/temp_dir.hpp"

namespace aploop {
namespace {
namespace fs = std::filesystem;

// A fake install prefix: P/bin/prog and, if `with_data`, P/share/aploop/data.
fs::path make_prefix(const fs::path& root, bool with_data) {
  fs::create_directories(root / "bin");
  if (with_data) fs::create_directories(root / "share" / "aploop" / "data");
  return root / "bin" / "prog";
}

TEST(DataDir, EnvironmentOverridesEverything) {
  testing::TempDir tmp("data-dir");
  const fs::path prog = make_prefix(tmp.path() / "p", true);
  fs::create_directories(tmp.path() / "src-data");
  EXPECT_EQ(find_data_dir("/elsewhere/data", prog, tmp.path() / "src-data"),
            fs::path("/elsewhere/data"));
}

TEST(DataDir, EmptyEnvironmentIsUnset) {
  testing::TempDir tmp("data-dir");
  const fs::path prog = make_prefix(tmp.path() / "p", true);
  EXPECT_EQ(find_data_dir("", prog, {}), tmp.path() / "p" / "share" / "aploop" / "data");
}

TEST(DataDir, InstalledProgramFindsItsPrefixBeforeTheSources) {
  testing::TempDir tmp("data-dir");
  const fs::path prog = make_prefix(tmp.path() / "moved-prefix", true);
  fs::create_directories(tmp.path() / "src-data");
  EXPECT_EQ(find_data_dir(nullptr, prog, tmp.path() / "src-data"),
            tmp.path() / "moved-prefix" / "share" / "aploop" / "data");
}

TEST(DataDir, ACommandsOwnProgramInLibexecFindsItsPrefix) {
  testing::TempDir tmp("data-dir");
  make_prefix(tmp.path() / "p", true);
  fs::create_directories(tmp.path() / "p" / "libexec" / "aploop");
  const fs::path prog = tmp.path() / "p" / "libexec" / "aploop" / "aploop-perceive";
  fs::create_directories(tmp.path() / "src-data");
  EXPECT_EQ(find_data_dir(nullptr, prog, tmp.path() / "src-data"),
            tmp.path() / "p" / "share" / "aploop" / "data");
  // Only that layout: P/libexec/other/prog is not an aploop program folder.
  const fs::path other = tmp.path() / "p" / "libexec" / "other" / "prog";
  EXPECT_EQ(find_data_dir(nullptr, other, tmp.path() / "src-data"), tmp.path() / "src-data");
}

TEST(DataDir, BuildTreeProgramFallsBackToTheSources) {
  testing::TempDir tmp("data-dir");
  const fs::path prog = make_prefix(tmp.path() / "build", false);
  fs::create_directories(tmp.path() / "src-data");
  EXPECT_EQ(find_data_dir(nullptr, prog, tmp.path() / "src-data"), tmp.path() / "src-data");
  EXPECT_EQ(find_data_dir(nullptr, {}, tmp.path() / "src-data"), tmp.path() / "src-data");
}

TEST(DataDir, NothingFoundNamesWhereItLooked) {
  testing::TempDir tmp("data-dir");
  const fs::path prog = make_prefix(tmp.path() / "p", false);
  try {
    find_data_dir(nullptr, prog, tmp.path() / "gone");
    FAIL() << "expected Error";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find((tmp.path() / "p" / "share" / "aploop" / "data").string()), std::string::npos)
        << m;
    EXPECT_NE(m.find((tmp.path() / "gone").string()), std::string::npos) << m;
    EXPECT_NE(m.find("APLOOP_DATA_DIR"), std::string::npos) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  }
}

TEST(DataDir, ThisTestFindsTheSourceData) {
  // The test binary lives in build/tests/, which has no share/aploop/data.
  if (std::getenv("APLOOP_DATA_DIR") != nullptr) GTEST_SKIP() << "APLOOP_DATA_DIR is set";
  EXPECT_TRUE(fs::is_regular_file(data_dir() / "sec" / "ontology.json")) << data_dir();
  EXPECT_EQ(fs::canonical(data_dir()), fs::canonical(fs::path(APLOOP_SOURCE_DIR) / "data"));
  EXPECT_FALSE(program_path().empty());
}

}  // namespace
}  // namespace aploop
