// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/backend/bias_random_walk.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "vkvio/core/error.hpp"

namespace vkvio::backend {
namespace {

using Vec3 = Eigen::Vector3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;

TEST(BiasRandomWalk, ResidualIsTheWhitenedBiasDifference) {
  ImuState<double> s0, s1;
  s0.bias_gyro = Vec3(0.01, -0.02, 0.03);
  s1.bias_gyro = Vec3(0.011, -0.018, 0.03);
  s0.bias_accel = Vec3(0.1, 0.2, -0.1);
  s1.bias_accel = Vec3(0.1, 0.19, -0.12);
  const Vec3 gyro_std = Vec3::Constant(1e-4);
  const Vec3 accel_std(1e-3, 2e-3, 3e-3);
  const double dt = 0.05;
  const Vec6 r = bias_random_walk_residual(s0, s1, dt, gyro_std, accel_std);
  // Variance σ²·Δt per axis: whitening 1/(σ·√Δt).
  EXPECT_NEAR(r(0), -0.001 / (1e-4 * std::sqrt(dt)), 1e-9);
  EXPECT_NEAR(r(1), -0.002 / (1e-4 * std::sqrt(dt)), 1e-9);
  EXPECT_NEAR(r(2), 0.0, 1e-12);
  EXPECT_NEAR(r(4), 0.01 / (2e-3 * std::sqrt(dt)), 1e-9);
  EXPECT_NEAR(r(5), 0.02 / (3e-3 * std::sqrt(dt)), 1e-9);
}

TEST(BiasRandomWalk, JacobiansMatchNumericalDifferentiation) {
  ImuState<double> s0, s1;
  s0.T_world_imu = SE3d(SO3d::exp(Vec3(0.1, 0.2, 0.3)), Vec3(1, 2, 3));
  s1.bias_gyro = Vec3(0.001, 0.002, 0.003);
  s1.bias_accel = Vec3(-0.01, 0.02, 0.03);
  const Vec3 gyro_std = Vec3::Constant(1e-4);
  const Vec3 accel_std = Vec3::Constant(1e-3);
  Eigen::Matrix<double, 6, 15> J0, J1;
  bias_random_walk_residual(s0, s1, 0.1, gyro_std, accel_std, &J0, &J1);
  constexpr double kStep = 1e-6;
  for (int j = 0; j < 15; ++j) {
    Eigen::Matrix<double, 15, 1> inc = Eigen::Matrix<double, 15, 1>::Zero();
    inc(j) = kStep;
    for (int which = 0; which < 2; ++which) {
      ImuState<double> a0 = s0, b0 = s0, a1 = s1, b1 = s1;
      (which == 0 ? a0 : a1).apply_increment(inc);
      (which == 0 ? b0 : b1).apply_increment(-inc);
      const Vec6 num = (bias_random_walk_residual(a0, a1, 0.1, gyro_std, accel_std) -
                        bias_random_walk_residual(b0, b1, 0.1, gyro_std, accel_std)) /
                       (2 * kStep);
      // The residual is linear: differences are exact up to rounding (weights ~3e4).
      const Vec6 analytic = which == 0 ? Vec6(J0.col(j)) : Vec6(J1.col(j));
      EXPECT_LT((num - analytic).cwiseAbs().maxCoeff(), 1e-4) << "column " << j << " state " << which;
    }
  }
}

TEST(BiasRandomWalk, RejectsANonPositiveInterval) {
  ImuState<double> s;
  EXPECT_THROW(bias_random_walk_residual(s, s, 0.0, Vec3::Ones(), Vec3::Ones()), Error);
}

}  // namespace
}  // namespace vkvio::backend
