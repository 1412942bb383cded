// SPDX-License-Identifier: BSD-3-Clause
// A 1 s hole in the IMU stream on the simulated world: the estimator bridges it with the motion
// noise of BackendConfig::imu_gap_* instead of trusting the held sample as a measurement.
#include <gtest/gtest.h>

#include "vkvio/backend/simulated_world.hpp"

namespace vkvio::backend {
namespace {

TEST(ImuGap, OneSecondWithoutImuIsBridgedByVisionNotByTheHeldSample) {
  SimulatedWorldConfig cfg;
  cfg.duration_s = 8.0;
  cfg.loop_period_s = 6.0;  // 1.6 m/s² and 1 rad/s: a held sample is far off within a second
  SimulatedWorld world = make_simulated_world(cfg);
  const int64_t gap_from_ns = world.frames[80].t_ns;  // 4 s in, well after initialisation
  const int64_t gap_to_ns = gap_from_ns + 1'000'000'000;
  std::erase_if(world.imu, [&](const ImuSample& s) { return s.t_ns > gap_from_ns && s.t_ns < gap_to_ns; });

  // The gap model against Basalt's, both with Basalt's held-sample integration around the gap.
  // How much a gap costs depends on the state it starts from, and that swings with any change
  // before it: over world seeds 1-5 the bridged ATE spans 7-38 mm with either integration, and
  // with the midpoint integration (BackendConfig::imu_midpoint) this seed's held run is 21.5 mm
  // against 23.8 mm bridged (means over seeds 1-5: bridged 22.7 mm, held 33.9 mm; with the held
  // integration 19.4 mm and 42.6 mm). The integration is tested in imu_midpoint_test.cpp.
  BackendConfig bridged;
  bridged.imu_midpoint = false;
  BackendConfig held = bridged;  // Basalt's behaviour: the sensor's noise across the gap too
  held.imu_gap_accel_std_m_s2 = 1e-9;
  held.imu_gap_gyro_std_rad_s = 1e-9;
  const double ate_bridged = simulated_run_ate_m(world, bridged);
  const double ate_held = simulated_run_ate_m(world, held);
  // Measured 0.0195 m bridged, 0.0435 m held when written; 0.0158 and 0.0270 m on 2026-12-22 before
  // the midpoint integration came (float estimator, this world without a gap: 0.0030 m;
  // the rendered EuRoC fixture with the same gap: 0.0082 m bridged vs 0.147 m held over 80 frames).
  // 3 cm is 1.5x the bridged run for other machines' rounding; the held run must stay clearly worse.
  EXPECT_LT(ate_bridged, 0.03);
  EXPECT_GT(ate_held, 1.5 * ate_bridged);
}

}  // namespace
}  // namespace vkvio::backend
