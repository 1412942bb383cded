// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/io/text_table.hpp"

#include <gtest/gtest.h>

#include "io_test_fixtures.hpp"
#include "test_data.hpp"

namespace vkvio::io {
namespace {

using namespace test_fixtures;

class TextTable : public ::testing::Test {
 protected:
  fs::path dir_ = vkvio::test::make_temp_dir("text_table");
  void TearDown() override { fs::remove_all(dir_); }
};

TEST_F(TextTable, SkipsCommentsAndBlankLinesAndCountsLinesFromOne) {
  write_text(dir_ / "a.csv", "# t, value\n\n1, 2.5 \r\n# later comment\n3,4,\n");
  std::vector<std::size_t> lines;
  std::vector<double> values;
  for_each_line(dir_ / "a.csv", ',', [&](const TextLine& line) {
    lines.push_back(line.line_number);
    ASSERT_EQ(line.fields.size(), 2u);  // the trailing comma adds no field
    values.push_back(line.as_double(1));
    EXPECT_EQ(line.column_name(1), "field 2 (value)");
  });
  EXPECT_EQ(lines, (std::vector<std::size_t>{3, 5}));
  EXPECT_EQ(values, (std::vector<double>{2.5, 4.0}));
}

TEST_F(TextTable, TimestampsMayCarryAZeroFraction) {
  write_text(dir_ / "t.csv", "1403715274312143104.0000000000,x\n17.000,x\n");
  std::vector<int64_t> t;
  for_each_line(dir_ / "t.csv", ',', [&](const TextLine& line) { t.push_back(line.as_timestamp_ns(0)); });
  EXPECT_EQ(t, (std::vector<int64_t>{1403715274312143104, 17}));
}

TEST_F(TextTable, TimestampsInSecondsAreAnErrorNamingTheLine) {
  // Seconds read as ns would be 1.4 s instead of 44 years: the fraction gives them away.
  write_text(dir_ / "s.csv", "#timestamp [ns],filename\n1403715273262142976,a.png\n1403715273.312143104,b.png\n");
  const std::string text = error_text(
      [&] { for_each_line(dir_ / "s.csv", ',', [&](const TextLine& line) { (void)line.as_timestamp_ns(0); }); });
  EXPECT_CONTAINS(text,
                  "s.csv:3: field 1 (timestamp [ns]) = '1403715273.312143104' has a fraction: timestamps must be "
                  "integer nanoseconds (in seconds? multiply by 1e9)");
}

TEST_F(TextTable, NegativeTimestampsAreAnError) {
  write_text(dir_ / "n.csv", "-5,x\n");
  EXPECT_CONTAINS(error_text([&] {
                    for_each_line(dir_ / "n.csv", ',', [&](const TextLine& line) { (void)line.as_timestamp_ns(0); });
                  }),
                  "n.csv:1: field 1 = '-5' is negative");
}

TEST_F(TextTable, AJumpOfYearsBetweenLinesIsMixedUnits) {
  // A first line in whole seconds keeps the order with the nanoseconds after it.
  write_text(dir_ / "m.csv", "1403715273,x\n1403715273312143104,x\n");
  const std::string text = error_text([&] {
    std::size_t previous_line = 0;
    int64_t previous = 0;
    for_each_line(dir_ / "m.csv", ',', [&](const TextLine& line) {
      const int64_t t = line.as_timestamp_ns(0);
      check_strictly_increasing(line, "frame", t, previous, previous_line);
      previous = t;
      previous_line = line.line_number;
    });
  });
  EXPECT_CONTAINS(text,
                  "m.csv:2: frame timestamp 1403715273312143104 is 1.4e+09 s after the previous one 1403715273 "
                  "(line 1): the lines mix time units");
}

TEST_F(TextTable, SpaceSeparatedFields) {
  write_text(dir_ / "k.txt", "P0: 1 2\t 3\n");
  for_each_line(dir_ / "k.txt", ' ', [&](const TextLine& line) {
    ASSERT_EQ(line.fields.size(), 4u);
    EXPECT_EQ(line.fields[0], "P0:");
    EXPECT_EQ(line.as_int64(3), 3);
  });
}

TEST_F(TextTable, BadNumberNamesFileLineFieldAndText) {
  write_text(dir_ / "b.csv", "1,2\n3,4e\n");
  const std::string text =
      error_text([&] { for_each_line(dir_ / "b.csv", ',', [&](const TextLine& line) { (void)line.as_double(1); }); });
  EXPECT_CONTAINS(text, "b.csv:2: field 2 = '4e' is not a finite number: '3,4e'");
}

TEST_F(TextTable, LongLinesAreShortenedInErrors) {
  write_text(dir_ / "long.csv", "x" + std::string(500, ',') + "\n");
  const std::string text =
      error_text([&] { for_each_line(dir_ / "long.csv", ',', [&](const TextLine& line) { (void)line.as_int64(0); }); });
  EXPECT_LT(text.size(), 300u);
  EXPECT_CONTAINS(text, "long.csv:1: field 1 = 'x' is not an integer");
}

TEST_F(TextTable, MissingFileIsNamed) {
  EXPECT_CONTAINS(error_text([&] { for_each_line(dir_ / "none.csv", ',', [](const TextLine&) {}); }),
                  "none.csv: file not found");
}

}  // namespace
}  // namespace vkvio::io
