// Numeric CSV: round trips, and malformed rows named by file:line.
#include <cmath>
#include <cstdio>
#include <limits>

#include <gtest/gtest.h>

#include "tests/io/test_util.h"

namespace talus::io {
namespace {

std::string csv_error(const std::string& text) {
  try {
    parse_csv(text, "t.csv");
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.exit_code(), 65);
    return e.what();
  }
  return "parsed";
}

TEST(Csv, RoundTripIsBitExact) {
  const std::vector<double> values = {0.0, -0.0, 1.0, -2.5, 1e-300, 4.9e-324, 1.7976931348623157e308,
                                      0.1, 1.0 / 3.0, -9.81, 123456789.123456789, 6.02214076e23};
  std::string text = "t,x,y\n";
  char buf[64];
  for (size_t i = 0; i < values.size(); ++i) {
    std::snprintf(buf, sizeof buf, "%zu,%.17g,%.12e\n", i, values[i], -values[i]);
    text += buf;
  }
  test::ScratchDir d;
  write_file(d / "r.csv", text);
  const Table t = read_csv(d / "r.csv");
  ASSERT_EQ(t.columns, (std::vector<std::string>{"t", "x", "y"}));
  ASSERT_EQ(t.rows.size(), values.size());
  const auto x = t.series("x");
  for (size_t i = 0; i < values.size(); ++i) {
    EXPECT_EQ(t.rows[i][0], static_cast<double>(i));
    EXPECT_EQ(std::signbit(x[i]), std::signbit(values[i]));
    EXPECT_EQ(x[i], values[i]) << "row " << i;
    std::snprintf(buf, sizeof buf, "%.12e", -values[i]);
    EXPECT_EQ(t.rows[i][2], std::strtod(buf, nullptr));
  }
  EXPECT_EQ(t.column("y"), 2);
  EXPECT_EQ(t.column("z"), -1);
  EXPECT_THROW(t.series("z"), ConfigError);
}

TEST(Csv, AcceptsCrLfSpacesAndNoFinalNewline) {
  const Table t = parse_csv("a, b\r\n1, +2\r\n 3 ,4", "t.csv");
  ASSERT_EQ(t.columns, (std::vector<std::string>{"a", "b"}));
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.rows[0][1], 2.0);
  EXPECT_EQ(t.rows[1][0], 3.0);
  EXPECT_EQ(parse_csv("a\n1\n\n\n", "t.csv").rows.size(), 1u);  // trailing blank lines
  EXPECT_EQ(parse_csv("a,b\n", "t.csv").rows.size(), 0u);
  // header names are quoted as in text tables (io::parse_text_csv)
  EXPECT_EQ(parse_csv("\"a,b\", \"say \"\"c\"\"\"\n1,2\n", "t.csv").columns, (std::vector<std::string>{"a,b", "say \"c\""}));
  EXPECT_EQ(csv_error("t,\"x\n"), "t.csv:1: a quoted cell is not closed");
}

TEST(Csv, UnderflowIsAValueOverflowIsAnError) {
  EXPECT_EQ(parse_csv("a\n1e-400\n", "t.csv").rows[0][0], 0.0);
  EXPECT_EQ(csv_error("a\n1\n1e999\n"), "t.csv:3: column 1 (a): expected a number, got '1e999'");
}

TEST(Csv, MalformedRowsNameFileAndLine) {
  EXPECT_EQ(csv_error("t,x,y\n0,1,2\n0,1\n"), "t.csv:3: expected 3 cells, got 2");
  EXPECT_EQ(csv_error("t,x,y\n0,1,2,3\n"), "t.csv:2: expected 3 cells, got 4");
  EXPECT_EQ(csv_error("t,x\n0,1\n1,abc\n"), "t.csv:3: column 2 (x): expected a number, got 'abc'");
  EXPECT_EQ(csv_error("t,x\n0,\n"), "t.csv:2: column 2 (x): expected a number, got ''");
  EXPECT_EQ(csv_error("t,x\n0,1.5.2\n"), "t.csv:2: column 2 (x): expected a number, got '1.5.2'");
  EXPECT_EQ(csv_error("t,x\n0,1\n\n2,3\n"), "t.csv:3: expected a row of numbers, got an empty line");
  EXPECT_EQ(csv_error(""), "t.csv:1: expected a header line, got an empty file");
  EXPECT_EQ(csv_error("t,,x\n"), "t.csv:1: column 2: expected a column name, got an empty one");
  EXPECT_EQ(csv_error("t,x,t\n"), "t.csv:1: expected unique column names, got 't' twice");
}

TEST(Csv, ReadFileStreamsAcrossBlocks) {
  // ~5 MB: rows straddle the reader's 1 MiB blocks
  std::string text = "i,a,b,c\n";
  char buf[128];
  const int n = 60000;
  for (int i = 0; i < n; ++i) {
    std::snprintf(buf, sizeof buf, "%d,%.12e,%.12e,%.12e\n", i, i * 0.5, -i * 1e-3, std::sqrt(i));
    text += buf;
  }
  test::ScratchDir d;
  write_file(d / "big.csv", text);
  const Table t = read_csv(d / "big.csv");
  ASSERT_EQ(t.rows.size(), static_cast<size_t>(n));
  for (int i = 0; i < n; i += 997) {
    EXPECT_EQ(t.rows[i][0], i);
    EXPECT_EQ(t.rows[i][1], i * 0.5);
  }
  write_file(d / "bad.csv", text + "1,2,3\n");
  try {
    read_csv(d / "bad.csv");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), (d / "bad.csv").string() + ":" + std::to_string(n + 2) + ": expected 4 cells, got 3");
  }
  EXPECT_THROW(read_csv(d / "none.csv"), MissingInputError);
}

}  // namespace
}  // namespace talus::io
