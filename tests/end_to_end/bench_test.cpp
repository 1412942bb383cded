// SPDX-License-Identifier: BSD-3-Clause
// `vkvio bench` on a short render of the in-project simulator: the lite preset runs with every
// frontend, and a run that fails (here: a Vulkan device that does not exist) is reported while the
// other runs still make the table, bench.json and their run directories, and the exit status is 1.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "rig_render.hpp"
#include "run_command.hpp"
#include "test_data.hpp"

namespace vkvio {
namespace {

namespace fs = std::filesystem;

using test::run_capture;

TEST(Bench, AFailingRunIsReportedAndTheOthersStillMakeTheTable) {
  std::string why;
  const fs::path seq = test::render_rig("euroc", "0,3", 40, why);
  ASSERT_FALSE(seq.empty()) << why;
  const fs::path out = test::make_temp_dir("bench_failing_run");
  const std::string command = fmt::format(
      "'{}' bench '{}' --calib '{}' --config '{}' --frontends cpu,vulkan --lite --device no-such-gpu-anywhere "
      "--max-frames 40 --out '{}'",
      VKVIO_APP_PATH, seq.string(), (seq / "calib.json").string(),
      (fs::path(VKVIO_SOURCE_DIR) / "data" / "config" / "euroc.json").string(), out.string());
  const auto [status, output] = run_capture(command);
  EXPECT_EQ(status, 1) << output;
  const std::string name = seq.filename().string();
  EXPECT_NE(output.find("run " + name + "_vulkan failed"), std::string::npos) << output;
  EXPECT_NE(output.find("2 of 4 runs failed"), std::string::npos) << output;

  // The two CPU runs (default and lite preset) made their rows.
  std::ifstream in(out / "bench.json");
  ASSERT_TRUE(in.good()) << output;
  const auto j = nlohmann::json::parse(in);
  std::set<std::string> presets;
  for (const auto& row : j["rows"]) {
    EXPECT_EQ(row["frontend"], "cpu");
    presets.insert(row["preset"].get<std::string>());
  }
  EXPECT_EQ(j["rows"].size(), 2u);
  EXPECT_EQ(presets, (std::set<std::string>{"default", "lite"}));
  EXPECT_TRUE(fs::is_regular_file(out / (name + "_cpu_lite") / "summary.json"));
  const std::string failed = test::read_text_file(out / "failed.txt");
  EXPECT_NE(failed.find("_vulkan: "), std::string::npos) << failed;
  EXPECT_NE(failed.find("_vulkan_lite: "), std::string::npos) << failed;
  EXPECT_TRUE(fs::is_regular_file(out / "table.txt"));
  fs::remove_all(out);
}

}  // namespace
}  // namespace vkvio
