#include "aploop/core/csv.hpp"

#include <gtest/gtest.h>

#include <random>

#include "aploop/core/error.hpp"

namespace aploop {
namespace {

TEST(Csv, ParsesHeaderAndKeepsRawTimestamps) {
  const auto t = parse_csv(
      "#timestamp [ns],gx,gy\n1403636579758555392,0.5,-1e-3\n1403636579763555584,1,2\n", "imu.csv");
  ASSERT_EQ(t.header.size(), 3u);
  EXPECT_EQ(t.header[0], "timestamp [ns]");
  ASSERT_EQ(t.rows(), 2u);
  EXPECT_EQ(t.raw[1][0], "1403636579763555584");
  EXPECT_DOUBLE_EQ(t.columns[2][0], -1e-3);
  EXPECT_EQ(t.column_index("gy", "imu.csv"), 2u);
  EXPECT_EQ(t.column_index("1", "imu.csv"), 1u);
  EXPECT_THROW((void)t.column_index("gz", "imu.csv"), Error);
}

TEST(Csv, PlainHeaderAndNoHeader) {
  EXPECT_EQ(parse_csv("t,x\n0,1\n", "a").header.size(), 2u);
  const auto t = parse_csv("0,1\n2,3", "b");
  EXPECT_TRUE(t.header.empty());
  EXPECT_EQ(t.rows(), 2u);
  EXPECT_DOUBLE_EQ(t.columns[1][1], 3.0);
}

void expect_error_containing(const std::string& text, const std::string& needle) {
  try {
    (void)parse_csv(text, "log.csv");
    FAIL() << "no error for " << text;
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(Csv, RejectsBadInputNamingTheLine) {
  expect_error_containing("t,x\n0,1\n1,nan\n", "log.csv:3");
  expect_error_containing("t,x\n0,1\n1,inf\n", "NaN/Inf");
  expect_error_containing("t,x\n0,1\n1,2,3\n", "ragged");
  expect_error_containing("t,x\n0,1\n1,abc\n", "not a number");
  expect_error_containing("t,x\n0,\n", "empty cell");
  expect_error_containing(std::string("t,x\n0,1\0\n", 10), "NUL");
}

TEST(Csv, OutOfRangeFirstRowIsDataNotAHeader) {
  // "1e400" looks like a number: taking the row for a header silently
  // dropped it; it must be refused naming its line and column.
  expect_error_containing("1e400,2\n3,4\n", "log.csv:1: column 1: number out of range");
  EXPECT_TRUE(is_csv_number("1e400"));
  EXPECT_TRUE(is_csv_number(" -2.5e-3 "));
  EXPECT_FALSE(is_csv_number("gx"));
  EXPECT_FALSE(is_csv_number(""));
}

TEST(Csv, ByteOrderMarkIsNotPartOfTheFirstCell) {
  const auto t = parse_csv(
      "\xEF\xBB\xBF"
      "1,2\n3,4\n",
      "bom.csv");
  EXPECT_TRUE(t.header.empty());
  ASSERT_EQ(t.rows(), 2u);
  EXPECT_DOUBLE_EQ(t.columns[0][0], 1.0);
}

TEST(Csv, RandomBytesNeverCrash) {
  // A cheap in-test fuzz pass; the libFuzzer target (fuzz/csv_fuzz.cpp) goes further.
  std::mt19937 rng(7);
  const std::string alphabet = "0123456789.,-+eE#nanif \t\r\n\x01";
  for (int trial = 0; trial < 20000; ++trial) {
    std::string s(rng() % 64, ' ');
    for (auto& c : s) c = alphabet[rng() % alphabet.size()];
    try {
      const auto t = parse_csv(s, "fuzz");
      for (const auto& col : t.columns) EXPECT_EQ(col.size(), t.rows());
    } catch (const Error&) {
    }
  }
}

TEST(Csv, FormatNumberRoundTrips) {
  for (double v : {0.1, -3.25, 1e-300, 12345678.9}) {
    EXPECT_EQ(parse_csv_number(format_number(v), "x"), v);
  }
}

}  // namespace
}  // namespace aploop
