// SPDX-License-Identifier: BSD-3-Clause
// Reprojection of a host-anchored landmark into a target camera, with analytic
// Jacobians w.r.t. the host and target IMU poses (δp, δφ) and the landmark (u, ρ).
#pragma once

#include <Eigen/Core>

#include "vkvio/camera/camera_model.hpp"
#include "vkvio/core/se3.hpp"

namespace vkvio::backend {

template <typename Scalar>
struct ReprojectionJacobians {
  Eigen::Matrix<Scalar, 2, 6> d_r_d_host;
  Eigen::Matrix<Scalar, 2, 6> d_r_d_target;
  Eigen::Matrix<Scalar, 2, 3> d_r_d_landmark;  ///< w.r.t. (u_x, u_y, ρ)
};

/// Host and target of one observation: IMU poses in the world and camera extrinsics.
template <typename Scalar>
struct ObservationGeometry {
  SE3<Scalar> T_w_i_host;
  SE3<Scalar> T_i_c_host;
  SE3<Scalar> T_w_i_target;
  SE3<Scalar> T_i_c_target;
};

/// One camera of one frame at one estimate, in the form the residual needs (cached per frame by
/// the linearisers, so each observation costs a few 3×3 products).
template <typename Scalar>
struct CameraPose {
  Eigen::Matrix<Scalar, 3, 3> R_c_w;
  Eigen::Matrix<Scalar, 3, 3> R_w_c;
  Eigen::Matrix<Scalar, 3, 1> c_w;    ///< camera centre in the world
  Eigen::Matrix<Scalar, 3, 1> p_w_i;  ///< IMU position in the world (the perturbed variable)

  static CameraPose make(const SE3<Scalar>& T_w_i, const SE3<Scalar>& T_i_c) {
    const SE3<Scalar> T_w_c = T_w_i * T_i_c;
    CameraPose p;
    p.R_w_c = T_w_c.rotation_matrix();
    p.R_c_w = p.R_w_c.transpose();
    p.c_w = T_w_c.translation();
    p.p_w_i = T_w_i.translation();
    return p;
  }
};

/// The core of the two overloads below.
template <typename Scalar>
bool reprojection_residual(const CameraPose<Scalar>& host, const CameraPose<Scalar>& target,
                           const camera::CameraModel<Scalar>& cam_target, const Eigen::Matrix<Scalar, 2, 1>& u,
                           Scalar inverse_distance, const Eigen::Matrix<Scalar, 2, 1>& z_px,
                           Eigen::Matrix<Scalar, 2, 1>& r_out, ReprojectionJacobians<Scalar>* jacobians = nullptr);

template <typename Scalar>
Eigen::Matrix<Scalar, 3, 1> landmark_in_target(const CameraPose<Scalar>& host, const CameraPose<Scalar>& target,
                                               const Eigen::Matrix<Scalar, 2, 1>& u, Scalar inverse_distance);

/// The landmark as homogeneous point (bearing, ρ) expressed in the target camera: scaled by ρ, so
/// it is finite for points at infinity. Projection only uses its direction.
template <typename Scalar>
Eigen::Matrix<Scalar, 3, 1> landmark_in_target(const ObservationGeometry<Scalar>& g,
                                               const Eigen::Matrix<Scalar, 2, 1>& u, Scalar inverse_distance);

/// r = π(landmark in target camera) − z in pixels. Returns false where the projection is invalid
/// (camera model domain or non-finite); r and the Jacobians are then unspecified.
template <typename Scalar>
bool reprojection_residual(const ObservationGeometry<Scalar>& g, const camera::CameraModel<Scalar>& cam_target,
                           const Eigen::Matrix<Scalar, 2, 1>& u, Scalar inverse_distance,
                           const Eigen::Matrix<Scalar, 2, 1>& z_px, Eigen::Matrix<Scalar, 2, 1>& r_out,
                           ReprojectionJacobians<Scalar>* jacobians = nullptr);

/// Huber weight on the pixel residual norm: 1 inside the threshold, threshold/|r| outside.
template <typename Scalar>
Scalar huber_weight(Scalar residual_norm, Scalar threshold) {
  return residual_norm <= threshold ? Scalar(1) : threshold / residual_norm;
}

}  // namespace vkvio::backend
