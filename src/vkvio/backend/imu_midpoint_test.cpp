// SPDX-License-Identifier: BSD-3-Clause
// BackendConfig::imu_midpoint: a preintegration step takes the samples' value at its midpoint
// instead of Basalt's sample at its end held over it (docs/accuracy.md).
#include <gtest/gtest.h>

#include <cmath>

#include "vkvio/backend/simulated_world.hpp"
#include "vkvio/backend/sqrt_vio_estimator.hpp"

namespace vkvio::backend {
namespace {

constexpr int64_t kMs = 1'000'000;

/// The x velocity change the estimator preintegrates between frames at t0 and t1 (not on a
/// sample) from a 200 Hz IMU that reads an x acceleration ramping at `jerk` m/s³, no rotation.
double preintegrated_dv_x(bool midpoint, double jerk_m_s3, int64_t t0_ns, int64_t t1_ns) {
  SimulatedWorldConfig world_cfg;
  world_cfg.duration_s = 1.0;
  world_cfg.num_points = 10;
  const SimulatedWorld world = make_simulated_world(world_cfg);  // only its calibration is used
  BackendConfig config;
  config.imu_midpoint = midpoint;
  config.use_double = true;
  SqrtVioEstimator<double> estimator(config, world.calib);
  for (int k = 0; k <= 40; ++k) {
    ImuSample s;
    s.t_ns = k * 5 * kMs;
    s.accel_m_s2 = Eigen::Vector3d(jerk_m_s3 * static_cast<double>(s.t_ns) * 1e-9, 0.0, 9.81);
    estimator.add_imu(s);
  }
  FrameObservations frame;
  frame.cams.resize(world.calib.cameras.size());
  frame.t_ns = t0_ns;
  estimator.add_frame(frame);
  frame.t_ns = t1_ns;
  estimator.add_frame(frame);
  return estimator.window().imu_factors.at(t0_ns).preint.delta_v().x();
}

TEST(ImuMidpoint, AnAccelerationRampIntegratesExactlyAtTheMidpoint) {
  // Frames between samples: the first step starts and the last one ends off the sample grid.
  const int64_t t0_ns = 21 * kMs, t1_ns = 72 * kMs;
  const double jerk = 10.0;
  const double t0 = 0.021, t1 = 0.072;
  const double exact = 0.5 * jerk * (t1 * t1 - t0 * t0);  // ∫ jerk·t dt
  // Linear in time between samples: the midpoint value times the step is the step's integral.
  EXPECT_NEAR(preintegrated_dv_x(true, jerk, t0_ns, t1_ns), exact, 1e-12);
  // Holding the end sample reads the ramp up to one sample period late, on average half of one:
  // jerk · 2.5 ms · 51 ms ≈ 1.3e-3 m/s too much.
  const double held = preintegrated_dv_x(false, jerk, t0_ns, t1_ns);
  EXPECT_GT(held - exact, 1.0e-3);
  EXPECT_LT(held - exact, 1.6e-3);
}

TEST(ImuMidpoint, WithExactMeasurementsOnlyTheDiscretisationIsLeftAndTheMidpointCutsIt) {
  // Exact IMU and pixels: what the estimate still misses is the preintegration's own error.
  SimulatedWorldConfig cfg;
  cfg.duration_s = 8.0;
  cfg.loop_period_s = 4.0;  // 3.7 m/s², 1.6 rad/s
  cfg.imu_noise = false;
  cfg.pixel_noise_std_px = 0.0;
  SimulatedWorld world = make_simulated_world(cfg);
  BackendConfig midpoint;
  midpoint.imu_midpoint = true;
  midpoint.use_double = true;
  BackendConfig held = midpoint;
  held.imu_midpoint = false;
  const double ate_midpoint = simulated_run_ate_m(world, midpoint);
  const double ate_held = simulated_run_ate_m(world, held);
  // Measured 2026-12-22 (double estimator): 0.32 mm midpoint, 2.02 mm held.
  EXPECT_LT(ate_midpoint, 0.001);
  EXPECT_LT(ate_midpoint, 0.33 * ate_held);
}

}  // namespace
}  // namespace vkvio::backend
