// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/io/dataset_summary.hpp"

#include <gtest/gtest.h>

#include "io_test_fixtures.hpp"
#include "test_data.hpp"

namespace vkvio::io {
namespace {

using namespace test_fixtures;

TEST(StreamStats, RateMedianAndGaps) {
  std::vector<int64_t> t;
  for (int64_t i = 0; i < 100; ++i) t.push_back(i * 10);
  t.push_back(t.back() + 26);   // a gap: 2.6 × median
  t.push_back(t.back() + 100);  // the largest
  t.push_back(t.back() + 25);   // exactly 2.5 × median: not a gap
  const StreamStats stats = stream_stats(t);
  EXPECT_EQ(stats.count, 103u);
  EXPECT_EQ(stats.median_interval_ns, 10);
  EXPECT_EQ(stats.num_gaps, 2u);
  EXPECT_EQ(stats.largest_gap_ns, 100);
  EXPECT_EQ(stats.largest_gap_start_t_ns, 990 + 26);
  EXPECT_DOUBLE_EQ(stats.rate_hz, 102.0 / (1e-9 * (990 + 26 + 100 + 25)));
}

TEST(StreamStats, EmptyAndSingle) {
  EXPECT_EQ(stream_stats({}).count, 0u);
  const StreamStats one = stream_stats({42});
  EXPECT_EQ(one.count, 1u);
  EXPECT_EQ(one.rate_hz, 0.0);
  EXPECT_EQ(one.span_ns(), 0);
}

// data/README.md: 12 frames at 20 Hz, IMU and ground truth from the first frame to 0.5 s after the last.
TEST(DatasetSummary, RealEurocMatchesTheReadme) {
  const auto reader = open_dataset(vkvio::test::real_euroc_dir());
  const DatasetSummary summary = summarize_dataset(*reader);
  EXPECT_EQ(summary.frames.count, 12u);
  EXPECT_NEAR(summary.frames.rate_hz, 20.0, 1e-3);
  EXPECT_NEAR(summary.imu.rate_hz, 200.0, 0.01);
  EXPECT_NEAR(1e-9 * static_cast<double>(summary.imu.span_ns()), 1.05, 0.003);
  EXPECT_EQ(summary.imu.num_gaps, 0u);
  EXPECT_EQ(summary.ground_truth.first_t_ns, summary.frames.first_t_ns);
  const std::string text = format_dataset_summary(summary);
  EXPECT_CONTAINS(text, "cam1        752x480");
  EXPECT_CONTAINS(text, "imu           211 samples");
  EXPECT_CONTAINS(text, "from +0.000 s to +1.050 s of the first frame");
}

// Drive 0001's layout and real timestamps (io_test_fixtures.hpp): the real images stay in ../shared.
TEST(DatasetSummary, KittiHasNoImuAndNoGroundTruth) {
  const fs::path root = vkvio::test::make_temp_dir("dataset_summary_kitti");
  write_kitti_drive_0001_layout(root);
  const auto reader = open_dataset(root);
  const std::string text = format_dataset_summary(summarize_dataset(*reader));
  fs::remove_all(root);
  EXPECT_CONTAINS(text, "frames        6");
  EXPECT_CONTAINS(text, "rate        9.701 Hz");
  EXPECT_CONTAINS(text, "imu           none");
  EXPECT_CONTAINS(text, "ground truth  none");
}

}  // namespace
}  // namespace vkvio::io
