// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/frontend/rig_geometry.hpp"

#include <cmath>

#include "vkvio/core/error.hpp"
#include "vkvio/core/so3.hpp"

namespace vkvio::frontend {

RigGeometry::RigGeometry(const camera::Calibration& calibration) {
  if (calibration.cameras.empty()) throw Error("calibration: no cameras");
  if (calibration.T_imu_cam.size() != calibration.cameras.size()) {
    throw Error(fmt::format("calibration: {} cameras but {} T_imu_cam entries", calibration.cameras.size(),
                            calibration.T_imu_cam.size()));
  }
  const SE3d T_c0_imu = calibration.T_imu_cam[0].inverse();
  for (std::size_t i = 0; i < calibration.cameras.size(); ++i) {
    cameras_.push_back(calibration.cameras[i].cast<float>());
    T_c0_ci_.push_back(T_c0_imu * calibration.T_imu_cam[i]);
    const Eigen::Vector3d t = T_c0_ci_.back().translation();
    Eigen::Matrix3d essential = Eigen::Matrix3d::Zero();
    if (i > 0 && t.norm() > 1e-9) essential = SO3d::hat(t.normalized()) * T_c0_ci_.back().so3().matrix();
    essential_.push_back(essential);
  }
}

std::optional<float> RigGeometry::epipolar_error(const Eigen::Vector2f& px0, std::size_t cam,
                                                 const Eigen::Vector2f& px_cam) const {
  Eigen::Vector3f f0, f1;
  if (!cameras_[0].unproject(px0, f0) || !cameras_[cam].unproject(px_cam, f1)) return std::nullopt;
  if (essential_[cam].isZero(0)) {
    // Same optical centre: no epipolar plane, the rays themselves must agree; the sine of their
    // angle plays the role of the epipolar error, and opposite rays fail outright.
    const Eigen::Vector3d r1 = T_c0_ci_[cam].so3() * f1.cast<double>();
    const Eigen::Vector3d r0 = f0.cast<double>();
    if (r0.dot(r1) <= 0) return 1.0f;
    return static_cast<float>(r0.cross(r1).norm() / (r0.norm() * r1.norm()));
  }
  return static_cast<float>(std::abs(f0.cast<double>().dot(essential_[cam] * f1.cast<double>())));
}

std::optional<Eigen::Vector2f> RigGeometry::reproject(const Eigen::Vector2f& px, std::size_t from, std::size_t to,
                                                      double depth_m) const {
  Eigen::Vector3f bearing;
  if (!cameras_[from].unproject(px, bearing)) return std::nullopt;
  const Eigen::Vector3d p_from = bearing.cast<double>().normalized() * depth_m;
  const Eigen::Vector3d p_to = T_c0_ci_[to].inverse() * (T_c0_ci_[from] * p_from);
  Eigen::Vector2f out;
  if (!cameras_[to].project(p_to.cast<float>(), out) || !out.allFinite()) return std::nullopt;
  return out;
}

std::vector<uint8_t> RigGeometry::cells_seen_by_cam0(std::size_t cam, const CellGrid& grid, double depth_m,
                                                     int cam0_width, int cam0_height) const {
  std::vector<uint8_t> seen(static_cast<std::size_t>(grid.num_cells()), 0);
  for (int cell = 0; cell < grid.num_cells(); ++cell) {
    const Eigen::Vector2f centre(static_cast<float>(grid.cell_x(cell)) + 0.5f * static_cast<float>(grid.cell_px),
                                 static_cast<float>(grid.cell_y(cell)) + 0.5f * static_cast<float>(grid.cell_px));
    const std::optional<Eigen::Vector2f> in_cam0 = reproject(centre, cam, 0, depth_m);
    if (in_cam0 && in_cam0->x() >= 0 && in_cam0->y() >= 0 && in_cam0->x() < static_cast<float>(cam0_width) &&
        in_cam0->y() < static_cast<float>(cam0_height)) {
      seen[static_cast<std::size_t>(cell)] = 1;
    }
  }
  return seen;
}

}  // namespace vkvio::frontend
