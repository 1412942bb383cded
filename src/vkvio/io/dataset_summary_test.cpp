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

TEST(DatasetSummary, RealEurocMatchesTheReadme) {
  VKVIO_REQUIRE_SHARED_DATA();
  const auto reader = open_dataset(vkvio::test::shared_data_dir() / "euroc_v101_first95");
  const DatasetSummary summary = summarize_dataset(*reader);
  EXPECT_EQ(summary.frames.count, 95u);
  EXPECT_NEAR(summary.frames.rate_hz, 20.0, 1e-3);
  EXPECT_NEAR(summary.imu.rate_hz, 200.0, 0.01);
  EXPECT_NEAR(1e-9 * static_cast<double>(summary.imu.span_ns()), 145.6, 0.01);
  EXPECT_EQ(summary.imu.num_gaps, 0u);
  EXPECT_NEAR(1e-9 * static_cast<double>(summary.ground_truth.first_t_ns - summary.frames.first_t_ns), 1.05, 1e-6);
  const std::string text = format_dataset_summary(summary);
  EXPECT_CONTAINS(text, "cam1        752x480");
  EXPECT_CONTAINS(text, "imu           29120 samples");
  EXPECT_CONTAINS(text, "from +1.050 s to +144.550 s of the first frame");
}

TEST(DatasetSummary, RealKittiHasNoImuAndNoGroundTruth) {
  VKVIO_REQUIRE_SHARED_DATA();
  const auto reader = open_dataset(vkvio::test::shared_data_dir() / "kitti_raw_0001");
  const std::string text = format_dataset_summary(summarize_dataset(*reader));
  EXPECT_CONTAINS(text, "frames        108");
  EXPECT_CONTAINS(text, "rate        9.695 Hz");
  EXPECT_CONTAINS(text, "imu           none");
  EXPECT_CONTAINS(text, "ground truth  none");
}

}  // namespace
}  // namespace vkvio::io
