// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/eval/bench_table.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "test_data.hpp"

namespace vkvio::eval {
namespace {

RunSummary run(const std::string& dataset, const std::string& frontend, double fe_ms, double e2e_ms,
               const std::string& preset = "default") {
  RunSummary s;
  s.dataset = dataset;
  s.frontend = frontend;
  s.preset = preset;
  s.timing.frames = 100;
  s.timing.fps = 1000.0 / e2e_ms;
  s.timing.frontend_ms = {100, fe_ms, 0.1 * fe_ms, fe_ms, 1.5 * fe_ms, 0.5 * fe_ms, 2 * fe_ms};
  s.timing.backend_ms = {100, 1.0, 0.2, 1.0, 1.5, 0.5, 2.0};
  s.timing.e2e_ms = {100, e2e_ms, 0.5, e2e_ms, e2e_ms + 2.0, e2e_ms - 1.0, e2e_ms + 3.0};
  s.ate_rmse_m = 0.0523;
  return s;
}

TEST(BenchTable, SpeedupsAgainstTheCpuRunOfTheSameDatasetAndPreset) {
  const std::vector<RunSummary> runs{run("EMH02", "cpu", 5.45, 8.98), run("EMH02", "vulkan", 0.58, 3.49),
                                     run("TR2", "vulkan", 0.5, 1.82), run("TR2", "cpu", 2.42, 3.91),
                                     run("TR2", "vulkan", 0.25, 1.5, "lite")};
  const auto rows = make_bench_rows(runs);
  ASSERT_EQ(rows.size(), 5u);
  EXPECT_FALSE(rows[0].fe_speedup.has_value());  // the baseline itself
  EXPECT_NEAR(*rows[1].fe_speedup, 5.45 / 0.58, 1e-12);
  EXPECT_NEAR(*rows[1].e2e_speedup, 8.98 / 3.49, 1e-12);
  EXPECT_NEAR(*rows[2].fe_speedup, 2.42 / 0.5, 1e-12);   // baseline listed after it
  EXPECT_NEAR(*rows[4].fe_speedup, 2.42 / 0.25, 1e-12);  // no lite CPU run: the default one
}

TEST(BenchTable, NoCpuRunMeansNoSpeedup) {
  const auto rows = make_bench_rows({run("X", "vulkan", 1.0, 2.0)});
  EXPECT_FALSE(rows[0].fe_speedup.has_value());
  EXPECT_NE(format_bench_table(rows).find(" - "), std::string::npos);
}

TEST(BenchTable, TextAndMarkdownTablesCarryThePaperColumns) {
  const auto rows = make_bench_rows({run("EMH02", "cpu", 5.45, 8.98), run("EMH02", "vulkan", 0.58, 3.49)});
  const std::string text = format_bench_table(rows);
  EXPECT_NE(text.find("FE [ms]"), std::string::npos);
  EXPECT_NE(text.find("5.45 ± 0.55"), std::string::npos) << text;
  EXPECT_NE(text.find("9.4x"), std::string::npos) << text;   // 5.45 / 0.58
  EXPECT_NE(text.find("2.6x"), std::string::npos) << text;   // 8.98 / 3.49
  EXPECT_NE(text.find("10.98"), std::string::npos) << text;  // p99 of E2E
  EXPECT_NE(text.find("0.052"), std::string::npos) << text;
  // Every line has the same display width (columns line up).
  std::vector<std::size_t> widths;
  std::size_t start = 0;
  for (std::size_t nl; (nl = text.find('\n', start)) != std::string::npos; start = nl + 1) {
    std::size_t w = 0;
    for (std::size_t i = start; i < nl; ++i) w += (static_cast<unsigned char>(text[i]) & 0xC0) != 0x80 ? 1 : 0;
    widths.push_back(w);
  }
  ASSERT_EQ(widths.size(), 3u);
  EXPECT_EQ(widths[0], widths[1]);
  EXPECT_EQ(widths[1], widths[2]);
  const std::string md = format_bench_table(rows, TableStyle::Markdown);
  EXPECT_EQ(md.rfind("| Seq.", 0), 0u) << md;
  EXPECT_NE(md.find("|---"), std::string::npos) << md;
}

TEST(BenchTable, JsonAndFilesRoundTrip) {
  const auto dir = test::make_temp_dir("bench_table");
  const auto rows = make_bench_rows({run("EMH02", "cpu", 5.45, 8.98), run("EMH02", "vulkan", 0.58, 3.49)});
  write_bench_outputs(dir / "out", rows);
  std::ifstream in(dir / "out" / "bench.json");
  const auto j = nlohmann::json::parse(in);
  ASSERT_EQ(j["rows"].size(), 2u);
  EXPECT_TRUE(j["rows"][0]["fe_speedup"].is_null());
  EXPECT_NEAR(j["rows"][1]["fe_speedup"].get<double>(), 5.45 / 0.58, 1e-12);
  EXPECT_EQ(run_summary_from_json(j["rows"][1], "bench.json").frontend, "vulkan");
  EXPECT_TRUE(std::filesystem::file_size(dir / "out" / "table.txt") > 100);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace vkvio::eval
