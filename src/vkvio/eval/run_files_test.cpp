// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/eval/run_files.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>

#include "test_data.hpp"
#include "vkvio/core/error.hpp"

namespace vkvio::eval {
namespace {

class RunFiles : public ::testing::Test {
 protected:
  std::filesystem::path dir_ = test::make_temp_dir("run_files");
  void TearDown() override { std::filesystem::remove_all(dir_); }
};

std::vector<FrameRecord> sample_frames() {
  std::vector<FrameRecord> frames;
  for (int i = 0; i < 10; ++i) {
    FrameRecord f;
    f.t_ns = 1'000'000'000LL + i * 50'000'000LL;
    f.pyramid_ms = 0.25 + 0.01 * i;
    f.tracking_ms = 1.0;
    f.detection_ms = i == 3 ? std::numeric_limits<double>::quiet_NaN() : 2.0;
    f.matching_ms = 0.5;
    f.frontend_ms = 4.0 + i;
    f.backend_ms = 2.0;
    f.e2e_ms = 6.0 + i;
    f.tracked_points = 100 + i;
    f.landmarks = 300;
    f.keyframe = i % 2 == 0;
    frames.push_back(f);
  }
  return frames;
}

TEST_F(RunFiles, FramesCsvRoundTripsAndKeepsTheHeader) {
  const auto frames = sample_frames();
  write_frames_csv(dir_ / "frames.csv", frames);
  std::ifstream in(dir_ / "frames.csv");
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header,
            "t_ns,pyramid_ms,tracking_ms,detection_ms,matching_ms,frontend_ms,backend_ms,e2e_ms,tracked_points,"
            "landmarks,keyframe,state");
  const auto read = read_frames_csv(dir_ / "frames.csv");
  ASSERT_EQ(read.size(), frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    EXPECT_EQ(read[i].t_ns, frames[i].t_ns);
    EXPECT_NEAR(read[i].pyramid_ms, frames[i].pyramid_ms, 1e-6);  // 6 decimals = 1 ns
    EXPECT_EQ(read[i].tracked_points, frames[i].tracked_points);
    EXPECT_EQ(read[i].keyframe, frames[i].keyframe);
  }
  EXPECT_TRUE(std::isnan(read[3].detection_ms));
}

TEST_F(RunFiles, FramesCsvKeepsTheStateAndReadsTheLayoutBeforeIt) {
  auto frames = sample_frames();
  frames[2].state = "lost";
  frames[4].state = "degraded";
  write_frames_csv(dir_ / "frames.csv", frames);
  const auto read = read_frames_csv(dir_ / "frames.csv");
  ASSERT_EQ(read.size(), frames.size());
  EXPECT_EQ(read[2].state, "lost");
  EXPECT_EQ(read[4].state, "degraded");
  // A run directory written before the state column: 11 columns, no state.
  std::ofstream(dir_ / "old.csv")
      << "t_ns,pyramid_ms,tracking_ms,detection_ms,matching_ms,frontend_ms,backend_ms,e2e_ms,"
         "tracked_points,landmarks,keyframe\n1,0.1,0.2,0.3,0.4,1,1,1,3,4,0\n";
  const auto old = read_frames_csv(dir_ / "old.csv");
  ASSERT_EQ(old.size(), 1u);
  EXPECT_EQ(old[0].landmarks, 4);
  EXPECT_EQ(old[0].state, "");
}

TEST_F(RunFiles, SummarizeTimingFollowsThePaperDefinitions) {
  const RunTiming t = summarize_timing(sample_frames(), 0.5);
  EXPECT_EQ(t.frames, 10u);
  EXPECT_DOUBLE_EQ(t.fps, 20.0);  // frames / wall time
  EXPECT_DOUBLE_EQ(t.frontend_ms.mean, 8.5);
  EXPECT_DOUBLE_EQ(t.e2e_ms.max, 15.0);
  EXPECT_EQ(t.detection_ms.count, 9u);  // the NaN frame is left out
}

TEST_F(RunFiles, SummaryJsonRoundTrips) {
  RunSummary s;
  s.dataset = "V1_01";
  s.frontend = "vulkan";
  s.preset = "lite";
  s.device = "lavapipe";
  s.pixels_per_frame = 2 * 752 * 480;
  s.timing = summarize_timing(sample_frames(), 0.5);
  s.ate_rmse_m = 0.05;
  write_run_summary(dir_ / "summary.json", s);
  const RunSummary r = read_run_summary(dir_ / "summary.json");
  EXPECT_EQ(r.dataset, "V1_01");
  EXPECT_EQ(r.frontend, "vulkan");
  EXPECT_EQ(r.preset, "lite");
  EXPECT_EQ(r.pixels_per_frame, 721920);
  EXPECT_DOUBLE_EQ(r.timing.fps, 20.0);
  EXPECT_DOUBLE_EQ(r.timing.frontend_ms.mean, 8.5);
  EXPECT_DOUBLE_EQ(*r.ate_rmse_m, 0.05);
  EXPECT_FALSE(r.rte_rmse_m.has_value());
}

TEST_F(RunFiles, BadInputsNameFileLineAndColumn) {
  std::ofstream(dir_ / "bad.csv") << frames_csv_header() << "\n1,0.1,0.2,x,0.4,1,1,1,3,4,0\n";
  try {
    (void)read_frames_csv(dir_ / "bad.csv");
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.csv:2: column 'detection_ms' = 'x' is not a number"), std::string::npos)
        << e.what();
  }
  std::ofstream(dir_ / "short.csv") << "1,2,3\n";
  EXPECT_THROW((void)read_frames_csv(dir_ / "short.csv"), Error);
  std::ofstream(dir_ / "summary.json") << "{\"dataset\": 3}";
  EXPECT_THROW((void)read_run_summary(dir_ / "summary.json"), Error);
  std::ofstream(dir_ / "broken.json") << "{";
  EXPECT_THROW((void)read_run_summary(dir_ / "broken.json"), Error);
}

}  // namespace
}  // namespace vkvio::eval
