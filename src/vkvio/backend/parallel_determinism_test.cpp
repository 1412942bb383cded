// SPDX-License-Identifier: BSD-3-Clause
// The estimator's parallel passes (landmark linearisation beside the IMU/prior terms, reduction,
// back-substitution fused with the cost, the marginalisation QR's reflections) keep
// a fixed summation order, so the trajectory must be the same bits for every thread count: what
// makes `vkvio run --sync` reproducible on any machine.
#include <gtest/gtest.h>
#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include "vkvio/backend/simulated_world.hpp"
#include "vkvio/backend/vio_estimator.hpp"

namespace vkvio::backend {
namespace {

std::vector<PoseEstimate> run_with_threads(const SimulatedWorld& world, const BackendConfig& config, int threads) {
  const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
  tbb::task_arena arena(threads);
  std::vector<PoseEstimate> out;
  arena.execute([&] {
    std::unique_ptr<VioEstimator> estimator = make_vio_estimator(config, world.calib);
    std::size_t next_imu = 0;
    for (const FrameObservations& f : world.frames) {
      while (next_imu < world.imu.size() && world.imu[next_imu].t_ns <= f.t_ns)
        estimator->add_imu(world.imu[next_imu++]);
      if (next_imu < world.imu.size()) estimator->add_imu(world.imu[next_imu++]);
      if (auto e = estimator->add_frame(f)) out.push_back(*e);
    }
  });
  return out;
}

void expect_same_trajectory(const std::vector<PoseEstimate>& a, const std::vector<PoseEstimate>& b, int threads) {
  ASSERT_EQ(a.size(), b.size()) << threads << " threads";
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].T_world_imu.matrix(), b[i].T_world_imu.matrix()) << threads << " threads, frame " << i;
    ASSERT_EQ(a[i].v_world_imu, b[i].v_world_imu) << threads << " threads, frame " << i;
    ASSERT_EQ(a[i].num_iterations, b[i].num_iterations) << threads << " threads, frame " << i;
  }
}

TEST(ParallelDeterminism, FloatTrajectoryIsTheSameBitsForOneTwoAndSixThreads) {
  SimulatedWorldConfig cfg;
  cfg.duration_s = 8.0;
  cfg.outlier_fraction = 0.02;  // robust weights in play too
  const SimulatedWorld world = make_simulated_world(cfg);
  const BackendConfig config;
  const std::vector<PoseEstimate> serial = run_with_threads(world, config, 1);
  ASSERT_GT(serial.size(), 100u);
  for (const int threads : {2, 6}) expect_same_trajectory(serial, run_with_threads(world, config, threads), threads);
}

// From 4 threads on, an LM step's update pass also makes the next iteration's landmark blocks
// (window_optimizer.cpp): 3 threads take the usual path, 4 (and 6 above) that one.
TEST(ParallelDeterminism, DoubleTrajectoryIsTheSameBitsForOneThreeAndFourThreads) {
  SimulatedWorldConfig cfg;
  cfg.duration_s = 5.0;
  const SimulatedWorld world = make_simulated_world(cfg);
  BackendConfig config;
  config.use_double = true;
  const std::vector<PoseEstimate> serial = run_with_threads(world, config, 1);
  for (const int threads : {3, 4}) expect_same_trajectory(serial, run_with_threads(world, config, threads), threads);
}

}  // namespace
}  // namespace vkvio::backend
