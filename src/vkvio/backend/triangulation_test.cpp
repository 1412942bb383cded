// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/backend/triangulation.hpp"

#include <gtest/gtest.h>

namespace vkvio::backend {
namespace {

TEST(Triangulation, RecoversKnownPointFromStereoPair) {
  // Camera 1 is 0.11 m to the right of camera 0 and slightly rotated (EuRoC-like baseline).
  const SE3d T_0_1(SO3d::exp(Eigen::Vector3d(0.01, -0.02, 0.005)), Eigen::Vector3d(0.11, 0.002, -0.001));
  const Eigen::Vector3d p0(0.4, -0.3, 2.5);
  const Eigen::Vector3d p1 = T_0_1.inverse() * p0;
  const TriangulatedPoint<double> t = triangulate_dlt<double>(p0.normalized(), p1.normalized(), T_0_1);
  EXPECT_NEAR((t.bearing - p0.normalized()).norm(), 0, 1e-9);
  EXPECT_NEAR(t.inverse_distance, 1.0 / p0.norm(), 1e-9);
}

TEST(Triangulation, FloatAgreesWithDouble) {
  const SE3d T_0_1(SO3d::exp(Eigen::Vector3d(0.1, 0.05, -0.1)), Eigen::Vector3d(-0.3, 0.1, 0.2));
  const Eigen::Vector3d p0(-1.0, 0.5, 4.0);
  const Eigen::Vector3d p1 = T_0_1.inverse() * p0;
  const TriangulatedPoint<float> t =
      triangulate_dlt<float>(p0.normalized().cast<float>(), p1.normalized().cast<float>(), T_0_1.cast<float>());
  EXPECT_NEAR(t.inverse_distance, 1.0 / p0.norm(), 1e-5);  // float inputs: ~1e-7 relative on bearings
}

TEST(Triangulation, PointBehindBothCamerasGivesNegativeInverseDistance) {
  // Bearings that only intersect behind the cameras: the caller's (0, 3) test must reject them.
  const SE3d T_0_1(SO3d(), Eigen::Vector3d(0.2, 0, 0));
  const Eigen::Vector3d p_behind(0.1, 0, -3.0);
  const Eigen::Vector3d f0 = -p_behind.normalized();
  const Eigen::Vector3d f1 = -(T_0_1.inverse() * p_behind).normalized();
  const TriangulatedPoint<double> t = triangulate_dlt<double>(f0, f1, T_0_1);
  EXPECT_GT(t.bearing.dot(f0), 0);  // oriented towards the host bearing
  EXPECT_LT(t.inverse_distance, 0);
}

TEST(Triangulation, ParallelRaysGiveInverseDistanceNearZero) {
  const SE3d T_0_1(SO3d(), Eigen::Vector3d(0.1, 0, 0));
  const Eigen::Vector3d f(0.1, 0.2, 1.0);
  const TriangulatedPoint<double> t = triangulate_dlt<double>(f.normalized(), f.normalized(), T_0_1);
  EXPECT_NEAR(t.inverse_distance, 0, 1e-9);
}

}  // namespace
}  // namespace vkvio::backend
