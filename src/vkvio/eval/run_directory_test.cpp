// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/eval/run_directory.hpp"

#include <gtest/gtest.h>

#include "test_data.hpp"

namespace vkvio::eval {
namespace {

RunData sample_run(std::size_t n, int64_t gt_offset_ns) {
  RunData data;
  data.summary.dataset = "SYN";
  data.summary.frontend = "cpu";
  data.summary.pixels_per_frame = 100;
  for (std::size_t i = 0; i < n; ++i) {
    const auto t = static_cast<int64_t>(i) * 50'000'000;
    const SE3d T(SO3d::exp(Eigen::Vector3d(0, 0, 0.01 * i)), Eigen::Vector3d(0.1 * i, 0.02 * i * i, 0));
    data.trajectory.push_back({t, SE3d(SO3d(), Eigen::Vector3d(0, 0, 0.5)) * T});  // a constant world offset
    data.ground_truth.push_back({t + gt_offset_ns, T});
    FrameRecord f;
    f.t_ns = t;
    f.frontend_ms = 2.0;
    f.backend_ms = 1.0;
    f.e2e_ms = 3.0;
    data.frames.push_back(f);
  }
  data.wall_time_s = 0.1 * static_cast<double>(n);
  return data;
}

TEST(RunDirectory, WritesAllFilesAndEvaluates) {
  const auto dir = test::make_temp_dir("run_directory");
  const RunSummary s = write_run_directory(dir / "run", sample_run(30, 0));
  for (const char* f : {"trajectory.csv", "frames.csv", "groundtruth.csv", "summary.json"}) {
    EXPECT_TRUE(std::filesystem::is_regular_file(dir / "run" / f)) << f;
  }
  ASSERT_TRUE(s.ate_rmse_m.has_value());
  EXPECT_LT(*s.ate_rmse_m, 1e-9);  // the offset is rigid
  EXPECT_LT(*s.rte_rmse_m, 1e-9);
  EXPECT_DOUBLE_EQ(s.timing.fps, 10.0);
  const RunSummary r = read_run_summary(dir / "run" / "summary.json");
  EXPECT_EQ(r.dataset, "SYN");
  EXPECT_EQ(r.accuracy["n"], 29);
  EXPECT_EQ(io::read_trajectory(dir / "run" / "trajectory.csv").poses.size(), 30u);
  std::filesystem::remove_all(dir);
}

TEST(RunDirectory, KeepsTimingsWhenTheTrajectoryCannotBeEvaluated) {
  const auto dir = test::make_temp_dir("run_directory_noeval");
  const RunSummary s = write_run_directory(dir, sample_run(10, 1'000'000'000'000LL));  // GT on another clock
  EXPECT_FALSE(s.ate_rmse_m.has_value());
  EXPECT_NE(s.accuracy["error"].get<std::string>().find("only 0 of 10"), std::string::npos);
  EXPECT_DOUBLE_EQ(read_run_summary(dir / "summary.json").timing.frontend_ms.mean, 2.0);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace vkvio::eval
