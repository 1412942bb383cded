// SPDX-License-Identifier: BSD-3-Clause
// The estimate's covariance and world-frame landmarks on the simulated loop: present, symmetric,
// positive definite and of plausible size; landmarks where the simulated points are; and asking
// for them changes no pose.
#include "vkvio/backend/state_covariance.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>

#include "vkvio/backend/simulated_world.hpp"
#include "vkvio/backend/vio_estimator.hpp"

namespace vkvio::backend {
namespace {

std::vector<PoseEstimate> run(const SimulatedWorld& world, const BackendConfig& config) {
  std::unique_ptr<VioEstimator> estimator = make_vio_estimator(config, world.calib);
  std::vector<PoseEstimate> out;
  std::size_t next_imu = 0;
  for (const FrameObservations& frame : world.frames) {
    while (next_imu < world.imu.size() && world.imu[next_imu].t_ns <= frame.t_ns)
      estimator->add_imu(world.imu[next_imu++]);
    if (next_imu < world.imu.size()) estimator->add_imu(world.imu[next_imu++]);
    if (std::optional<PoseEstimate> e = estimator->add_frame(frame)) out.push_back(std::move(*e));
  }
  return out;
}

SimulatedWorld world() {
  SimulatedWorldConfig cfg;
  cfg.duration_s = 5.0;
  return make_simulated_world(cfg);
}

TEST(StateCovariance, IsSymmetricPositiveAndOfPlausibleSize) {
  const SimulatedWorld w = world();
  for (const bool use_double : {false, true}) {
    BackendConfig config;
    config.use_double = use_double;
    config.compute_covariance = true;
    const std::vector<PoseEstimate> estimates = run(w, config);
    ASSERT_GT(estimates.size(), 50u);
    std::size_t with = 0;
    for (std::size_t k = 0; k < estimates.size(); ++k) {
      const PoseEstimate& e = estimates[k];
      if (!e.covariance) continue;
      ++with;
      const Eigen::Matrix<double, 15, 15>& C = *e.covariance;
      EXPECT_EQ(C, C.transpose());
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 15, 15>> eig(C);
      EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0);
      // Before the optimisation starts (5th frame) nothing but the IMU holds roll and pitch: the
      // float estimator's second frame, when its information is invertible at all, has 0.17 rad.
      if (k < 4) continue;
      for (int i = 0; i < 3; ++i) {
        EXPECT_GT(std::sqrt(C(i, i)), 1e-6) << "position std";
        EXPECT_LT(std::sqrt(C(i, i)), 0.05) << "position std";
        EXPECT_LT(std::sqrt(C(3 + i, 3 + i)), 0.1) << "rotation std (rad)";
        EXPECT_LT(std::sqrt(C(6 + i, 6 + i)), 0.2) << "velocity std";
      }
    }
    EXPECT_GE(with + 3, estimates.size()) << (use_double ? "double" : "float") << ": all but the first few have one";
    ASSERT_TRUE(estimates.back().covariance.has_value());
    // The yaw is not observable: the prior holds it, so its std stays; roll and pitch shrink.
    const Eigen::Matrix<double, 15, 15>& C = *estimates.back().covariance;
    EXPECT_LT(std::sqrt(C(5, 5)), 1e-3);
    EXPECT_LT(std::sqrt(C(3, 3)), 0.01);
  }
}

TEST(StateCovariance, LandmarksLieOnTheSimulatedPointsAndPosesDoNotChange) {
  const SimulatedWorld w = world();
  BackendConfig config;
  config.use_double = true;
  const std::vector<PoseEstimate> plain = run(w, config);
  config.compute_covariance = true;
  config.report_landmarks = true;
  const std::vector<PoseEstimate> full = run(w, config);
  ASSERT_EQ(plain.size(), full.size());
  for (std::size_t i = 0; i < plain.size(); ++i) {
    EXPECT_EQ(plain[i].T_world_imu.matrix(), full[i].T_world_imu.matrix()) << "estimate " << i;
    EXPECT_TRUE(plain[i].landmarks_world.empty());
    EXPECT_FALSE(plain[i].covariance.has_value());
  }
  // Compared in the newest IMU frame, where the unobservable yaw and position of the estimator's
  // world do not enter.
  const PoseEstimate& last = full.back();
  const auto frame =
      std::find_if(w.frames.begin(), w.frames.end(), [&](const FrameObservations& f) { return f.t_ns == last.t_ns; });
  ASSERT_NE(frame, w.frames.end());
  const SE3d T_imu_world_true = w.T_world_imu_true[static_cast<std::size_t>(frame - w.frames.begin())].inverse();
  const SE3d T_imu_world_est = last.T_world_imu.inverse();
  ASSERT_GT(last.landmarks_world.size(), 30u);
  EXPECT_LE(static_cast<int>(last.landmarks_world.size()), last.num_landmarks);
  EXPECT_GE(static_cast<double>(last.landmarks_world.size()), 0.9 * last.num_landmarks);
  std::vector<double> nearest;
  for (const Eigen::Vector3d& p : last.landmarks_world) {
    const Eigen::Vector3d p_imu = T_imu_world_est * p;
    double best = 1e9;
    for (const Eigen::Vector3d& q : w.points_world) best = std::min(best, (p_imu - T_imu_world_true * q).norm());
    nearest.push_back(best);
  }
  std::nth_element(nearest.begin(), nearest.begin() + static_cast<std::ptrdiff_t>(nearest.size() / 2), nearest.end());
  EXPECT_LT(nearest[nearest.size() / 2], 0.1)
      << "median distance to the nearest simulated point (m; they are ~0.6 m apart)";
}

}  // namespace
}  // namespace vkvio::backend
