// SPDX-License-Identifier: BSD-3-Clause
// Real rigs typed in for tests and benchmarks, so they do not depend on the calibration reader,
// and a synthetic pinhole rig.
#pragma once

#include <Eigen/Core>

#include "vkvio/camera/calibration.hpp"

namespace vkvio::test {

/// The real rigs of ../shared/data/calib/basalt_euroc_ds_calib.json and
/// ../shared/data/kitti_raw_0001/basalt_calib.json, typed in so that these tests do not depend
/// on the calibration reader.
inline camera::Calibration euroc_ds_calibration() {
  camera::Calibration calib;
  calib.T_imu_cam.emplace_back(
      Eigen::Quaterniond(0.7123125505904486, -0.007239825785317818, 0.007541278561558601, 0.7017845426564943),
      Eigen::Vector3d(-0.016774788924641534, -0.068938940687127, 0.005139123188382424));
  calib.T_imu_cam.emplace_back(
      Eigen::Quaterniond(0.7115930283929829, -0.0023360576185881625, 0.013000769689092388, 0.7024677108343111),
      Eigen::Vector3d(-0.01507436282032619, 0.0412627204046637, 0.00316287258752953));
  Eigen::VectorXd p0(6), p1(6);
  p0 << 349.7560023050409, 348.72454229977037, 365.89440762590149, 249.32995565708704, -0.2409573942178872,
      0.566996899163044;
  p1 << 361.6713883800533, 360.5856493689301, 379.40818394080869, 255.9772968522045, -0.21300835384809328,
      0.5767008625037023;
  calib.cameras.emplace_back(camera::CameraType::DoubleSphere, p0);
  calib.cameras.emplace_back(camera::CameraType::DoubleSphere, p1);
  calib.resolution = {Eigen::Vector2i(752, 480), Eigen::Vector2i(752, 480)};
  return calib;
}

inline camera::Calibration kitti_calibration() {
  camera::Calibration calib;
  calib.T_imu_cam.emplace_back(Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero());
  calib.T_imu_cam.emplace_back(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0.5371505882506209, 0, 0));
  Eigen::VectorXd p(4);
  p << 721.5377, 721.5377, 609.5593, 172.854;
  calib.cameras.emplace_back(camera::CameraType::Pinhole, p);
  calib.cameras.emplace_back(camera::CameraType::Pinhole, p);
  calib.resolution = {Eigen::Vector2i(1242, 375), Eigen::Vector2i(1242, 375)};
  return calib;
}

/// A pinhole rig of `num_cameras` identical cameras side by side (baseline 0.1 m along x).
inline camera::Calibration pinhole_rig(int num_cameras, int width, int height) {
  camera::Calibration calib;
  Eigen::VectorXd p(4);
  p << 0.8 * width, 0.8 * width, 0.5 * width, 0.5 * height;
  for (int c = 0; c < num_cameras; ++c) {
    calib.T_imu_cam.emplace_back(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0.1 * c, 0, 0));
    calib.cameras.emplace_back(camera::CameraType::Pinhole, p);
    calib.resolution.emplace_back(width, height);
  }
  return calib;
}

/// EuRoC's 752×480 stereo pair as plain pinhole cameras (its cam0 intrinsics, an 11 cm baseline):
/// what the input-check tests hold a dataset and a config against.
inline camera::Calibration pinhole_stereo_752x480() {
  camera::Calibration calib;
  Eigen::VectorXd p(4);
  p << 458, 457, 367, 248;
  for (int c = 0; c < 2; ++c) {
    calib.T_imu_cam.emplace_back(Eigen::Quaterniond::Identity(), Eigen::Vector3d(0.11 * c, 0, 0));
    calib.cameras.emplace_back(camera::CameraType::Pinhole, p);
    calib.resolution.emplace_back(752, 480);
  }
  return calib;
}

}  // namespace vkvio::test
