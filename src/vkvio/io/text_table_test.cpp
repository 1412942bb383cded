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
  write_text(dir_ / "t.csv", "1403715274312143104.0000000000,x\n17.5,x\n17.49,x\n");
  std::vector<int64_t> t;
  for_each_line(dir_ / "t.csv", ',', [&](const TextLine& line) { t.push_back(line.as_timestamp_ns(0)); });
  EXPECT_EQ(t, (std::vector<int64_t>{1403715274312143104, 18, 17}));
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
