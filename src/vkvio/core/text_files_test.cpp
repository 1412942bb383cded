// SPDX-License-Identifier: BSD-3-Clause
// The shared text-file primitives: content lines keep their file line numbers, cells are trimmed,
// and Basalt config errors name the file and the key.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "test_data.hpp"  // make_temp_dir
#include "vkvio/core/config_json.hpp"
#include "vkvio/core/error.hpp"
#include "vkvio/core/text_lines.hpp"

namespace vkvio {
namespace {

std::filesystem::path write_file(const std::string& name, const std::string& text) {
  const auto path = test::make_temp_dir("core_text_files_" + name) / name;  // one folder per file
  std::ofstream(path) << text;
  return path;
}

TEST(TextLines, ContentLinesSkipBlankAndCommentLinesButKeepTheirNumbers) {
  const auto path = write_file("lines.csv", "# header\n\n  1, 2 \r\n\t# indented comment\n3,,4\n");
  const std::vector<NumberedLine> lines = read_content_lines(path, "test file");
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0].text, "1, 2");
  EXPECT_EQ(lines[0].number, 3u);
  EXPECT_EQ(lines[1].number, 5u);
  EXPECT_EQ(split_commas(lines[0].text), (std::vector<std::string_view>{"1", "2"}));
  EXPECT_EQ(split_commas(lines[1].text), (std::vector<std::string_view>{"3", "", "4"}));
}

TEST(TextLines, MissingFileIsNamed) {
  try {
    (void)read_content_lines("/nonexistent/x.csv", "frames file");
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/x.csv: cannot open frames file");
  }
}

TEST(ConfigJson, ReadsValue0AndNamesBadKeys) {
  const auto path = write_file("config.json", R"({"value0": {"config.a": 3, "config.b": "x"}})");
  const nlohmann::json values = read_basalt_config_values(path, "test config");
  ASSERT_TRUE(values.contains("config.a"));
  const ConfigField a(path.string(), "config.a", values["config.a"]);
  EXPECT_EQ(a.as_int(), 3);
  EXPECT_DOUBLE_EQ(a.as_number(), 3.0);
  const ConfigField b(path.string(), "config.b", values["config.b"]);
  EXPECT_EQ(b.as_string(), "x");
  try {
    (void)b.as_int();
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), path.string() + ": value0.\"config.b\" = \"x\" must be an integer");
  }
}

TEST(ConfigJson, RejectsFilesWithoutValue0) {
  const auto path = write_file("flat.json", R"({"config.a": 3})");
  EXPECT_THROW((void)read_basalt_config_values(path, "test config"), Error);
  EXPECT_THROW((void)read_basalt_config_values(write_file("bad.json", "{"), "test config"), Error);
}

TEST(ConfigJson, ACalibrationIsRefusedNamingWhatItIs) {
  // On 9cb03b6 a calibration given as --config parsed as a config without known keys: the run
  // went on silently with the defaults.
  const auto path = write_file("calib.json", R"({"value0": {"T_imu_cam": [], "intrinsics": [], "resolution": []}})");
  try {
    (void)read_basalt_config_values(path, "test config");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), path.string() +
                                         ": this is a camera calibration (value0.intrinsics, "
                                         "value0.T_imu_cam), not a config of \"config.*\" keys: give it as --calib");
  }
  // A config that also carries other keys is still a config.
  EXPECT_NO_THROW((void)read_basalt_config_values(
      write_file("mixed.json", R"({"value0": {"config.optical_flow_levels": 3, "T_imu_cam": []}})"), "test config"));
}

TEST(ConfigJson, ValidationErrorsGetTheFileName) {
  try {
    validate_config_file("f.json", [] { throw Error("x must be > 0"); });
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "f.json: x must be > 0");
  }
  std::vector<std::string> warnings{"old"};
  report_config_warnings({"new"}, &warnings);
  EXPECT_EQ(warnings, (std::vector<std::string>{"old", "new"}));
}

}  // namespace
}  // namespace vkvio
