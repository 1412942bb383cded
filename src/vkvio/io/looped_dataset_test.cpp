// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/io/looped_dataset.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "io_test_fixtures.hpp"
#include "test_data.hpp"

namespace vkvio::io {
namespace {

using namespace test_fixtures;

class LoopedDatasetTest : public ::testing::Test {
 protected:
  fs::path root_ = vkvio::test::make_temp_dir("looped_dataset");
  void SetUp() override { write_asl_dataset(root_); }  // 5 frames at 20 Hz, IMU at 200 Hz, ground truth
  void TearDown() override { fs::remove_all(root_); }
};

template <typename Sample>
bool strictly_increasing(const std::vector<Sample>& samples) {
  for (std::size_t i = 1; i < samples.size(); ++i) {
    if (samples[i].t_ns <= samples[i - 1].t_ns) return false;
  }
  return true;
}

TEST_F(LoopedDatasetTest, LapsRepeatTheFramesShiftedByTheSpanPlusOneInterval) {
  const LoopedDataset looped(open_dataset(root_), 3);
  EXPECT_EQ(looped.lap_period_ns(), 5 * kFramePeriodNs);
  ASSERT_EQ(looped.frame_timestamps_ns().size(), 15u);
  EXPECT_EQ(looped.info().num_frames, 15u);
  for (std::size_t i = 0; i < 15; ++i) EXPECT_EQ(looped.frame_timestamps_ns()[i], frame_t_ns(i)) << i;

  const auto inner = open_dataset(root_);
  const FrameSet frame = looped.load_frame(7);
  const FrameSet original = inner->load_frame(2);
  EXPECT_EQ(frame.t_ns, frame_t_ns(7));
  EXPECT_EQ(frame.frame_index, 7u);
  ASSERT_EQ(frame.images.size(), original.images.size());
  EXPECT_TRUE(std::ranges::equal(frame.images[1].pixels(), original.images[1].pixels()));
  EXPECT_EQ(looped.image_path(7, 1), inner->image_path(2, 1));
}

TEST_F(LoopedDatasetTest, ImuAndGroundTruthRepeatAndKeepIncreasingAcrossTheSeams) {
  const auto inner = open_dataset(root_);
  const LoopedDataset looped(open_dataset(root_), 4);
  ASSERT_EQ(looped.imu().size(), 4 * inner->imu().size());
  ASSERT_EQ(looped.ground_truth().size(), 4 * inner->ground_truth().size());
  EXPECT_TRUE(strictly_increasing(looped.imu()));
  EXPECT_TRUE(strictly_increasing(looped.ground_truth()));
  const std::size_t n_imu = inner->imu().size();
  const ImuSample& lap3 = looped.imu()[3 * n_imu + 4];
  EXPECT_EQ(lap3.t_ns, inner->imu()[4].t_ns + 3 * looped.lap_period_ns());
  EXPECT_EQ(lap3.gyro_rad_s, inner->imu()[4].gyro_rad_s);
  const std::size_t n_gt = inner->ground_truth().size();
  EXPECT_EQ(looped.ground_truth()[2 * n_gt + 3].T_world_imu.translation(),
            inner->ground_truth()[3].T_world_imu.translation());
}

TEST_F(LoopedDatasetTest, SamplesBeyondOneLapAreLeftOut) {
  // An IMU and ground truth that run on past the frames (as EuRoC's whole-sequence files beside a
  // cut of the images) must not overlap the next lap.
  std::string imu = "#t,wx,wy,wz,ax,ay,az\n";
  for (int64_t t = kFirstFrameNs - 20'000'000; t <= kFirstFrameNs + 2'000'000'000; t += kImuPeriodNs) {
    imu += fmt::format("{},0,0,0,0,0,9.81\n", t);
  }
  write_text(root_ / "mav0" / "imu0" / "data.csv", imu);
  const LoopedDataset looped(open_dataset(root_), 2);
  EXPECT_TRUE(strictly_increasing(looped.imu()));
  // Lap 0: 4 samples before the first frame and 50 in the 250 ms period; lap 1: the period's 50.
  EXPECT_EQ(looped.imu().size(), 4u + 50u + 50u);
  EXPECT_EQ(looped.imu().back().t_ns, kFirstFrameNs + 2 * looped.lap_period_ns() - kImuPeriodNs);
}

TEST_F(LoopedDatasetTest, LapOfATime) {
  const LoopedDataset looped(open_dataset(root_), 3);
  EXPECT_EQ(looped.lap_of(frame_t_ns(0) - 1), 0u);
  EXPECT_EQ(looped.lap_of(frame_t_ns(4)), 0u);
  EXPECT_EQ(looped.lap_of(frame_t_ns(5)), 1u);
  EXPECT_EQ(looped.lap_of(frame_t_ns(14)), 2u);
  EXPECT_EQ(looped.lap_of(frame_t_ns(40)), 2u);
}

TEST_F(LoopedDatasetTest, ZeroLapsAndSingleFrameDatasetsAreRejected) {
  EXPECT_CONTAINS(error_text([&] { (void)LoopedDataset(open_dataset(root_), 0); }), "at least 1 lap");
  const fs::path one = vkvio::test::make_temp_dir("looped_dataset_one");
  write_asl_dataset(one, {.num_frames = 1});
  EXPECT_CONTAINS(error_text([&] { (void)LoopedDataset(open_dataset(one), 2); }), "at least 2 frames");
  fs::remove_all(one);
}

}  // namespace
}  // namespace vkvio::io
