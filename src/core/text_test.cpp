#include "aploop/core/text.hpp"

#include <gtest/gtest.h>

#include "aploop/core/error.hpp"
#include "aploop/core/file_io.hpp"
#include "aploop/core/testing/temp_dir.hpp"

namespace aploop {
namespace {

using Cells = std::vector<std::string_view>;

TEST(Text, SplitFieldsKeepsEmptyFields) {
  EXPECT_EQ(split_fields("a, ,b", ','), (Cells{"a", "", "b"}));
  EXPECT_EQ(split_fields("", ','), (Cells{""}));
  EXPECT_EQ(split_fields("x\r", ','), (Cells{"x"}));
}

TEST(Text, SplitTokensDropsRuns) {
  EXPECT_EQ(split_tokens("  1\t2   3\r"), (Cells{"1", "2", "3"}));
  EXPECT_EQ(split_tokens("1,2, 3", ","), (Cells{"1", "2", "3"}));
  EXPECT_TRUE(split_tokens(" \t ").empty());
}

TEST(Text, BomAndPrintable) {
  EXPECT_EQ(strip_bom("\xEF\xBB\xBF"
                      "1,2"),
            "1,2");
  EXPECT_EQ(strip_bom("1,2"), "1,2");
  EXPECT_EQ(printable(std::string("a\0b\n", 4)), "a?b?");
  EXPECT_EQ(format_number(0.1), "0.1");
}

TEST(Text, FormatFixedAndJoin) {
  EXPECT_EQ(format_fixed(2.0 / 3.0, 3), "0.667");
  EXPECT_EQ(format_fixed(-1.5, 0), "-2");
  EXPECT_EQ(format_fixed(1e300, 2), format_number(1e300));  // no truncated text
  EXPECT_EQ(join({"a", "b", "c"}), "a, b, c");
  EXPECT_EQ(join({"x"}, "|"), "x");
  EXPECT_EQ(join({}), "");
}

TEST(FileIo, ReadsAndRefusesWithOneLine) {
  const testing::TempDir dir("file-io");
  EXPECT_THROW((void)read_text_file(dir / "missing.txt"), Error);
  try {
    (void)read_text_file(dir.path());
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("is a folder"), std::string::npos);
  }
  {
    std::FILE* f = std::fopen((dir / "a.txt").c_str(), "wb");
    std::fputs("hello\n", f);
    std::fclose(f);
  }
  EXPECT_EQ(read_text_file(dir / "a.txt"), "hello\n");
  EXPECT_THROW((void)read_text_file(dir / "a.txt", 3), Error);
  EXPECT_EQ(read_binary_file(dir / "a.txt").size(), 6u);
}

}  // namespace
}  // namespace aploop
