// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/backend/stereographic.hpp"

#include <gtest/gtest.h>

#include <random>

namespace vkvio::backend {
namespace {

TEST(Stereographic, RoundTripRecoversUnitBearing) {
  std::mt19937 rng(1);
  std::normal_distribution<double> n(0, 1);
  for (int i = 0; i < 100; ++i) {
    Eigen::Vector3d p(n(rng), n(rng), n(rng));
    if (p.z() < -0.9 * p.norm()) continue;  // the map is singular straight behind the camera
    const Eigen::Vector3d b = stereographic_unproject<double>(stereographic_project<double>(p));
    EXPECT_NEAR((b - p.normalized()).norm(), 0, 1e-12);
  }
}

TEST(Stereographic, JacobiansMatchCentralDifferences) {
  std::mt19937 rng(2);
  std::normal_distribution<double> n(0, 1);
  const double h = 1e-6;
  for (int i = 0; i < 20; ++i) {
    const Eigen::Vector3d p(n(rng), n(rng), 1.5 + n(rng) * 0.3);
    Eigen::Matrix<double, 2, 3> J;
    stereographic_project<double>(p, &J);
    for (int k = 0; k < 3; ++k) {
      Eigen::Vector3d dp = Eigen::Vector3d::Zero();
      dp(k) = h;
      const Eigen::Vector2d num =
          (stereographic_project<double>(p + dp) - stereographic_project<double>(p - dp)) / (2 * h);
      EXPECT_NEAR((num - J.col(k)).norm(), 0, 1e-8) << "project, column " << k;  // O(h²) + rounding
    }
    const Eigen::Vector2d u(n(rng), n(rng));
    Eigen::Matrix<double, 3, 2> Ju;
    stereographic_unproject<double>(u, &Ju);
    for (int k = 0; k < 2; ++k) {
      Eigen::Vector2d du = Eigen::Vector2d::Zero();
      du(k) = h;
      const Eigen::Vector3d num =
          (stereographic_unproject<double>(u + du) - stereographic_unproject<double>(u - du)) / (2 * h);
      EXPECT_NEAR((num - Ju.col(k)).norm(), 0, 1e-8) << "unproject, column " << k;
    }
  }
}

}  // namespace
}  // namespace vkvio::backend
