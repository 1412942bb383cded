// SPDX-License-Identifier: BSD-3-Clause
// The calibration-dependent parts of the frontend, shared by both implementations: epipolar
// check against cam0, reprojection at a depth guess for matching and
// the non-overlap cell masks.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "vkvio/camera/calibration.hpp"
#include "vkvio/camera/camera_model.hpp"
#include "vkvio/core/se3.hpp"
#include "vkvio/frontend/cell_grid.hpp"

namespace vkvio::frontend {

class RigGeometry {
 public:
  /// Throws vkvio::Error when the calibration has no camera or mismatched array sizes.
  explicit RigGeometry(const camera::Calibration& calibration);

  [[nodiscard]] std::size_t num_cameras() const { return cameras_.size(); }
  [[nodiscard]] const camera::CameraModel<float>& camera(std::size_t cam) const { return cameras_[cam]; }
  /// Pose of camera `cam` in cam0's frame: p_c0 = T_c0_ci · p_ci.
  [[nodiscard]] const SE3d& T_c0_ci(std::size_t cam) const { return T_c0_ci_[cam]; }

  /// |f0ᵀ E f_i| with E = [t̂]× R from T_c0_ci (t normalised), f the unit bearings; std::nullopt
  /// when either pixel does not unproject. For a camera at cam0's optical centre (no baseline, no
  /// epipolar plane) the error is the sine of the angle between the two rays (1 if opposite).
  [[nodiscard]] std::optional<float> epipolar_error(const Eigen::Vector2f& px0, std::size_t cam,
                                                    const Eigen::Vector2f& px_cam) const;

  /// Pixel of camera `to` seeing the point at distance `depth_m` along the ray of `px` in `from`.
  [[nodiscard]] std::optional<Eigen::Vector2f> reproject(const Eigen::Vector2f& px, std::size_t from, std::size_t to,
                                                         double depth_m) const;

  /// For camera `cam` ≥ 1: 1 for every cell of `grid` whose centre, at `depth_m`, projects inside
  /// cam0's image [0, w0) × [0, h0); those cells are left to cam0 (detections there would be
  /// matched from cam0 anyway).
  [[nodiscard]] std::vector<uint8_t> cells_seen_by_cam0(std::size_t cam, const CellGrid& grid, double depth_m,
                                                        int cam0_width, int cam0_height) const;

 private:
  std::vector<camera::CameraModel<float>> cameras_;
  std::vector<SE3d> T_c0_ci_;
  std::vector<Eigen::Matrix3d> essential_;  ///< per camera; zero for cam0 and zero-baseline cameras
};

}  // namespace vkvio::frontend
