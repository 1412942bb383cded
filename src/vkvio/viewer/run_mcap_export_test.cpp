// SPDX-License-Identifier: BSD-3-Clause
// The run export: the channels docs/mcap_export.md lists, with the types and schemas players need,
// messages decoded back to what went in (pose, covariance, points, the JPEG image).
#include "vkvio/viewer/run_mcap_export.hpp"

#include <gtest/gtest.h>

#include <map>

#include "test_data.hpp"
#include "vkvio/io/bag_images.hpp"
#include "vkvio/io/mcap_file.hpp"
#include "vkvio/io/ros_messages.hpp"

namespace vkvio::viewer {
namespace {

namespace fs = std::filesystem;

double f64_at(const std::vector<uint8_t>& b, std::size_t at) {
  double v = 0;
  std::memcpy(&v, b.data() + at, 8);
  return v;
}

camera::Calibration two_cameras() {
  camera::Calibration calib;
  for (int cam = 0; cam < 2; ++cam) {
    calib.cameras.emplace_back();  // the export uses only the camera count and T_imu_cam
    calib.T_imu_cam.push_back(SE3d(SO3d(), Eigen::Vector3d(0.1 * cam, 0, 0)));
  }
  return calib;
}

TEST(RunMcapExport, WritesEveryChannelAndTheMessagesDecode) {
  const fs::path dir = vkvio::test::make_temp_dir("run_mcap_export");
  const camera::Calibration calib = two_cameras();
  {
    RunMcapExporter exporter(dir / "run.mcap", calib, {io::mcap::Compression::Zstd, 500'000'000, 80});
    Image16 image(64, 48, 100 << 8);
    for (int f = 0; f < 30; ++f) {
      odometry::FrameResult r;
      r.frame_index = static_cast<std::size_t>(f);
      r.t_ns = 1'000'000'000 + int64_t{f} * 50'000'000;
      r.backend_ms = 2.5;
      r.cam0_keypoints = {Keypoint{1, Eigen::Vector2f(10.0f + f, 20), 1},
                          Keypoint{static_cast<KeypointId>(100 + f), Eigen::Vector2f(30, 30), 1}};
      if (f >= 2) {
        backend::PoseEstimate pose;
        pose.t_ns = r.t_ns;
        pose.T_world_imu = SE3d(SO3d(), Eigen::Vector3d(0.1 * f, 2, 3));
        pose.v_world_imu = Eigen::Vector3d(2, 0, 0);
        Eigen::Matrix<double, 15, 15> cov = Eigen::Matrix<double, 15, 15>::Identity() * 1e-4;
        cov(0, 1) = cov(1, 0) = 2e-5;
        pose.covariance = cov;
        pose.landmarks_world = {Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(4, 5, 6), Eigen::Vector3d(-1, 0, 7)};
        r.pose = pose;
      }
      exporter.add(r, &image);
    }
    exporter.finish();
  }
  io::McapFile file(dir / "run.mcap");
  std::map<std::string, std::vector<std::vector<uint8_t>>> by_topic;
  const io::BagScanResult scan =
      file.scan([](std::size_t) { return true; },
                [&](const io::BagMessage& m) {
                  by_topic[file.topics()[m.topic].name].emplace_back(m.bytes.begin(), m.bytes.end());
                },
                [](uint64_t, uint64_t) {});
  ASSERT_TRUE(scan.complete) << scan.stopped_reason;
  std::map<std::string, std::string> types;
  for (const io::BagTopic& t : file.topics()) types[t.name] = t.type;
  EXPECT_EQ(types["/vkvio/odometry"], "nav_msgs/msg/Odometry");
  EXPECT_EQ(types["/tf"], "tf2_msgs/msg/TFMessage");
  EXPECT_EQ(types["/tf_static"], "tf2_msgs/msg/TFMessage");
  EXPECT_EQ(types["/vkvio/path"], "nav_msgs/msg/Path");
  EXPECT_EQ(types["/vkvio/landmarks"], "sensor_msgs/msg/PointCloud2");
  EXPECT_EQ(types["/vkvio/cam0/tracks/compressed"], "sensor_msgs/msg/CompressedImage");
  EXPECT_EQ(types["/vkvio/timing/backend_ms"], "std_msgs/msg/Float64");
  EXPECT_EQ(by_topic["/vkvio/odometry"].size(), 28u);
  EXPECT_EQ(by_topic["/tf_static"].size(), 1u);
  EXPECT_EQ(by_topic["/vkvio/cam0/tracks/compressed"].size(), 30u);
  // Path every 0.5 s of sensor time (10 frames) from the first pose, and after the last one.
  EXPECT_EQ(by_topic["/vkvio/path"].size(), 4u);

  // Odometry: header (stamp 8, "world\0" 4 + 6), child "imu\0" (4 + 4) → 26, aligned to 32.
  const std::vector<uint8_t>& odo = by_topic["/vkvio/odometry"].back();
  const std::size_t pose_at = 4 + 32;
  EXPECT_DOUBLE_EQ(f64_at(odo, pose_at), 0.1 * 29);
  EXPECT_DOUBLE_EQ(f64_at(odo, pose_at + 8), 2.0);
  EXPECT_DOUBLE_EQ(f64_at(odo, pose_at + 48), 1.0) << "quaternion w";
  const std::size_t cov_at = pose_at + 56;
  EXPECT_DOUBLE_EQ(f64_at(odo, cov_at), 1e-4);
  EXPECT_DOUBLE_EQ(f64_at(odo, cov_at + 8), 2e-5) << "row-major (0, 1)";
  const std::size_t twist_at = cov_at + 36 * 8;
  EXPECT_DOUBLE_EQ(f64_at(odo, twist_at), 2.0) << "velocity in the body frame";
  EXPECT_DOUBLE_EQ(f64_at(odo, twist_at + 48), 1e-4) << "twist covariance (0, 0)";
  EXPECT_EQ(odo.size(), twist_at + 48 + 36 * 8);

  // The image decodes as the JPEG of a 64x48 picture.
  const io::RosCompressedImageMessage image = io::decode_ros_compressed_image(
      by_topic["/vkvio/cam0/tracks/compressed"].back(), io::RosWireFormat::Cdr, "image");
  EXPECT_EQ(image.format, "jpeg");
  const Image16 grey = io::decode_compressed_image(image, "image");
  EXPECT_EQ(grey.width(), 64);
  EXPECT_EQ(grey.height(), 48);
  EXPECT_NEAR(grey(50, 40) >> 8, 100, 3) << "away from the drawn tracks, the camera's grey";
  fs::remove_all(dir);
}

}  // namespace
}  // namespace vkvio::viewer
