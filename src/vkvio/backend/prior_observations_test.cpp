// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/backend/prior_observations.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>

#include "vkvio/backend/simulated_world.hpp"
#include "vkvio/backend/sqrt_vio_estimator.hpp"

namespace vkvio::backend {
namespace {

TEST(PriorObservations, KeepsTheNewestMarginalisationPerIdAndForgetsWhatLeftTheWindow) {
  PriorObservations log;
  EXPECT_EQ(log.newest_in_prior_ns(7), INT64_MIN);
  log.record({7, 9}, 100);
  log.record({9}, 250);
  EXPECT_EQ(log.newest_in_prior_ns(7), 100);
  EXPECT_EQ(log.newest_in_prior_ns(9), 250);
  EXPECT_EQ(log.newest_in_prior_ns(8), INT64_MIN);
  log.forget_before(101);  // the window's oldest frame is newer than 7's prior observations
  EXPECT_EQ(log.newest_in_prior_ns(7), INT64_MIN);
  EXPECT_EQ(log.newest_in_prior_ns(9), 250);
  EXPECT_EQ(log.size(), 1u);
}

struct Counts {
  int landmarks_with_prior_observations = 0;  ///< landmark-frames: a landmark holding a pixel the prior holds
  int retriangulated = 0;                     ///< landmark-frames: a landmark of an id marginalised before
};

/// Runs the estimator over the simulated loop (tracks keep their id while visible, so their landmarks
/// are marginalised with their host keyframe while the track goes on) and counts, after every frame,
/// the window's landmarks of ids the prior has seen, and those among them with an observation at or
/// before the id's marginalisation: the same pixel in the prior and as a residual.
Counts run(bool exclude) {
  SimulatedWorldConfig cfg;
  cfg.duration_s = 6.0;
  const SimulatedWorld world = make_simulated_world(cfg);
  BackendConfig config;
  config.exclude_prior_observations = exclude;
  // Three keyframes instead of seven: keyframes leave the window while their tracks go on, as on a
  // slow sequence (V201), where old keyframes stay for hundreds of frames; the loop's seven don't.
  config.max_kfs = 3;
  SqrtVioEstimator<double> estimator(config, world.calib);
  Counts counts;
  std::size_t next_imu = 0;
  for (const FrameObservations& frame : world.frames) {
    while (next_imu < world.imu.size() && world.imu[next_imu].t_ns <= frame.t_ns) {
      estimator.add_imu(world.imu[next_imu++]);
    }
    if (next_imu < world.imu.size()) estimator.add_imu(world.imu[next_imu++]);
    EXPECT_TRUE(estimator.add_frame(frame).has_value());
    for (const auto& [id, lm] : estimator.window().landmarks.landmarks()) {
      const int64_t in_prior_ns = estimator.prior_observations().newest_in_prior_ns(id);
      if (in_prior_ns == INT64_MIN) continue;
      ++counts.retriangulated;
      counts.landmarks_with_prior_observations += lm.obs.begin()->first.t_ns <= in_prior_ns;
    }
  }
  return counts;
}

TEST(PriorObservations, ATrackTriangulatedAgainHoldsNoPixelThePriorHolds) {
  const Counts basalt = run(false);
  const Counts ours = run(true);
  std::printf("landmark-frames of re-triangulated tracks: %d (Basalt's way, %d with pixels of the prior), %d (%d)\n",
              basalt.retriangulated, basalt.landmarks_with_prior_observations, ours.retriangulated,
              ours.landmarks_with_prior_observations);
  // The situation arises on this trajectory, and Basalt's triangulation counts those pixels twice.
  EXPECT_GT(basalt.landmarks_with_prior_observations, 100);
  EXPECT_GT(ours.retriangulated, 100);
  EXPECT_EQ(ours.landmarks_with_prior_observations, 0);
}

}  // namespace
}  // namespace vkvio::backend
