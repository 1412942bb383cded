// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/camera/calibration_checks.hpp"

#include <fmt/format.h>

#include <cmath>

namespace vkvio::camera {
namespace {

// Two optical centres closer than this are one centre: no stereo baseline at all.
constexpr double kSameCentreM = 1e-3;
// A camera this far from the IMU is a rig measured in millimetres, not metres.
constexpr double kMaxLeverArmM = 10.0;
// Quaternions and matrices are written with ≥ 6 digits; more error than this is a wrong value.
constexpr double kMaxRotationError = 1e-4;
// An accelerometer bias beyond this is a wrong calibration, not a sensor (MEMS: < 1 m/s²).
constexpr double kMaxAccelBiasM_s2 = 5.0;
constexpr double kMaxGyroBiasRad_s = 1.0;

bool all_finite(const Eigen::VectorXd& v) { return v.allFinite(); }

void check_camera(const Calibration& calib, std::size_t i, std::string_view source, InputFindings& out) {
  const CameraModel<double>& cam = calib.cameras[i];
  const Eigen::VectorXd& p = cam.params();
  const std::string where = fmt::format("{}: value0.intrinsics[{}].intrinsics", source, i);
  const auto& names = param_names(cam.type());
  for (Eigen::Index k = 0; k < p.size(); ++k) {
    if (!std::isfinite(p[k]))
      out.error(fmt::format("{}.{} = {} is not finite", where, names[static_cast<std::size_t>(k)], p[k]));
  }
  if (!all_finite(p)) return;
  if (!(p[0] > 0.0) || !(p[1] > 0.0)) {
    out.error(fmt::format("{}: fx = {}, fy = {}: focal lengths must be > 0 px", where, p[0], p[1]));
  }
  if (i < calib.resolution.size()) {
    const Eigen::Vector2i& res = calib.resolution[i];
    if (res.x() <= 0 || res.y() <= 0) {
      out.error(fmt::format("{}: value0.resolution[{}] = [{}, {}] is not an image size", source, i, res.x(), res.y()));
    } else if (!(p[2] >= 0.0 && p[2] <= res.x() && p[3] >= 0.0 && p[3] <= res.y())) {
      out.forcible_error(fmt::format(
          "{}: principal point (cx, cy) = ({}, {}) is outside the {}x{} image of value0.resolution[{}] (a crop or a "
          "resolution of another camera?)",
          where, p[2], p[3], res.x(), res.y(), i));
    }
  }
  switch (cam.type()) {
    case CameraType::DoubleSphere:
      if (!(p[5] >= 0.0 && p[5] <= 1.0))
        out.error(fmt::format("{}.alpha = {} is outside [0, 1] (double sphere)", where, p[5]));
      if (!(p[4] > -1.0 && p[4] < 1.0))
        out.error(fmt::format("{}.xi = {} is outside (-1, 1) (double sphere)", where, p[4]));
      break;
    case CameraType::Eucm:
      if (!(p[4] >= 0.0 && p[4] <= 1.0)) out.error(fmt::format("{}.alpha = {} is outside [0, 1] (EUCM)", where, p[4]));
      if (!(p[5] > 0.0)) out.error(fmt::format("{}.beta = {} must be > 0 (EUCM)", where, p[5]));
      break;
    case CameraType::Ucm:
      if (!(p[4] >= 0.0 && p[4] <= 1.0)) out.error(fmt::format("{}.alpha = {} is outside [0, 1] (UCM)", where, p[4]));
      break;
    default: break;
  }
}

void check_pose(const Calibration& calib, std::size_t i, std::string_view source, InputFindings& out) {
  const SE3d& T = calib.T_imu_cam[i];
  const std::string where = fmt::format("{}: value0.T_imu_cam[{}]", source, i);
  const Eigen::Vector3d& t = T.translation();
  const Eigen::Quaterniond& q = T.unit_quaternion();
  if (!t.allFinite() || !q.coeffs().allFinite()) {
    out.error(fmt::format("{} is not finite", where));
    return;
  }
  const Eigen::Matrix3d R = q.toRotationMatrix();
  const double ortho_error = (R.transpose() * R - Eigen::Matrix3d::Identity()).norm();
  if (std::abs(q.norm() - 1.0) > kMaxRotationError || ortho_error > kMaxRotationError || R.determinant() <= 0.0) {
    out.error(fmt::format("{}: the rotation is not orthonormal (quaternion norm {:.6f}, |RᵀR − I| = {:.2g})", where,
                          q.norm(), ortho_error));
  }
  if (t.norm() > kMaxLeverArmM) {
    out.forcible_error(
        fmt::format("{}: camera {:.3f} m from the IMU (px py pz = {} {} {}): millimetres instead of metres?", where,
                    t.norm(), t.x(), t.y(), t.z()));
  }
}

void check_imu(const ImuCalibration& imu, std::string_view source, InputFindings& out) {
  const auto positive = [&](const Eigen::Vector3d& v, const char* key, const char* unit) {
    if (!v.allFinite() || !(v.minCoeff() > 0.0)) {
      out.error(
          fmt::format("{}: value0.{} = [{}, {}, {}] {}: noise densities must be > 0 (0 makes the IMU exact, "
                      "an infinite weight)",
                      source, key, v.x(), v.y(), v.z(), unit));
    }
  };
  positive(imu.accel_noise_std, "accel_noise_std", "m/s²/√Hz");
  positive(imu.gyro_noise_std, "gyro_noise_std", "rad/s/√Hz");
  positive(imu.accel_bias_std, "accel_bias_std", "m/s³/√Hz");
  positive(imu.gyro_bias_std, "gyro_bias_std", "rad/s²/√Hz");
  if (!std::isfinite(imu.imu_update_rate_hz) || !(imu.imu_update_rate_hz > 0.0)) {
    out.error(fmt::format("{}: value0.imu_update_rate = {} Hz must be > 0", source, imu.imu_update_rate_hz));
  }
  if (!imu.calib_accel_bias.allFinite() || !imu.calib_gyro_bias.allFinite()) {
    out.error(fmt::format("{}: value0.calib_accel_bias / calib_gyro_bias is not finite", source));
    return;
  }
  if (imu.calib_accel_bias.head<3>().norm() > kMaxAccelBiasM_s2) {
    out.forcible_error(
        fmt::format("{}: value0.calib_accel_bias bias |b| = {:.3f} m/s² is not a sensor bias (> {} m/s²)", source,
                    imu.calib_accel_bias.head<3>().norm(), kMaxAccelBiasM_s2));
  }
  if (imu.calib_gyro_bias.head<3>().norm() > kMaxGyroBiasRad_s) {
    out.forcible_error(
        fmt::format("{}: value0.calib_gyro_bias bias |b| = {:.3f} rad/s is not a sensor bias (> {} rad/s)", source,
                    imu.calib_gyro_bias.head<3>().norm(), kMaxGyroBiasRad_s));
  }
}

}  // namespace

double baseline_m(const Calibration& calibration, std::size_t a, std::size_t b) {
  return (calibration.T_imu_cam[a].translation() - calibration.T_imu_cam[b].translation()).norm();
}

bool views_overlap(const Calibration& calibration, std::size_t a, std::size_t b) {
  const Eigen::Vector3d za = calibration.T_imu_cam[a].so3().matrix().col(2);
  const Eigen::Vector3d zb = calibration.T_imu_cam[b].so3().matrix().col(2);
  return za.dot(zb) > 0.0;
}

void check_calibration(const Calibration& calibration, std::string_view source, InputFindings& out, bool imu_fields) {
  const std::size_t n = calibration.num_cameras();
  if (n == 0) {
    out.error(fmt::format("{}: value0.intrinsics has no camera", source));
    return;
  }
  if (calibration.T_imu_cam.size() != n || calibration.resolution.size() != n) {
    out.error(fmt::format("{}: {} cameras but {} value0.T_imu_cam and {} value0.resolution entries", source, n,
                          calibration.T_imu_cam.size(), calibration.resolution.size()));
    return;
  }
  for (std::size_t i = 0; i < n; ++i) {
    check_camera(calibration, i, source, out);
    check_pose(calibration, i, source, out);
  }
  for (std::size_t i = 1; i < n; ++i) {
    if (!views_overlap(calibration, 0, i)) continue;
    const double baseline = baseline_m(calibration, 0, i);
    if (baseline < kSameCentreM) {
      out.forcible_error(
          fmt::format("{}: value0.T_imu_cam[0] and [{}] put cameras 0 and {} at one optical centre ({:.2g} m apart) "
                      "looking the same "
                      "way: stereo matching then triangulates nothing (0 landmarks while the rig stands still)",
                      source, i, i, baseline));
    }
  }
  if (imu_fields) check_imu(calibration.imu, source, out);
  if (calibration.cam_time_offset_ns != 0) {
    out.warning(
        fmt::format("{}: value0.cam_time_offset_ns = {} is read but not applied (as Basalt): shift the image "
                    "timestamps instead",
                    source, calibration.cam_time_offset_ns));
  }
}

}  // namespace vkvio::camera
