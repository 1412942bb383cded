// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/backend/imu_block.hpp"

#include <cmath>

namespace vkvio::backend {
namespace {

/// Per-axis weights 1/(σ_b √Δt) of the gyro (0-2) and accel (3-5) bias walk.
Eigen::Matrix<double, 6, 1> bias_walk_weights(const ImuPreintegration& preint, const BiasRandomWalk& walk) {
  const double dt_s = static_cast<double>(preint.delta_t_ns()) * 1e-9;
  const double sqrt_dt = std::sqrt(std::max(dt_s, 1e-9));
  Eigen::Matrix<double, 6, 1> w;
  w.head<3>() = walk.gyro_bias_std.cwiseInverse() / sqrt_dt;
  w.tail<3>() = walk.accel_bias_std.cwiseInverse() / sqrt_dt;
  return w;
}

Eigen::Matrix<double, 15, 1> whitened_residual(const ImuPreintegration& preint, const Eigen::Matrix<double, 9, 9>& sqrt_info,
                                               const ImuState<double>& a, const ImuState<double>& b,
                                               const Eigen::Vector3d& g, const Eigen::Matrix<double, 6, 1>& w) {
  Eigen::Matrix<double, 15, 1> r;
  r.head<9>() = sqrt_info * preint.residual(a, b, g);
  r.segment<3>(9) = w.head<3>().cwiseProduct(a.bias_gyro - b.bias_gyro);
  r.segment<3>(12) = w.tail<3>().cwiseProduct(a.bias_accel - b.bias_accel);
  return r;
}

}  // namespace

template <typename Scalar>
ImuBlockLinearization<Scalar> linearize_imu_block(const ImuPreintegration& preint, const Eigen::Matrix<double, 9, 9>& sqrt_info,
                                                  const StateVar<Scalar>& s0, const StateVar<Scalar>& s1,
                                                  const Eigen::Vector3d& gravity_world, const BiasRandomWalk& walk) {
  const Eigen::Matrix<double, 6, 1> w = bias_walk_weights(preint, walk);
  const ImuState<double> lin0 = to_double(s0.lin);
  const ImuState<double> lin1 = to_double(s1.lin);
  ImuPreintegration::Mat9x15 d0;
  ImuPreintegration::Mat9x15 d1;
  preint.residual(lin0, lin1, gravity_world, &d0, &d1);

  Eigen::Matrix<double, 15, 30> J = Eigen::Matrix<double, 15, 30>::Zero();
  J.block<9, 15>(0, 0) = sqrt_info * d0;
  J.block<9, 15>(0, 15) = sqrt_info * d1;
  for (int k = 0; k < 6; ++k) {
    J(9 + k, 9 + k) = w(k);
    J(9 + k, 15 + 9 + k) = -w(k);
  }
  ImuBlockLinearization<Scalar> out;
  out.J = J.cast<Scalar>();
  out.r = whitened_residual(preint, sqrt_info, to_double(s0.current()), to_double(s1.current()), gravity_world, w)
              .template cast<Scalar>();
  return out;
}

template <typename Scalar>
double imu_block_cost(const ImuPreintegration& preint, const Eigen::Matrix<double, 9, 9>& sqrt_info,
                      const StateVar<Scalar>& s0, const StateVar<Scalar>& s1, const Eigen::Vector3d& gravity_world,
                      const BiasRandomWalk& walk) {
  const Eigen::Matrix<double, 6, 1> w = bias_walk_weights(preint, walk);
  return 0.5 * whitened_residual(preint, sqrt_info, to_double(s0.current()), to_double(s1.current()), gravity_world, w)
                   .squaredNorm();
}

#define VKVIO_INSTANTIATE_IMU_BLOCK(Scalar)                                                                     \
  template ImuBlockLinearization<Scalar> linearize_imu_block(const ImuPreintegration&,                        \
                                                             const Eigen::Matrix<double, 9, 9>&,              \
                                                             const StateVar<Scalar>&, const StateVar<Scalar>&, \
                                                             const Eigen::Vector3d&, const BiasRandomWalk&);  \
  template double imu_block_cost(const ImuPreintegration&, const Eigen::Matrix<double, 9, 9>&,                 \
                                 const StateVar<Scalar>&, const StateVar<Scalar>&, const Eigen::Vector3d&,     \
                                 const BiasRandomWalk&);
VKVIO_INSTANTIATE_IMU_BLOCK(float)
VKVIO_INSTANTIATE_IMU_BLOCK(double)
#undef VKVIO_INSTANTIATE_IMU_BLOCK

}  // namespace vkvio::backend
