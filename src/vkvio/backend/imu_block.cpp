// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/backend/imu_block.hpp"

#include "vkvio/backend/bias_random_walk.hpp"

namespace vkvio::backend {
namespace {

double delta_t_s(const ImuPreintegration& preint) { return static_cast<double>(preint.delta_t_ns()) * 1e-9; }

Eigen::Matrix<double, 15, 1> whitened_residual(const ImuPreintegration& preint,
                                               const Eigen::Matrix<double, 9, 9>& sqrt_info, const ImuState<double>& a,
                                               const ImuState<double>& b, const Eigen::Vector3d& g,
                                               const BiasRandomWalk& walk) {
  Eigen::Matrix<double, 15, 1> r;
  r.head<9>() = sqrt_info * preint.residual(a, b, g);
  r.tail<6>() = bias_random_walk_residual(a, b, delta_t_s(preint), walk.gyro_bias_std, walk.accel_bias_std);
  return r;
}

}  // namespace

template <typename Scalar>
ImuBlockLinearization<Scalar> linearize_imu_block(const ImuPreintegration& preint,
                                                  const Eigen::Matrix<double, 9, 9>& sqrt_info,
                                                  const StateVar<Scalar>& s0, const StateVar<Scalar>& s1,
                                                  const Eigen::Vector3d& gravity_world, const BiasRandomWalk& walk) {
  const ImuState<double> lin0 = to_double(s0.lin);
  const ImuState<double> lin1 = to_double(s1.lin);
  ImuPreintegration::Mat9x15 d0;
  ImuPreintegration::Mat9x15 d1;
  preint.residual(lin0, lin1, gravity_world, &d0, &d1);
  Eigen::Matrix<double, 6, 15> w0;
  Eigen::Matrix<double, 6, 15> w1;
  bias_random_walk_residual(lin0, lin1, delta_t_s(preint), walk.gyro_bias_std, walk.accel_bias_std, &w0, &w1);

  Eigen::Matrix<double, 15, 30> J;
  J.block<9, 15>(0, 0) = sqrt_info * d0;
  J.block<9, 15>(0, 15) = sqrt_info * d1;
  J.block<6, 15>(9, 0) = w0;
  J.block<6, 15>(9, 15) = w1;
  ImuBlockLinearization<Scalar> out;
  out.J = J.cast<Scalar>();
  out.r = whitened_residual(preint, sqrt_info, to_double(s0.current()), to_double(s1.current()), gravity_world, walk)
              .template cast<Scalar>();
  return out;
}

template <typename Scalar>
double imu_block_cost(const ImuPreintegration& preint, const Eigen::Matrix<double, 9, 9>& sqrt_info,
                      const StateVar<Scalar>& s0, const StateVar<Scalar>& s1, const Eigen::Vector3d& gravity_world,
                      const BiasRandomWalk& walk) {
  return 0.5 *
         whitened_residual(preint, sqrt_info, to_double(s0.current()), to_double(s1.current()), gravity_world, walk)
             .squaredNorm();
}

#define VKVIO_INSTANTIATE_IMU_BLOCK(Scalar)                                                                           \
  template ImuBlockLinearization<Scalar> linearize_imu_block(                                                         \
      const ImuPreintegration&, const Eigen::Matrix<double, 9, 9>&, const StateVar<Scalar>&, const StateVar<Scalar>&, \
      const Eigen::Vector3d&, const BiasRandomWalk&);                                                                 \
  template double imu_block_cost(const ImuPreintegration&, const Eigen::Matrix<double, 9, 9>&,                        \
                                 const StateVar<Scalar>&, const StateVar<Scalar>&, const Eigen::Vector3d&,            \
                                 const BiasRandomWalk&);
VKVIO_INSTANTIATE_IMU_BLOCK(float)
VKVIO_INSTANTIATE_IMU_BLOCK(double)
#undef VKVIO_INSTANTIATE_IMU_BLOCK

}  // namespace vkvio::backend
