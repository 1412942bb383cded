// SPDX-License-Identifier: BSD-3-Clause
// bench/compare_basalt.sh on a short render (4 s of MH_04, CPU frontend): vkvio bench, then the
// prebuilt upstream Basalt of ../shared/tools/basalt, one table. Checks that the table has every
// row for both systems, that both ATEs come from the same evaluation (ours: the vkvio figure equals
// the run's own summary.json, the ratio is the quotient), and that bad arguments fail with a
// message. Skips when ../shared/tools/basalt is absent.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "rig_render.hpp"
#include "run_command.hpp"
#include "test_data.hpp"

namespace vkvio {
namespace {

namespace fs = std::filesystem;

using test::run_capture;

fs::path basalt_dir() { return test::shared_dir() / "tools" / "basalt"; }
fs::path script() { return fs::path(VKVIO_SOURCE_DIR) / "bench" / "compare_basalt.sh"; }

TEST(CompareBasalt, OneTableWithBothSystemsAndTheRatios) {
  if (!fs::exists(basalt_dir() / "run.sh")) {
    GTEST_SKIP() << "needs the prebuilt Basalt: " << basalt_dir() << " not found (set VKVIO_SHARED_DIR)";
  }
  std::string why;
  const fs::path seq = test::render_rig("euroc_mh04", "16,20", 80, why);
  ASSERT_FALSE(seq.empty()) << why;
  const fs::path out = test::make_temp_dir("compare_basalt");
  const std::string command =
      fmt::format("bash '{}' '{}' --vkvio '{}' --basalt '{}' --frontends cpu --threads 2 --no-gpu-clock --out '{}'",
                  script().string(), seq.string(), VKVIO_APP_PATH, basalt_dir().string(), out.string());
  const auto [status, output] = run_capture(command);
  ASSERT_EQ(status, 0) << output;
  for (const char* row : {"FE [ms]", "BE [ms]", "E2E [ms]", "FPS", "ATE [m]", "RTE [m]"}) {
    EXPECT_NE(output.find(std::string("\n") + row), std::string::npos) << row << "\n" << output;
  }
  EXPECT_NE(output.find("vkvio cpu"), std::string::npos) << output;
  EXPECT_NE(output.find("Basalt 2t"), std::string::npos) << output;
  EXPECT_EQ(test::read_text_file(out / "table.txt"),
            output.substr(output.find("compare_basalt " + seq.filename().string())));

  std::ifstream in(out / "compare.json");
  ASSERT_TRUE(in.good()) << output;
  const auto j = nlohmann::json::parse(in);
  const auto& basalt = j["basalt"];
  ASSERT_EQ(j["vkvio"].size(), 1u);
  const auto& ours = j["vkvio"][0];
  // Both systems ran every one of the 80 frames, with sensible figures.
  EXPECT_EQ(basalt["frames"].get<int>(), 80);
  EXPECT_EQ(ours["frames"].get<int>(), 80);
  for (const char* key : {"fe_ms", "be_ms", "e2e_ms", "fps"}) {
    EXPECT_GT(basalt[key].get<double>(), 0.0) << key;
    EXPECT_GT(ours[key].get<double>(), 0.0) << key;
  }
  EXPECT_NEAR(basalt["e2e_ms"].get<double>(), basalt["fe_ms"].get<double>() + basalt["be_ms"].get<double>(), 1e-9);
  // 4 s from a standstill: both track within centimetres (a broken alignment or association gives metres).
  const double ate_basalt = basalt["ate_m"].get<double>();
  const double ate_ours = ours["ate_m"].get<double>();
  EXPECT_GT(ate_basalt, 0.0);
  EXPECT_LT(ate_basalt, 0.05);
  EXPECT_GT(ate_ours, 0.0);
  EXPECT_LT(ate_ours, 0.05);
  EXPECT_NEAR(ours["ratios"]["ate_m"].get<double>(), ate_ours / ate_basalt, 1e-12);
  EXPECT_NEAR(ours["ratios"]["be_ms"].get<double>(), basalt["be_ms"].get<double>() / ours["be_ms"].get<double>(),
              1e-12);
  // Our ATE is `vkvio eval`'s: the same figure the run wrote itself.
  std::ifstream summary_in(out / "vkvio_sync_cpu" / (seq.filename().string() + "_cpu") / "summary.json");
  ASSERT_TRUE(summary_in.good());
  EXPECT_NEAR(nlohmann::json::parse(summary_in)["ate_rmse_m"].get<double>(), ate_ours, 1e-9);
  EXPECT_TRUE(fs::is_regular_file(out / "basalt" / "trajectory.txt"));
  fs::remove_all(out);
}

TEST(CompareBasalt, BadArgumentsFailWithAMessage) {
  const fs::path out = test::make_temp_dir("compare_basalt_args");
  {
    const auto [status, output] =
        run_capture(fmt::format("bash '{}' '{}' --vkvio '{}' --out '{}'", script().string(),
                                (out / "no_such_sequence").string(), VKVIO_APP_PATH, out.string()));
    EXPECT_EQ(status, 2) << output;
    EXPECT_NE(output.find("no_such_sequence: no mav0/ folder"), std::string::npos) << output;
  }
  {
    fs::create_directories(out / "seq" / "mav0");
    const auto [status, output] =
        run_capture(fmt::format("bash '{}' '{}' --vkvio '{}' --basalt '{}' --out '{}'", script().string(),
                                (out / "seq").string(), VKVIO_APP_PATH, (out / "no_basalt").string(), out.string()));
    EXPECT_EQ(status, 2) << output;
    EXPECT_NE(output.find("state_groundtruth_estimate0/data.csv: missing"), std::string::npos) << output;
  }
  {
    const auto [status, output] = run_capture(fmt::format("bash '{}' --frobnicate", script().string()));
    EXPECT_EQ(status, 2) << output;
    EXPECT_NE(output.find("unknown option --frobnicate"), std::string::npos) << output;
  }
  {
    const auto [status, output] = run_capture(fmt::format("bash '{}' '{}' --modes sync,warm --out '{}'",
                                                          script().string(), (out / "seq").string(), out.string()));
    EXPECT_EQ(status, 2) << output;
    EXPECT_NE(output.find("'warm' is not sync, threaded, waited, kwsync or kwthreaded"), std::string::npos) << output;
  }
  fs::remove_all(out);
}

}  // namespace
}  // namespace vkvio
