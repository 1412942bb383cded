// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/backend/bias_random_walk.hpp"

#include <cmath>

#include "vkvio/core/error.hpp"

namespace vkvio::backend {

Eigen::Matrix<double, 6, 1> bias_random_walk_weights(double dt_s, const Eigen::Vector3d& gyro_bias_std,
                                                     const Eigen::Vector3d& accel_bias_std) {
  VKVIO_ENSURE(dt_s > 0, "bias random walk over a non-positive interval {} s", dt_s);
  VKVIO_ENSURE((gyro_bias_std.array() > 0).all() && (accel_bias_std.array() > 0).all(),
               "bias random-walk std must be positive (gyro {}, accel {})", gyro_bias_std.minCoeff(),
               accel_bias_std.minCoeff());
  const double inv_sqrt_dt = 1.0 / std::sqrt(dt_s);
  Eigen::Matrix<double, 6, 1> w;
  w.head<3>() = gyro_bias_std.cwiseInverse() * inv_sqrt_dt;
  w.tail<3>() = accel_bias_std.cwiseInverse() * inv_sqrt_dt;
  return w;
}

Eigen::Matrix<double, 6, 1> bias_random_walk_residual(const ImuState<double>& state0, const ImuState<double>& state1,
                                                      double dt_s, const Eigen::Vector3d& gyro_bias_std,
                                                      const Eigen::Vector3d& accel_bias_std,
                                                      Eigen::Matrix<double, 6, 15>* d_r_d_state0,
                                                      Eigen::Matrix<double, 6, 15>* d_r_d_state1) {
  const Eigen::Matrix<double, 6, 1> w = bias_random_walk_weights(dt_s, gyro_bias_std, accel_bias_std);
  Eigen::Matrix<double, 6, 1> r;
  r.head<3>() = state0.bias_gyro - state1.bias_gyro;
  r.tail<3>() = state0.bias_accel - state1.bias_accel;
  r = w.cwiseProduct(r);
  // Biases occupy tangent indices 9-14 in the order (gyro, accel), the same as the residual.
  if (d_r_d_state0 != nullptr) {
    d_r_d_state0->setZero();
    d_r_d_state0->block<6, 6>(0, 9) = w.asDiagonal();
  }
  if (d_r_d_state1 != nullptr) {
    d_r_d_state1->setZero();
    d_r_d_state1->block<6, 6>(0, 9) = -w.asDiagonal().toDenseMatrix();
  }
  return r;
}

}  // namespace vkvio::backend
