// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/backend/reprojection.hpp"

#include "vkvio/backend/stereographic.hpp"

namespace vkvio::backend {

// With b the host bearing, ρ the inverse distance and everything homogeneous (scaled by ρ):
//   X   = R_w_ch b + ρ c_h             world point (c = camera centres)
//   q_c = R_ct_w (X − ρ c_t)           in the target camera
// The IMU poses are perturbed as p ← p + δp, R ← Exp(δφ) R; with M = R_ct_w:
//   ∂q_c/∂δp_h = ρ M,   ∂q_c/∂δφ_h = −M [X − ρ p_wh]_×   (the host camera moves with its IMU)
//   ∂q_c/∂δp_t = −ρ M,  ∂q_c/∂δφ_t = M [X − ρ p_wt]_×
//   ∂q_c/∂u = M R_w_ch ∂b/∂u,  ∂q_c/∂ρ = M (c_h − c_t).

template <typename Scalar>
Eigen::Matrix<Scalar, 3, 1> landmark_in_target(const CameraPose<Scalar>& host, const CameraPose<Scalar>& target,
                                               const Eigen::Matrix<Scalar, 2, 1>& u, Scalar inverse_distance) {
  const Eigen::Matrix<Scalar, 3, 1> X = host.R_w_c * stereographic_unproject(u) + inverse_distance * host.c_w;
  return target.R_c_w * (X - inverse_distance * target.c_w);
}

template <typename Scalar>
bool reprojection_residual(const CameraPose<Scalar>& host, const CameraPose<Scalar>& target,
                           const camera::CameraModel<Scalar>& cam_target, const Eigen::Matrix<Scalar, 2, 1>& u,
                           Scalar inverse_distance, const Eigen::Matrix<Scalar, 2, 1>& z_px,
                           Eigen::Matrix<Scalar, 2, 1>& r_out, ReprojectionJacobians<Scalar>* jacobians) {
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;
  const Scalar rho = inverse_distance;
  Eigen::Matrix<Scalar, 3, 2> d_b_d_u;
  const Vec3 b = stereographic_unproject(u, jacobians != nullptr ? &d_b_d_u : nullptr);
  const Vec3 X = host.R_w_c * b + rho * host.c_w;
  const Vec3 q_c = target.R_c_w * (X - rho * target.c_w);

  Eigen::Matrix<Scalar, 2, 1> px;
  Eigen::Matrix<Scalar, 2, 3> d_px_d_q;
  if (!cam_target.project(q_c, px, jacobians != nullptr ? &d_px_d_q : nullptr)) return false;
  r_out = px - z_px;
  if (!r_out.allFinite()) return false;

  if (jacobians != nullptr) {
    const Eigen::Matrix<Scalar, 2, 3> A = d_px_d_q * target.R_c_w;
    jacobians->d_r_d_host.template leftCols<3>() = rho * A;
    jacobians->d_r_d_host.template rightCols<3>() = -A * SO3<Scalar>::hat(X - rho * host.p_w_i);
    jacobians->d_r_d_target.template leftCols<3>() = -rho * A;
    jacobians->d_r_d_target.template rightCols<3>() = A * SO3<Scalar>::hat(X - rho * target.p_w_i);
    jacobians->d_r_d_landmark.template leftCols<2>() = A * (host.R_w_c * d_b_d_u);
    jacobians->d_r_d_landmark.col(2) = A * (host.c_w - target.c_w);
    if (!jacobians->d_r_d_host.allFinite() || !jacobians->d_r_d_target.allFinite() ||
        !jacobians->d_r_d_landmark.allFinite()) {
      return false;
    }
  }
  return true;
}

template <typename Scalar>
Eigen::Matrix<Scalar, 3, 1> landmark_in_target(const ObservationGeometry<Scalar>& g,
                                               const Eigen::Matrix<Scalar, 2, 1>& u, Scalar inverse_distance) {
  return landmark_in_target(CameraPose<Scalar>::make(g.T_w_i_host, g.T_i_c_host),
                            CameraPose<Scalar>::make(g.T_w_i_target, g.T_i_c_target), u, inverse_distance);
}

template <typename Scalar>
bool reprojection_residual(const ObservationGeometry<Scalar>& g, const camera::CameraModel<Scalar>& cam_target,
                           const Eigen::Matrix<Scalar, 2, 1>& u, Scalar inverse_distance,
                           const Eigen::Matrix<Scalar, 2, 1>& z_px, Eigen::Matrix<Scalar, 2, 1>& r_out,
                           ReprojectionJacobians<Scalar>* jacobians) {
  return reprojection_residual(CameraPose<Scalar>::make(g.T_w_i_host, g.T_i_c_host),
                               CameraPose<Scalar>::make(g.T_w_i_target, g.T_i_c_target), cam_target, u,
                               inverse_distance, z_px, r_out, jacobians);
}

#define VKVIO_INSTANTIATE_REPROJECTION(Scalar)                                                                        \
  template Eigen::Matrix<Scalar, 3, 1> landmark_in_target(const ObservationGeometry<Scalar>&,                         \
                                                          const Eigen::Matrix<Scalar, 2, 1>&, Scalar);                \
  template bool reprojection_residual(const ObservationGeometry<Scalar>&, const camera::CameraModel<Scalar>&,         \
                                      const Eigen::Matrix<Scalar, 2, 1>&, Scalar, const Eigen::Matrix<Scalar, 2, 1>&, \
                                      Eigen::Matrix<Scalar, 2, 1>&, ReprojectionJacobians<Scalar>*);                  \
  template Eigen::Matrix<Scalar, 3, 1> landmark_in_target(const CameraPose<Scalar>&, const CameraPose<Scalar>&,       \
                                                          const Eigen::Matrix<Scalar, 2, 1>&, Scalar);                \
  template bool reprojection_residual(const CameraPose<Scalar>&, const CameraPose<Scalar>&,                           \
                                      const camera::CameraModel<Scalar>&, const Eigen::Matrix<Scalar, 2, 1>&, Scalar, \
                                      const Eigen::Matrix<Scalar, 2, 1>&, Eigen::Matrix<Scalar, 2, 1>&,               \
                                      ReprojectionJacobians<Scalar>*);
VKVIO_INSTANTIATE_REPROJECTION(float)
VKVIO_INSTANTIATE_REPROJECTION(double)
#undef VKVIO_INSTANTIATE_REPROJECTION

}  // namespace vkvio::backend
