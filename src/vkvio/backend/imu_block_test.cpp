// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/backend/imu_block.hpp"

#include <gtest/gtest.h>

#include <random>

namespace vkvio::backend {
namespace {

using Vec15 = Eigen::Matrix<double, 15, 1>;

struct Fixture {
  ImuPreintegration preint{0, Eigen::Vector3d(0.01, -0.02, 0.005), Eigen::Vector3d(0.1, 0.05, -0.08)};
  Eigen::Matrix<double, 9, 9> sqrt_info;
  StateVar<double> s0;
  StateVar<double> s1;
  Eigen::Vector3d g{0, 0, -9.81};
  BiasRandomWalk walk;

  Fixture() {
    for (int k = 1; k <= 10; ++k) {
      preint.integrate(k * 5'000'000, Eigen::Vector3d(0.3, -0.2, 0.5 + 0.01 * k), Eigen::Vector3d(0.5, -0.3, 9.9),
                       Eigen::Vector3d::Constant(1e-3), Eigen::Vector3d::Constant(1e-5));
    }
    sqrt_info = preint.sqrt_information();
    s0.lin.T_world_imu = SE3d(SO3d::exp(Eigen::Vector3d(0.1, -0.2, 0.3)), Eigen::Vector3d(1, 2, 3));
    s0.lin.v_world_imu = Eigen::Vector3d(0.5, -0.1, 0.2);
    s0.lin.bias_gyro = Eigen::Vector3d(0.012, -0.018, 0.004);
    s0.lin.bias_accel = Eigen::Vector3d(0.09, 0.06, -0.07);
    s1.lin = preint.predict(s0.lin, g);
    s1.lin.t_ns = 50'000'000;
    // Off the prediction, so the residual is not zero.
    Vec15 off;
    off << 0.01, -0.02, 0.005, 0.003, -0.002, 0.004, 0.02, 0.01, -0.01, 1e-3, -2e-3, 1e-3, 0.01, -0.01, 0.02;
    s1.lin.apply_increment(off);
  }
};

TEST(ImuBlock, JacobiansMatchNumericalDifferencesOfTheWhitenedResidual) {
  Fixture f;
  const ImuBlockLinearization<double> lin = linearize_imu_block(f.preint, f.sqrt_info, f.s0, f.s1, f.g, f.walk);
  const double h = 1e-6;
  for (int state = 0; state < 2; ++state) {
    for (int k = 0; k < 15; ++k) {
      Vec15 d = Vec15::Zero();
      d(k) = h;
      Fixture plus = f;
      Fixture minus = f;
      (state == 0 ? plus.s0 : plus.s1).apply_increment(d);
      (state == 0 ? minus.s0 : minus.s1).apply_increment(-d);
      const auto rp = linearize_imu_block(f.preint, f.sqrt_info, plus.s0, plus.s1, f.g, f.walk).r;
      const auto rm = linearize_imu_block(f.preint, f.sqrt_info, minus.s0, minus.s1, f.g, f.walk).r;
      const Eigen::Matrix<double, 15, 1> num = (rp - rm) / (2 * h);
      const Eigen::Matrix<double, 15, 1> ana = lin.J.col(15 * state + k);
      // Whitened entries reach ~1e4; central differences are good to ~1e-6 relative here.
      EXPECT_LT((num - ana).norm(), 1e-4 * (1 + ana.norm())) << "state " << state << " column " << k;
    }
  }
}

TEST(ImuBlock, LinearisedStateKeepsFirstEstimateJacobians) {
  Fixture f;
  const ImuBlockLinearization<double> at_lin = linearize_imu_block(f.preint, f.sqrt_info, f.s0, f.s1, f.g, f.walk);
  Fixture moved = f;
  moved.s0.linearized = true;
  Vec15 d;
  d << 0.05, 0.02, -0.03, 0.01, 0.02, -0.01, 0.1, 0.0, 0.05, 1e-3, 0, 0, 0, 1e-2, 0;
  moved.s0.apply_increment(d);  // accumulates in delta, the linearisation point stays
  const ImuBlockLinearization<double> fej = linearize_imu_block(f.preint, f.sqrt_info, moved.s0, moved.s1, f.g, f.walk);
  EXPECT_EQ(fej.J, at_lin.J);
  EXPECT_GT((fej.r - at_lin.r).norm(), 1.0);  // the residual follows the current estimate
  EXPECT_NEAR(imu_block_cost(f.preint, f.sqrt_info, moved.s0, moved.s1, f.g, f.walk), 0.5 * fej.r.squaredNorm(),
              1e-9 * fej.r.squaredNorm());
}

}  // namespace
}  // namespace vkvio::backend
