// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/io/kitti_calibration.hpp"

#include <gtest/gtest.h>

#include "io_test_fixtures.hpp"
#include "test_data.hpp"
#include "vkvio/io/dataset_checks.hpp"
#include "vkvio/io/dataset_reader.hpp"

namespace vkvio::io {
namespace {

using namespace test_fixtures;

// KITTI odometry sequence 00's P0/P1 (fx 718.856, baseline 386.1448 / 718.856 = 0.5372 m).
constexpr const char* kOdometryCalib =
    "P0: 7.188560000000e+02 0.000000000000e+00 6.071928000000e+02 0.000000000000e+00 0.000000000000e+00 "
    "7.188560000000e+02 1.852157000000e+02 0.000000000000e+00 0.000000000000e+00 0.000000000000e+00 "
    "1.000000000000e+00 0.000000000000e+00\n"
    "P1: 7.188560000000e+02 0.000000000000e+00 6.071928000000e+02 -3.861448000000e+02 0.000000000000e+00 "
    "7.188560000000e+02 1.852157000000e+02 0.000000000000e+00 0.000000000000e+00 0.000000000000e+00 "
    "1.000000000000e+00 0.000000000000e+00\n"
    "Tr: 1 0 0 0 0 1 0 0 0 0 1 0\n";

class KittiCalibration : public ::testing::Test {
 protected:
  fs::path dir_ = vkvio::test::make_temp_dir("kitti_calibration");
  void TearDown() override { fs::remove_all(dir_); }
};

TEST_F(KittiCalibration, RealRawCamToCamGivesThePinholePairAndBaseline) {
  const fs::path root = dir_ / "2011_09_26_drive_0001_sync";
  write_kitti_drive_0001_layout(root);
  const camera::Calibration calibration = load_kitti_calibration(root / "calib_cam_to_cam.txt");
  ASSERT_EQ(calibration.num_cameras(), 2u);
  for (const auto& camera : calibration.cameras) {
    EXPECT_EQ(camera.type(), camera::CameraType::Pinhole);
    EXPECT_DOUBLE_EQ(camera.params()[0], 721.5377);
    EXPECT_DOUBLE_EQ(camera.params()[1], 721.5377);
    EXPECT_DOUBLE_EQ(camera.params()[2], 609.5593);
    EXPECT_DOUBLE_EQ(camera.params()[3], 172.854);
  }
  EXPECT_TRUE(calibration.T_imu_cam[0].translation().isZero());
  // basalt_calib.json of the same drive says px = 0.5371505882506209 = 387.5744 / 721.5377.
  EXPECT_NEAR(calibration.T_imu_cam[1].translation().x(), 0.5371505882506209, 1e-12);
  EXPECT_NEAR(calibration.T_imu_cam[1].translation().tail<2>().norm(), 0.0, 1e-12);
  EXPECT_TRUE(calibration.T_imu_cam[1].unit_quaternion().isApprox(Eigen::Quaterniond::Identity()));
  EXPECT_EQ(calibration.resolution[0], Eigen::Vector2i(1242, 375));
  EXPECT_EQ(calibration.resolution[1], Eigen::Vector2i(1242, 375));
  const auto reader = open_dataset(root);
  EXPECT_NO_THROW(check_against_calibration(*reader, calibration, "calib_cam_to_cam.txt"));
}

TEST_F(KittiCalibration, OdometryCalibTakesTheSizeFromTheImagesBesideIt) {
  write_text(dir_ / "calib.txt", kOdometryCalib);
  fs::create_directories(dir_ / "image_0");
  write_png(dir_ / "image_0" / "000000.png", fixture_image(24, 10, 0, 0));
  const camera::Calibration calibration = load_kitti_calibration(dir_ / "calib.txt");
  ASSERT_EQ(calibration.num_cameras(), 2u);
  EXPECT_DOUBLE_EQ(calibration.cameras[1].params()[3], 185.2157);
  EXPECT_NEAR(calibration.T_imu_cam[1].translation().x(), 386.1448 / 718.856, 1e-12);
  EXPECT_EQ(calibration.resolution[0], Eigen::Vector2i(24, 10));
  EXPECT_EQ(calibration.resolution[1], Eigen::Vector2i(0, 0));  // no image_1/: unknown, not checked
}

TEST_F(KittiCalibration, MissingKeyIsNamed) {
  write_text(dir_ / "calib_cam_to_cam.txt", "calib_time: 09-Jan-2012 13:57:47\nP_rect_00: 1 0 1 0 0 1 1 0 0 0 1 0\n");
  EXPECT_CONTAINS(error_text([&] { (void)load_kitti_calibration(dir_ / "calib_cam_to_cam.txt"); }),
                  "calib_cam_to_cam.txt: key P_rect_01 not found");
}

TEST_F(KittiCalibration, WrongNumberCountNamesTheLine) {
  write_text(dir_ / "calib.txt", "P0: 1 0 1 0 0 1 1 0 0 0 1 0\nP1: 1 2 3\n");
  EXPECT_CONTAINS(error_text([&] { (void)load_kitti_calibration(dir_ / "calib.txt"); }),
                  "calib.txt:2: P1 has 3 numbers, expected 12");
}

TEST_F(KittiCalibration, NonRectifiedProjectionIsRejected) {
  write_text(dir_ / "calib.txt", "P0: 1 0 1 0 0 1 1 0 0 0 1 0\nP1: 1 0.5 1 0 0 1 1 0 0 0 1 0\n");
  EXPECT_CONTAINS(error_text([&] { (void)load_kitti_calibration(dir_ / "calib.txt"); }),
                  "calib.txt: P1 is not a rectified projection");
}

TEST_F(KittiCalibration, UnknownFileIsRejected) {
  write_text(dir_ / "other.txt", "K: 1 2 3\n");
  EXPECT_CONTAINS(error_text([&] { (void)load_kitti_calibration(dir_ / "other.txt"); }),
                  "other.txt: neither P_rect_00 (KITTI raw calib_cam_to_cam.txt) nor P0");
  write_text(dir_ / "junk.txt", "no colon here\n");
  EXPECT_CONTAINS(error_text([&] { (void)load_kitti_calibration(dir_ / "junk.txt"); }),
                  "junk.txt:1: expected 'KEY: value …'");
}

}  // namespace
}  // namespace vkvio::io
