// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/backend/static_init.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "vkvio/core/error.hpp"

namespace vkvio::backend {
namespace {

using Vec3 = Eigen::Vector3d;

TEST(StaticInit, OrientationTakesTheAccelerometerOntoPlusZ) {
  for (const Vec3& a : {Vec3(9.08, 0.13, -3.69), Vec3(0, 0, 9.81), Vec3(0.1, -9.7, 0.5), Vec3(1, 2, -9.5)}) {
    const SO3d R = gravity_aligned_orientation(a);
    EXPECT_LT(((R * a).normalized() - Vec3::UnitZ()).norm(), 1e-12) << a.transpose();
    // Minimal: the rotation axis is ⟂ to both vectors and the angle is the angle between them.
    const Vec3 omega = R.log();
    const double angle = std::acos(std::clamp(a.normalized().z(), -1.0, 1.0));
    EXPECT_NEAR(omega.norm(), angle, 1e-9);
    if (angle > 1e-9) {
      EXPECT_NEAR(omega.dot(a), 0.0, 1e-9);
      EXPECT_NEAR(omega.z(), 0.0, 1e-9);
    }
  }
}

TEST(StaticInit, UpsideDownIsAHalfTurn) {
  const SO3d R = gravity_aligned_orientation(Vec3(0, 0, -9.81));
  EXPECT_LT(((R * Vec3(0, 0, -1)) - Vec3::UnitZ()).norm(), 1e-12);
  EXPECT_NEAR(R.log().norm(), M_PI, 1e-9);
}

TEST(StaticInit, RejectsAVectorWithoutDirection) {
  EXPECT_THROW(gravity_aligned_orientation(Vec3::Zero()), Error);
  EXPECT_THROW(gravity_aligned_orientation(Vec3(NAN, 0, 9.81)), Error);
}

TEST(StaticInit, FirstStateUsesTheFirstSampleAtOrAfterTheFrame) {
  camera::ImuCalibration calib;
  calib.calib_accel_bias.head<3>() = Vec3(0.1, -0.2, 0.05);  // calibrated = raw − b (M = 0)
  std::vector<ImuSample> samples;
  samples.push_back({100, Vec3::Zero(), Vec3(9.81, 0, 0)});
  samples.push_back({200, Vec3::Zero(), Vec3(0.1, 9.81 - 0.2, 0.05)});   // → (0, 9.81, 0) calibrated
  samples.push_back({300, Vec3::Zero(), Vec3(0.1, -0.2, 9.81 + 0.05)});  // → (0, 0, 9.81)
  const auto state = static_initial_state(samples, 150, calib, Vec3(0.01, 0, 0), Vec3(0, 0.02, 0));
  ASSERT_TRUE(state.has_value());
  EXPECT_EQ(state->t_ns, 150);
  EXPECT_LT((state->T_world_imu.so3() * Vec3::UnitY() - Vec3::UnitZ()).norm(), 1e-9);
  EXPECT_TRUE(state->T_world_imu.translation().isZero(0.0));
  EXPECT_TRUE(state->v_world_imu.isZero(0.0));
  EXPECT_EQ(state->bias_gyro, Vec3(0.01, 0, 0));
  EXPECT_EQ(state->bias_accel, Vec3(0, 0.02, 0));
  // A sample exactly at the frame time is taken; none after it means "not yet".
  EXPECT_LT((static_initial_state(samples, 300, calib)->T_world_imu.so3() * Vec3::UnitZ() - Vec3::UnitZ()).norm(),
            1e-9);
  EXPECT_FALSE(static_initial_state(samples, 301, calib).has_value());
}

}  // namespace
}  // namespace vkvio::backend
