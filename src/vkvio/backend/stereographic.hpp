// SPDX-License-Identifier: BSD-3-Clause
// Stereographic parameterisation of unit bearings: a landmark's direction in its host
// camera is stored as a 2-vector u, which has no singularity except straight behind the camera.
#pragma once

#include <Eigen/Core>

namespace vkvio::backend {

/// u = (x, y) / (z + |p|); p need not be unit length (the map is scale invariant).
template <typename Scalar>
Eigen::Matrix<Scalar, 2, 1> stereographic_project(const Eigen::Matrix<Scalar, 3, 1>& p,
                                                  Eigen::Matrix<Scalar, 2, 3>* d_u_d_p = nullptr) {
  const Scalar norm = p.norm();
  const Scalar denom = p.z() + norm;
  const Eigen::Matrix<Scalar, 2, 1> u(p.x() / denom, p.y() / denom);
  if (d_u_d_p != nullptr) {
    // d(denom)/dp = e_z + p/|p|
    Eigen::Matrix<Scalar, 1, 3> d_denom = p.transpose() / norm;
    d_denom(2) += Scalar(1);
    d_u_d_p->setZero();
    (*d_u_d_p)(0, 0) = Scalar(1) / denom;
    (*d_u_d_p)(1, 1) = Scalar(1) / denom;
    d_u_d_p->row(0) -= (p.x() / (denom * denom)) * d_denom;
    d_u_d_p->row(1) -= (p.y() / (denom * denom)) * d_denom;
  }
  return u;
}

/// Unit bearing (s·u_x, s·u_y, s − 1) with s = 2 / (1 + |u|²).
template <typename Scalar>
Eigen::Matrix<Scalar, 3, 1> stereographic_unproject(const Eigen::Matrix<Scalar, 2, 1>& u,
                                                    Eigen::Matrix<Scalar, 3, 2>* d_b_d_u = nullptr) {
  const Scalar s = Scalar(2) / (Scalar(1) + u.squaredNorm());
  const Eigen::Matrix<Scalar, 3, 1> b(s * u.x(), s * u.y(), s - Scalar(1));
  if (d_b_d_u != nullptr) {
    // ds/du = −s² u
    const Eigen::Matrix<Scalar, 1, 2> d_s = -s * s * u.transpose();
    d_b_d_u->template topRows<2>() = s * Eigen::Matrix<Scalar, 2, 2>::Identity() + u * d_s;
    d_b_d_u->row(2) = d_s;
  }
  return b;
}

}  // namespace vkvio::backend
