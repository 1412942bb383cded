// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/viewer/ros2_run_messages.hpp"

#include "vkvio/io/cdr_writer.hpp"

namespace vkvio::viewer {
namespace {

using io::CdrWriter;

void put_pose(CdrWriter& w, const SE3d& T) {
  const Eigen::Vector3d& p = T.translation();
  const Eigen::Quaterniond& q = T.so3().unit_quaternion();
  w.put<double>(p.x()).put<double>(p.y()).put<double>(p.z());
  w.put<double>(q.x()).put<double>(q.y()).put<double>(q.z()).put<double>(q.w());
}

void put_matrix6(CdrWriter& w, const Eigen::Matrix<double, 6, 6>& m) {
  for (int r = 0; r < 6; ++r) {
    for (int c = 0; c < 6; ++c) w.put<double>(m(r, c));  // row-major, as the message says
  }
}

}  // namespace

std::vector<uint8_t> odometry_message(const backend::PoseEstimate& pose) {
  CdrWriter w;
  w.header(pose.t_ns, kWorldFrame);
  w.str(kBodyFrame);
  put_pose(w, pose.T_world_imu);
  Eigen::Matrix<double, 6, 6> pose_cov = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 6> twist_cov = Eigen::Matrix<double, 6, 6>::Zero();
  const Eigen::Matrix3d R_imu_world = pose.T_world_imu.rotation_matrix().transpose();
  if (pose.covariance) {
    pose_cov = pose.covariance->topLeftCorner<6, 6>();
    twist_cov.topLeftCorner<3, 3>() = R_imu_world * pose.covariance->block<3, 3>(6, 6) * R_imu_world.transpose();
  }
  put_matrix6(w, pose_cov);
  const Eigen::Vector3d v_imu = R_imu_world * pose.v_world_imu;
  w.put<double>(v_imu.x()).put<double>(v_imu.y()).put<double>(v_imu.z());
  w.put<double>(0.0).put<double>(0.0).put<double>(0.0);
  put_matrix6(w, twist_cov);
  return w.take();
}

std::vector<uint8_t> tf_message(int64_t t_ns, const std::vector<NamedTransform>& transforms) {
  CdrWriter w;
  w.put<uint32_t>(static_cast<uint32_t>(transforms.size()));
  for (const NamedTransform& t : transforms) {
    w.header(t_ns, t.parent);
    w.str(t.child);
    put_pose(w, t.T_parent_child);  // Transform: translation then rotation, the same layout as Pose
  }
  return w.take();
}

std::vector<uint8_t> path_message(int64_t t_ns, const std::vector<std::pair<int64_t, SE3d>>& poses) {
  CdrWriter w;
  w.header(t_ns, kWorldFrame);
  w.put<uint32_t>(static_cast<uint32_t>(poses.size()));
  for (const auto& [pose_t_ns, T] : poses) {
    w.header(pose_t_ns, kWorldFrame);
    put_pose(w, T);
  }
  return w.take();
}

std::vector<uint8_t> point_cloud_message(int64_t t_ns, const std::vector<Eigen::Vector3d>& points_world) {
  CdrWriter w;
  w.header(t_ns, kWorldFrame);
  const auto n = static_cast<uint32_t>(points_world.size());
  w.put<uint32_t>(1).put<uint32_t>(n);
  w.put<uint32_t>(3);
  const char* names[3] = {"x", "y", "z"};
  for (uint32_t i = 0; i < 3; ++i) {
    w.str(names[i]);
    w.put<uint32_t>(4 * i);
    w.put<uint8_t>(7);  // FLOAT32
    w.put<uint32_t>(1);
  }
  w.put<uint8_t>(0);  // is_bigendian
  w.put<uint32_t>(12).put<uint32_t>(12 * n);
  std::vector<uint8_t> data(12 * static_cast<std::size_t>(n));
  for (std::size_t i = 0; i < points_world.size(); ++i) {
    const Eigen::Vector3f p = points_world[i].cast<float>();
    std::memcpy(data.data() + 12 * i, p.data(), 12);
  }
  w.octets(data);
  w.put<uint8_t>(1);  // is_dense
  return w.take();
}

std::vector<uint8_t> compressed_image_message(int64_t t_ns, std::string_view frame_id, std::string_view format,
                                              std::span<const uint8_t> data) {
  CdrWriter w;
  w.header(t_ns, frame_id);
  w.str(format);
  w.octets(data);
  return w.take();
}

std::vector<uint8_t> float64_message(double value) {
  CdrWriter w;
  w.put<double>(value);
  return w.take();
}

}  // namespace vkvio::viewer
