// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/backend/reprojection.hpp"

#include "vkvio/backend/stereographic.hpp"

namespace vkvio::backend {

// The chain, with b the host bearing and ρ the inverse distance (all homogeneous, scaled by ρ):
//   q_hi = R_ih b + ρ t_ih             host camera → host IMU
//   q_w  = R_wh q_hi + ρ p_wh          host IMU → world
//   d    = q_w − ρ p_wt
//   q_c  = R_it^T (R_wt^T d − ρ t_it)  world → target IMU → target camera
// Perturbing p ← p + δp and R ← Exp(δφ) R gives, with M = R_it^T R_wt^T:
//   ∂q_c/∂δp_h = ρ M,  ∂q_c/∂δφ_h = −M [R_wh q_hi]_×,  ∂q_c/∂δp_t = −ρ M,  ∂q_c/∂δφ_t = M [d]_×.

template <typename Scalar>
Eigen::Matrix<Scalar, 3, 1> landmark_in_target(const ObservationGeometry<Scalar>& g, const Eigen::Matrix<Scalar, 2, 1>& u,
                                               Scalar inverse_distance) {
  const Scalar rho = inverse_distance;
  const Eigen::Matrix<Scalar, 3, 1> b = stereographic_unproject(u);
  const Eigen::Matrix<Scalar, 3, 1> q_hi = g.T_i_c_host.so3() * b + rho * g.T_i_c_host.translation();
  const Eigen::Matrix<Scalar, 3, 1> q_w = g.T_w_i_host.so3() * q_hi + rho * g.T_w_i_host.translation();
  const Eigen::Matrix<Scalar, 3, 1> d = q_w - rho * g.T_w_i_target.translation();
  const Eigen::Matrix<Scalar, 3, 1> q_ti = g.T_w_i_target.so3().inverse() * d;
  return g.T_i_c_target.so3().inverse() * (q_ti - rho * g.T_i_c_target.translation());
}

template <typename Scalar>
bool reprojection_residual(const ObservationGeometry<Scalar>& g, const camera::CameraModel<Scalar>& cam_target,
                           const Eigen::Matrix<Scalar, 2, 1>& u, Scalar inverse_distance,
                           const Eigen::Matrix<Scalar, 2, 1>& z_px, Eigen::Matrix<Scalar, 2, 1>& r_out,
                           ReprojectionJacobians<Scalar>* jacobians) {
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;
  using Mat3 = Eigen::Matrix<Scalar, 3, 3>;
  const Scalar rho = inverse_distance;
  Eigen::Matrix<Scalar, 3, 2> d_b_d_u;
  const Vec3 b = stereographic_unproject(u, jacobians != nullptr ? &d_b_d_u : nullptr);

  const Mat3 R_ih = g.T_i_c_host.rotation_matrix();
  const Mat3 R_wh = g.T_w_i_host.rotation_matrix();
  const Mat3 R_wt = g.T_w_i_target.rotation_matrix();
  const Mat3 R_it = g.T_i_c_target.rotation_matrix();
  const Vec3 q_hi = R_ih * b + rho * g.T_i_c_host.translation();
  const Vec3 q_hw = R_wh * q_hi;  // host-IMU point rotated into the world
  const Vec3 d = q_hw + rho * (g.T_w_i_host.translation() - g.T_w_i_target.translation());
  const Mat3 M = R_it.transpose() * R_wt.transpose();
  const Vec3 q_c = M * d - rho * (R_it.transpose() * g.T_i_c_target.translation());

  Eigen::Matrix<Scalar, 2, 1> px;
  Eigen::Matrix<Scalar, 2, 3> d_px_d_q;
  if (!cam_target.project(q_c, px, jacobians != nullptr ? &d_px_d_q : nullptr)) return false;
  r_out = px - z_px;
  if (!r_out.allFinite()) return false;

  if (jacobians != nullptr) {
    const Eigen::Matrix<Scalar, 2, 3> A = d_px_d_q * M;
    jacobians->d_r_d_host.template leftCols<3>() = rho * A;
    jacobians->d_r_d_host.template rightCols<3>() = -A * SO3<Scalar>::hat(q_hw);
    jacobians->d_r_d_target.template leftCols<3>() = -rho * A;
    jacobians->d_r_d_target.template rightCols<3>() = A * SO3<Scalar>::hat(d);
    jacobians->d_r_d_landmark.template leftCols<2>() = A * (R_wh * R_ih * d_b_d_u);
    const Vec3 d_q_d_rho = M * (R_wh * g.T_i_c_host.translation() + g.T_w_i_host.translation() -
                                g.T_w_i_target.translation()) -
                           R_it.transpose() * g.T_i_c_target.translation();
    jacobians->d_r_d_landmark.col(2) = d_px_d_q * d_q_d_rho;
    if (!jacobians->d_r_d_host.allFinite() || !jacobians->d_r_d_target.allFinite() ||
        !jacobians->d_r_d_landmark.allFinite()) {
      return false;
    }
  }
  return true;
}

#define VKVIO_INSTANTIATE_REPROJECTION(Scalar)                                                                   \
  template Eigen::Matrix<Scalar, 3, 1> landmark_in_target(const ObservationGeometry<Scalar>&,                   \
                                                          const Eigen::Matrix<Scalar, 2, 1>&, Scalar);          \
  template bool reprojection_residual(const ObservationGeometry<Scalar>&, const camera::CameraModel<Scalar>&,   \
                                      const Eigen::Matrix<Scalar, 2, 1>&, Scalar,                               \
                                      const Eigen::Matrix<Scalar, 2, 1>&, Eigen::Matrix<Scalar, 2, 1>&,         \
                                      ReprojectionJacobians<Scalar>*);
VKVIO_INSTANTIATE_REPROJECTION(float)
VKVIO_INSTANTIATE_REPROJECTION(double)
#undef VKVIO_INSTANTIATE_REPROJECTION

}  // namespace vkvio::backend
