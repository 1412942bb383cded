// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/io/kitti_dataset_reader.hpp"

#include <gtest/gtest.h>

#include "io_test_fixtures.hpp"
#include "test_data.hpp"
#include "vkvio/io/text_table.hpp"

namespace vkvio::io {
namespace {

using namespace test_fixtures;

std::string raw_time_line(int frame) {
  return fmt::format("2011-09-26 13:02:{:02}.{:09}\n", 25 + frame / 10, (frame % 10) * 100'000'000);
}

/// image_00/ and image_01/ with `frames` 8×6 PNGs, either in data/ (the raw layout) or directly.
void write_kitti_raw(const fs::path& root, int frames, bool data_subfolder = true) {
  std::string times;
  for (int frame = 0; frame < frames; ++frame) times += raw_time_line(frame);
  for (const char* camera : {"image_00", "image_01"}) {
    const fs::path dir = data_subfolder ? root / camera / "data" : root / camera;
    fs::create_directories(dir);
    write_text(root / camera / "timestamps.txt", times);
    for (int frame = 0; frame < frames; ++frame) {
      write_png(dir / fmt::format("{:010}.png", frame), fixture_image(8, 6, static_cast<std::size_t>(frame), 0));
    }
  }
}

void write_kitti_odometry(const fs::path& root, int frames) {
  std::string times;
  for (int frame = 0; frame < frames; ++frame) times += fmt::format("{:e}\n", 0.1036 * frame);
  write_text(root / "times.txt", times);
  for (const char* camera : {"image_0", "image_1"}) {
    fs::create_directories(root / camera);
    for (int frame = 0; frame < frames; ++frame) {
      write_png(root / camera / fmt::format("{:06}.png", frame),
                fixture_image(10, 4, static_cast<std::size_t>(frame), 1));
    }
  }
}

class KittiReader : public ::testing::Test {
 protected:
  fs::path root_ = vkvio::test::make_temp_dir("kitti_reader");
  void TearDown() override { fs::remove_all(root_); }
  std::string open_error() {
    return error_text([&] { (void)open_dataset(root_); });
  }
};

TEST(KittiClockTime, ParsesAsUtcNanoseconds) {
  int64_t t_ns = 0;
  ASSERT_TRUE(parse_kitti_clock_time("2011-09-26 13:02:25.967790592", t_ns));
  EXPECT_EQ(t_ns, 1317042145967790592);  // as in kitti_raw_0001/times_ns_derived.csv
  ASSERT_TRUE(parse_kitti_clock_time("1970-01-01 00:00:01.5", t_ns));
  EXPECT_EQ(t_ns, 1'500'000'000);
  ASSERT_TRUE(parse_kitti_clock_time("2000-03-01 00:00:00", t_ns));  // leap year, no fraction
  EXPECT_EQ(t_ns, 951868800'000'000'000);
  EXPECT_FALSE(parse_kitti_clock_time("2011-02-30 13:02:25.5", t_ns));
  EXPECT_FALSE(parse_kitti_clock_time("2011-09-26T13:02:25.5", t_ns));
  EXPECT_FALSE(parse_kitti_clock_time("2011-09-26 13:02:25.", t_ns));
  EXPECT_FALSE(parse_kitti_clock_time("2011-09-26 13:02:25.1234567890", t_ns));
}

TEST_F(KittiReader, RawLayoutWithDataSubfolders) {
  write_kitti_raw(root_, 12);
  const auto reader = open_dataset(root_);
  EXPECT_EQ(reader->info().format, DatasetFormat::KittiRaw);
  EXPECT_EQ(reader->info().num_frames, 12u);
  EXPECT_EQ(reader->info().camera_names[1], "image_01");
  EXPECT_EQ(reader->info().resolution[0], Eigen::Vector2i(8, 6));
  EXPECT_EQ(reader->frame_timestamps_ns()[11] - reader->frame_timestamps_ns()[0], 1'100'000'000);
  EXPECT_TRUE(reader->imu().empty());
  EXPECT_TRUE(reader->ground_truth().empty());
  const FrameSet frame = reader->load_frame(7);
  EXPECT_EQ(frame.images[1](0, 0), fixture_image(8, 6, 7, 0)(0, 0) << 8);
}

TEST_F(KittiReader, RawLayoutWithoutDataSubfolders) {
  write_kitti_raw(root_, 3, false);
  EXPECT_EQ(open_dataset(root_)->info().num_frames, 3u);
}

TEST_F(KittiReader, OdometryLayout) {
  write_kitti_odometry(root_, 4);
  const auto reader = open_dataset(root_);
  EXPECT_EQ(reader->info().format, DatasetFormat::KittiOdometry);
  EXPECT_EQ(reader->info().num_frames, 4u);
  EXPECT_EQ(reader->frame_timestamps_ns()[3], 310'800'000);
  EXPECT_EQ(reader->info().resolution[1], Eigen::Vector2i(10, 4));
}

TEST_F(KittiReader, FrameMissingInTheRightCameraIsDropped) {
  write_kitti_raw(root_, 5);
  fs::remove(root_ / "image_01" / "data" / "0000000002.png");
  const auto reader = open_dataset(root_);
  EXPECT_EQ(reader->info().num_frames, 4u);
  EXPECT_EQ(reader->info().num_dropped_frames, 1u);
  EXPECT_EQ(reader->info().first_dropped_image.filename(), "0000000002.png");
  EXPECT_EQ(reader->frame_timestamps_ns()[2] - reader->frame_timestamps_ns()[0], 300'000'000);  // frame 3's time
}

TEST_F(KittiReader, BadTimestampLineNamesFileAndLine) {
  write_kitti_raw(root_, 3);
  write_text(root_ / "image_00" / "timestamps.txt", raw_time_line(0) + "2011-09-26 13:02:xx.5\n" + raw_time_line(2));
  const std::string text = open_error();
  EXPECT_CONTAINS(text, "image_00/timestamps.txt:2: expected a time 'YYYY-MM-DD hh:mm:ss.fffffffff'");
  EXPECT_CONTAINS(text, "'2011-09-26 13:02:xx.5'");
}

TEST_F(KittiReader, NonMonotonicTimesAreRejected) {
  write_kitti_odometry(root_, 3);
  write_text(root_ / "times.txt", "0.0\n0.2\n0.1\n");
  EXPECT_CONTAINS(open_error(), "times.txt:3: frame timestamp 100000000 is before the previous one 200000000");
  write_text(root_ / "times.txt", "0.0\n0.0\n0.1\n");
  EXPECT_CONTAINS(open_error(), "times.txt:2: duplicate frame timestamp 0");
}

TEST_F(KittiReader, ImageWithoutTimestampIsNamed) {
  write_kitti_odometry(root_, 3);
  write_text(root_ / "times.txt", "0.0\n0.1\n");
  EXPECT_CONTAINS(open_error(), "image_0/000002.png: frame 2 has no timestamp");
}

TEST_F(KittiReader, ImageNameThatIsNotAFrameNumberIsNamed) {
  write_kitti_odometry(root_, 2);
  write_png(root_ / "image_0" / "left.png", fixture_image(10, 4, 0, 0));
  EXPECT_CONTAINS(open_error(), "image_0/left.png: file name is not a frame number");
}

TEST_F(KittiReader, MissingRightCameraFolderIsNamed) {
  write_kitti_raw(root_, 2);
  fs::remove_all(root_ / "image_01");
  EXPECT_CONTAINS(open_error(), "image_01: camera folder not found (KITTI raw layout)");
}

TEST_F(KittiReader, ImageSizeChangeIsNamed) {
  write_kitti_raw(root_, 3);
  write_png(root_ / "image_00" / "data" / "0000000001.png", fixture_image(8, 7, 1, 0));
  const auto reader = open_dataset(root_);
  EXPECT_CONTAINS(error_text([&] { (void)reader->load_frame(1); }),
                  "image_00/data/0000000001.png: image is 8x7 but the first frame of image_00 is 8x6");
}

// Drive 0001's layout and real timestamps (synthetic 1242x375 images: the real ones stay in ../shared).
TEST_F(KittiReader, RealDrive0001LayoutAndTimestamps) {
  write_kitti_drive_0001_layout(root_);
  const auto reader = open_dataset(root_);
  const DatasetInfo& info = reader->info();
  EXPECT_EQ(info.format, DatasetFormat::KittiRaw);
  EXPECT_EQ(info.num_cameras, 2u);
  EXPECT_EQ(info.num_frames, kKitti0001Times00.size());
  EXPECT_EQ(info.resolution[0], Eigen::Vector2i(1242, 375));
  EXPECT_EQ(info.resolution[1], Eigen::Vector2i(1242, 375));
  EXPECT_TRUE(reader->imu().empty());
  EXPECT_TRUE(reader->ground_truth().empty());
  // image_00's times (image_01's differ by up to 0.9 ms) agree with the independently derived ns.
  EXPECT_EQ(reader->frame_timestamps_ns(),
            std::vector<int64_t>(kKitti0001Times00Ns.begin(), kKitti0001Times00Ns.end()));
  const auto& t = reader->frame_timestamps_ns();
  const double rate_hz = 5.0 / (1e-9 * static_cast<double>(t.back() - t.front()));
  EXPECT_NEAR(rate_hz, 9.7, 0.05);
  const FrameSet frame = reader->load_frame(5);
  EXPECT_EQ(frame.images[0].width(), 1242);
  EXPECT_EQ(frame.images[1].height(), 375);
  EXPECT_EQ(frame.images[1](7, 3), fixture_image(1242, 375, 5, 1)(7, 3) << 8);
}

}  // namespace
}  // namespace vkvio::io
