// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/io/asl_dataset_reader.hpp"

#include <gtest/gtest.h>

#include "io_test_fixtures.hpp"
#include "test_data.hpp"
#include "vkvio/io/dataset_checks.hpp"
#include "vkvio/io/dataset_reader.hpp"
#include "vkvio/io/png_io.hpp"

namespace vkvio::io {
namespace {

using namespace test_fixtures;

class AslReader : public ::testing::Test {
 protected:
  fs::path root_ = vkvio::test::make_temp_dir("asl_reader");
  fs::path mav0_ = root_ / "mav0";
  void TearDown() override { fs::remove_all(root_); }
  std::string open_error() {
    return error_text([&] { (void)open_dataset(root_); });
  }
};

TEST_F(AslReader, ReadsFramesImuAndGroundTruth) {
  write_asl_dataset(root_);
  const auto reader = open_dataset(root_);
  const DatasetInfo& info = reader->info();
  EXPECT_EQ(info.format, DatasetFormat::Euroc);
  EXPECT_EQ(info.num_cameras, 2u);
  EXPECT_EQ(info.num_frames, 5u);
  EXPECT_EQ(info.num_dropped_frames, 0u);
  ASSERT_EQ(info.resolution.size(), 2u);
  EXPECT_EQ(info.resolution[1], Eigen::Vector2i(16, 12));
  ASSERT_EQ(reader->frame_timestamps_ns().size(), 5u);
  EXPECT_EQ(reader->frame_timestamps_ns()[3], frame_t_ns(3));
  EXPECT_EQ(reader->imu().size(), 41u);  // 200 Hz over 4 frame periods of 50 ms, both ends included
  EXPECT_DOUBLE_EQ(reader->imu()[7].gyro_rad_s.y(), 0.2);
  EXPECT_DOUBLE_EQ(reader->imu()[7].accel_m_s2.z(), 9.81);
  ASSERT_EQ(reader->ground_truth().size(), 5u);
  EXPECT_EQ(info.ground_truth_columns, 8u);
  EXPECT_NEAR(reader->ground_truth()[2].T_world_imu.translation().x(), 0.2, 1e-12);

  const FrameSet frame = reader->load_frame(2);
  EXPECT_EQ(frame.t_ns, frame_t_ns(2));
  EXPECT_EQ(frame.frame_index, 2u);
  ASSERT_EQ(frame.num_cameras(), 2u);
  EXPECT_EQ(frame.images[1](3, 0), fixture_image(16, 12, 2, 1)(3, 0) << 8);
}

TEST_F(AslReader, AcceptsTheMav0FolderItself) {
  write_asl_dataset(root_);
  EXPECT_EQ(open_dataset(mav0_)->info().num_frames, 5u);
  EXPECT_EQ(open_dataset(fs::path(mav0_.string() + "/"))->info().num_frames, 5u);
}

TEST_F(AslReader, SkipsFramesWithAMissingImageAndCountsThem) {
  write_asl_dataset(root_);
  const fs::path missing = mav0_ / "cam1" / "data" / fmt::format("{}.png", frame_t_ns(1));
  fs::remove(missing);
  const auto reader = open_dataset(root_);
  EXPECT_EQ(reader->info().num_frames, 4u);
  EXPECT_EQ(reader->info().num_dropped_frames, 1u);
  EXPECT_EQ(reader->info().first_dropped_image, missing);
  EXPECT_EQ(reader->frame_timestamps_ns()[1], frame_t_ns(2));
  EXPECT_EQ(reader->load_frame(1).t_ns, frame_t_ns(2));
}

TEST_F(AslReader, TumViSixteenBitImagesAreCopiedAndMocapIsGroundTruth) {
  write_asl_dataset(
      root_,
      {.num_frames = 3, .num_cameras = 2, .width = 16, .height = 12, .imu = true, .ground_truth_folder = "mocap0"});
  Image16 deep(16, 12, 0);
  for (int x = 0; x < 16; ++x) deep(x, 5) = static_cast<uint16_t>(4097 * x + 3);
  write_png_u16(mav0_ / "cam0" / "data" / fmt::format("{}.png", frame_t_ns(1)), deep);
  const auto reader = open_dataset(root_);
  EXPECT_EQ(reader->info().format, DatasetFormat::TumVi);
  EXPECT_EQ(reader->info().ground_truth_path, mav0_ / "mocap0" / "data.csv");
  EXPECT_EQ(reader->ground_truth().size(), 3u);
  EXPECT_EQ(reader->load_frame(1).images[0], deep);
}

TEST_F(AslReader, MonadoSlamLayoutWithFourCamerasAndGtFolder) {
  write_asl_dataset(
      root_, {.num_frames = 3, .num_cameras = 4, .width = 16, .height = 12, .imu = true, .ground_truth_folder = "gt"});
  const auto reader = open_dataset(root_);
  EXPECT_EQ(reader->info().format, DatasetFormat::Msd);
  EXPECT_EQ(reader->info().num_cameras, 4u);
  EXPECT_EQ(reader->info().camera_names.back(), "cam3");
  EXPECT_EQ(reader->load_frame(2).images[3](0, 0), fixture_image(16, 12, 2, 3)(0, 0) << 8);
  EXPECT_EQ(open_dataset(root_, DatasetFormat::Msd)->info().format, DatasetFormat::Msd);
}

TEST_F(AslReader, MultiCameraEurocLayoutIsEurocAndWithoutGroundTruthMsd) {
  write_asl_dataset(root_, {.num_frames = 2, .num_cameras = 3});  // semisynth writes this layout
  EXPECT_EQ(open_dataset(root_)->info().format, DatasetFormat::Euroc);
  fs::remove_all(mav0_ / "state_groundtruth_estimate0");
  EXPECT_EQ(open_dataset(root_)->info().format, DatasetFormat::Msd);
}

TEST_F(AslReader, GroundTruthPreferenceFollowsBasalt) {
  write_asl_dataset(root_, {.ground_truth_folder = "mocap0"});
  write_text(mav0_ / "state_groundtruth_estimate0" / "data.csv", fmt::format("{},1,2,3,1,0,0,0\n", frame_t_ns(0)));
  const auto reader = open_dataset(root_);
  EXPECT_EQ(reader->info().ground_truth_path, mav0_ / "state_groundtruth_estimate0" / "data.csv");
  EXPECT_EQ(reader->ground_truth().size(), 1u);
}

TEST_F(AslReader, SeventeenColumnGroundTruthIsAccepted) {
  write_asl_dataset(root_);
  write_text(mav0_ / "state_groundtruth_estimate0" / "data.csv",
             fmt::format("{},1,2,3,1,0,0,0,0,0,0,0,0,0,0,0,0\n{},1,2,3,0,1,0,0,0,0,0,0,0,0,0,0,0\n", frame_t_ns(0),
                         frame_t_ns(1)));
  const auto reader = open_dataset(root_);
  EXPECT_EQ(reader->info().ground_truth_columns, 17u);
  EXPECT_EQ(reader->ground_truth().size(), 2u);
}

TEST_F(AslReader, NoImuAndNoGroundTruthAreEmpty) {
  write_asl_dataset(root_, {.imu = false, .ground_truth_folder = nullptr});
  const auto reader = open_dataset(root_);
  EXPECT_TRUE(reader->imu().empty());
  EXPECT_TRUE(reader->ground_truth().empty());
  EXPECT_TRUE(reader->info().imu_path.empty());
}

// --- bad inputs: each error names the file and the line or field ---

TEST_F(AslReader, MissingFolderIsNamed) {
  EXPECT_CONTAINS(error_text([&] { (void)open_dataset(root_ / "nope"); }), "nope: dataset folder not found");
  EXPECT_CONTAINS(open_error(), "dataset layout not recognised");
}

TEST_F(AslReader, MissingFrameListIsNamed) {
  write_asl_dataset(root_);
  fs::remove(mav0_ / "cam0" / "data.csv");
  EXPECT_CONTAINS(open_error(), "cam0/data.csv: file not found");
}

TEST_F(AslReader, MissingImageFolderIsNamed) {
  write_asl_dataset(root_);
  fs::remove_all(mav0_ / "cam1" / "data");
  EXPECT_CONTAINS(open_error(), "cam1/data: image folder not found");
}

TEST_F(AslReader, UnparsableFrameLineNamesFileLineAndText) {
  write_asl_dataset(root_);
  write_text(mav0_ / "cam0" / "data.csv", fmt::format("#t,f\n{0},{0}.png\n12x4,oops.png\n", frame_t_ns(0)));
  const std::string text = open_error();
  EXPECT_CONTAINS(text, "cam0/data.csv:3:");
  EXPECT_CONTAINS(text, "field 1 (t) = '12x4' is not an integer timestamp");
  EXPECT_CONTAINS(text, "'12x4,oops.png'");
}

TEST_F(AslReader, FrameLineWithOneFieldIsRejected) {
  write_asl_dataset(root_);
  write_text(mav0_ / "cam0" / "data.csv", fmt::format("{0},{0}.png\n\n{1}\n", frame_t_ns(0), frame_t_ns(1)));
  EXPECT_CONTAINS(open_error(), "cam0/data.csv:3: has 1 fields, expected at least 2");
}

TEST_F(AslReader, NonMonotonicFrameTimestampsAreRejected) {
  write_asl_dataset(root_);
  write_text(mav0_ / "cam0" / "data.csv",
             fmt::format("{0},{0}.png\n{1},{1}.png\n{2},{2}.png\n", frame_t_ns(0), frame_t_ns(2), frame_t_ns(1)));
  const std::string text = open_error();
  EXPECT_CONTAINS(text, "cam0/data.csv:3: frame timestamp");
  EXPECT_CONTAINS(text, "is before the previous one");
  EXPECT_CONTAINS(text, "(line 2)");
}

TEST_F(AslReader, DuplicateFrameTimestampsAreRejected) {
  write_asl_dataset(root_);
  write_text(mav0_ / "cam0" / "data.csv", fmt::format("{0},{0}.png\n{0},{0}.png\n", frame_t_ns(0)));
  EXPECT_CONTAINS(open_error(),
                  fmt::format("cam0/data.csv:2: duplicate frame timestamp {} (also on line 1)", frame_t_ns(0)));
}

TEST_F(AslReader, FrameTimestampsInSecondsAreRejectedNamingTheLine) {
  write_asl_dataset(root_);
  write_text(mav0_ / "cam0" / "data.csv",
             fmt::format("#timestamp [ns],filename\n{0},{0}.png\n1000.05,{1}.png\n", frame_t_ns(0), frame_t_ns(1)));
  EXPECT_CONTAINS(open_error(), "cam0/data.csv:3: field 1 (timestamp [ns]) = '1000.05' has a fraction");
}

TEST_F(AslReader, SomeFrameLinesInWholeSecondsAreRejected) {
  // The first line in whole seconds, the rest in ns: the order holds, the units do not.
  write_asl_dataset(root_);
  write_text(mav0_ / "cam0" / "data.csv",
             fmt::format("1403715273,{}.png\n1403715273312143104,{}.png\n", frame_t_ns(0), frame_t_ns(1)));
  EXPECT_CONTAINS(open_error(), "cam0/data.csv:2: frame timestamp");
  EXPECT_CONTAINS(open_error(), "the lines mix time units");
}

TEST_F(AslReader, ImuTimestampsInSecondsAreRejected) {
  write_asl_dataset(root_);
  write_text(mav0_ / "imu0" / "data.csv", "1000.000,0,0,0,0,0,0\n1000.005,0,0,0,0,0,0\n");
  EXPECT_CONTAINS(open_error(), "imu0/data.csv:2: field 1 = '1000.005' has a fraction");
}

TEST_F(AslReader, GroundTruthTimestampsInSecondsAreRejected) {
  write_asl_dataset(root_);
  write_text(mav0_ / "state_groundtruth_estimate0" / "data.csv", "1000.5,0,0,0,1,0,0,0\n");
  EXPECT_CONTAINS(open_error(), "state_groundtruth_estimate0/data.csv:1: field 1 = '1000.5' has a fraction");
}

TEST_F(AslReader, UnparsableImuFieldNamesItsColumn) {
  write_asl_dataset(root_);
  write_text(mav0_ / "imu0" / "data.csv",
             "#timestamp [ns],w_x,w_y,w_z,a_x,a_y,a_z\n100,0,0,0,0,0,0\n200,0,nan?,0,0,0,0\n");
  const std::string text = open_error();
  EXPECT_CONTAINS(text, "imu0/data.csv:3: field 3 (w_y) = 'nan?' is not a finite number");
}

TEST_F(AslReader, ShortImuLineIsRejected) {
  write_asl_dataset(root_);
  write_text(mav0_ / "imu0" / "data.csv", "100,0,0,0,0,0,0\n200,0,0,0\n");
  EXPECT_CONTAINS(open_error(), "imu0/data.csv:2: has 4 fields, expected at least 7");
}

TEST_F(AslReader, NonMonotonicImuIsRejected) {
  write_asl_dataset(root_);
  write_text(mav0_ / "imu0" / "data.csv", "100,0,0,0,0,0,0\n300,0,0,0,0,0,0\n200,0,0,0,0,0,0\n");
  EXPECT_CONTAINS(open_error(), "imu0/data.csv:3: IMU timestamp 200 is before the previous one 300 (line 2)");
}

TEST_F(AslReader, DuplicateGroundTruthIsRejected) {
  write_asl_dataset(root_);
  write_text(mav0_ / "state_groundtruth_estimate0" / "data.csv", "#h\n100,0,0,0,1,0,0,0\n100,0,0,0,1,0,0,0\n");
  EXPECT_CONTAINS(open_error(), "state_groundtruth_estimate0/data.csv:3: duplicate ground-truth timestamp 100");
}

TEST_F(AslReader, GroundTruthWithWrongColumnCountIsRejected) {
  write_asl_dataset(root_);
  write_text(mav0_ / "state_groundtruth_estimate0" / "data.csv", "100,0,0,0,1,0,0,0,5,5\n");
  EXPECT_CONTAINS(open_error(), "state_groundtruth_estimate0/data.csv:1: has 10 fields, expected 8");
}

TEST_F(AslReader, GroundTruthWithNonUnitQuaternionIsRejected) {
  write_asl_dataset(root_);
  write_text(mav0_ / "gt" / "data.csv", "100,0,0,0,2,0,0,0\n");
  fs::remove_all(mav0_ / "state_groundtruth_estimate0");
  EXPECT_CONTAINS(open_error(), "gt/data.csv:1: quaternion (w x y z) = (2 0 0 0) has norm 2.0000");
}

TEST_F(AslReader, EmptyFrameListIsRejected) {
  write_asl_dataset(root_);
  write_text(mav0_ / "cam0" / "data.csv", "#timestamp [ns],filename\n");
  EXPECT_CONTAINS(open_error(), "cam0/data.csv: lists no frames");
}

TEST_F(AslReader, FrameWithDifferentImageSizeIsNamed) {
  write_asl_dataset(root_);
  const fs::path odd = mav0_ / "cam1" / "data" / fmt::format("{}.png", frame_t_ns(3));
  write_png(odd, fixture_image(18, 12, 3, 1));
  const auto reader = open_dataset(root_);
  const std::string text = error_text([&] { (void)reader->load_frame(3); });
  EXPECT_CONTAINS(text, odd.string() + ": image is 18x12 but the first frame of cam1 is 16x12");
  EXPECT_CONTAINS(error_text([&] { check_all_image_sizes(*reader); }), odd.string() + ": image is 18x12");
  EXPECT_NO_THROW((void)reader->load_frame(2));
}

TEST_F(AslReader, CorruptImageIsNamedWhenLoaded) {
  write_asl_dataset(root_);
  const fs::path bad = mav0_ / "cam0" / "data" / fmt::format("{}.png", frame_t_ns(4));
  write_text(bad, "garbage");
  const auto reader = open_dataset(root_);
  EXPECT_CONTAINS(error_text([&] { (void)reader->load_frame(4); }), bad.string() + ": not a PNG file");
}

TEST_F(AslReader, CalibrationCameraCountMismatchIsReported) {
  write_asl_dataset(root_);
  const auto reader = open_dataset(root_);
  camera::Calibration calibration;
  calibration.cameras.resize(1);
  calibration.T_imu_cam.resize(1);
  calibration.resolution = {Eigen::Vector2i(16, 12)};
  EXPECT_CONTAINS(error_text([&] { check_against_calibration(*reader, calibration, "mono.json"); }),
                  "has 2 cameras, calibration mono.json has 1");
}

TEST_F(AslReader, CalibrationResolutionMismatchNamesTheImage) {
  write_asl_dataset(root_);
  const auto reader = open_dataset(root_);
  camera::Calibration calibration;
  calibration.cameras.resize(2);
  calibration.T_imu_cam.resize(2);
  calibration.resolution = {Eigen::Vector2i(16, 12), Eigen::Vector2i(752, 480)};
  const std::string text = error_text([&] { check_against_calibration(*reader, calibration, "euroc.json"); });
  EXPECT_CONTAINS(text,
                  fmt::format("cam1/data/{}.png: image of camera 1 (cam1) is 16x12 but calibration euroc.json has "
                              "resolution 752x480",
                              frame_t_ns(0)));
  calibration.resolution[1] = Eigen::Vector2i(16, 12);
  EXPECT_NO_THROW(check_against_calibration(*reader, calibration, "euroc.json"));
}

// --- the real EuRoC V1_01 excerpt in data/euroc_v101_frames (data/README.md) ---

TEST(AslReaderRealData, EurocV101Frames) {
  const auto reader = open_dataset(vkvio::test::real_euroc_dir());
  const DatasetInfo& info = reader->info();
  EXPECT_EQ(info.format, DatasetFormat::Euroc);
  EXPECT_EQ(info.num_cameras, 2u);
  EXPECT_EQ(info.num_frames, 12u);
  EXPECT_EQ(info.num_dropped_frames, 0u);
  EXPECT_EQ(info.resolution[0], Eigen::Vector2i(752, 480));
  EXPECT_EQ(info.resolution[1], Eigen::Vector2i(752, 480));
  const auto& t = reader->frame_timestamps_ns();
  EXPECT_EQ(t.front(), 1403715274312143104);  // frame 21 of V1_01: 1.05 s after its first
  EXPECT_EQ(t.back(), 1403715274862142976);   // 11 intervals of 50 ms

  const auto& imu = reader->imu();
  ASSERT_EQ(imu.size(), 211u);  // 200 Hz from the first frame to 0.5 s after the last
  const double imu_rate_hz =
      static_cast<double>(imu.size() - 1) / (1e-9 * static_cast<double>(imu.back().t_ns - imu.front().t_ns));
  EXPECT_NEAR(imu_rate_hz, 200.0, 0.01);
  EXPECT_EQ(imu.front().t_ns, 1403715274312143104);
  EXPECT_DOUBLE_EQ(imu.front().accel_m_s2.x(), 8.834157208333334);  // first data line of imu0/data.csv
  EXPECT_DOUBLE_EQ(imu.front().gyro_rad_s.y(), 0.037699111843077518);

  EXPECT_EQ(info.ground_truth_columns, 8u);
  const auto& gt = reader->ground_truth();
  ASSERT_EQ(gt.size(), 22u);
  EXPECT_EQ(gt.front().t_ns, 1403715274312143104);  // V1_01's first ground-truth pose
  EXPECT_NEAR(gt.front().T_world_imu.translation().x(), 0.878703, 1e-9);

  const FrameSet frame = reader->load_frame(11);
  EXPECT_EQ(frame.t_ns, t.back());
  EXPECT_EQ(frame.images[1].width(), 752);
  EXPECT_NO_THROW(check_all_image_sizes(*reader));
}

}  // namespace
}  // namespace vkvio::io
