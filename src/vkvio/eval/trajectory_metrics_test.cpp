// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/eval/trajectory_metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <random>

#include "test_data.hpp"
#include "vkvio/core/error.hpp"

namespace vkvio::eval {
namespace {

constexpr int64_t kFrameNs = 50'000'000;  // 20 Hz, as EuRoC

io::Trajectory from_positions(const std::vector<Eigen::Vector3d>& positions) {
  io::Trajectory t;
  for (std::size_t i = 0; i < positions.size(); ++i) {
    t.poses.push_back({static_cast<int64_t>(i) * kFrameNs, SE3d(SO3d(), positions[i])});
  }
  return t;
}

/// A smooth 3-D path with turning orientation, 20 Hz.
io::Trajectory synthetic_ground_truth(std::size_t n) {
  io::Trajectory t;
  for (std::size_t i = 0; i < n; ++i) {
    const double s = 0.05 * static_cast<double>(i);
    t.poses.push_back({static_cast<int64_t>(i) * kFrameNs,
                       SE3d(SO3d::exp(Eigen::Vector3d(0.1 * std::sin(s), 0.2 * std::cos(0.5 * s), 0.3 * s)),
                            Eigen::Vector3d(3 * std::cos(s), 2 * std::sin(s), 0.5 * std::sin(2 * s)))});
  }
  return t;
}

io::Trajectory transformed(const io::Trajectory& t, const SE3d& T_new_old, double scale = 1.0) {
  io::Trajectory out = t;
  for (auto& p : out.poses) {
    p.T_world_body = SE3d(T_new_old.so3() * p.T_world_body.so3(),
                          scale * (T_new_old.so3() * p.T_world_body.translation()) + T_new_old.translation());
  }
  return out;
}

TEST(TrajectoryMetrics, HandComputedErrorsWithoutAlignment) {
  const auto gt = from_positions({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}});
  const auto est = from_positions({{0, 0, 0.1}, {1, 0, 0.2}, {2, 0, 0.3}, {3, 0, 0.6}});
  // est has one extra sample time after GT's last: the last one (t = 150 ms) is GT's last → skipped.
  TrajectoryEvalOptions options;
  options.alignment = AlignmentMode::None;
  options.rte_delta_frames = 1;
  const TrajectoryEvaluation e = evaluate_trajectory(est, gt, options);
  ASSERT_EQ(e.ate.count, 3u);
  EXPECT_EQ(e.skipped_outside, 1u);
  EXPECT_NEAR(e.ate.rmse, std::sqrt((0.01 + 0.04 + 0.09) / 3.0), 1e-12);
  EXPECT_NEAR(e.ate.mean, 0.2, 1e-12);
  EXPECT_NEAR(e.ate.median, 0.2, 1e-12);
  EXPECT_NEAR(e.ate.max, 0.3, 1e-12);
  // RTE Δ = 1: relative translations differ by (0, 0, 0.1) twice.
  ASSERT_EQ(e.rte.count, 2u);
  EXPECT_NEAR(e.rte.rmse, 0.1, 1e-12);
}

TEST(TrajectoryMetrics, Se3AlignmentLeavesAKnownSaddleError) {
  // ±d out of plane in a pattern no rotation or translation can reduce: ATE is d exactly.
  const double d = 0.05;
  const auto gt = from_positions({{1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}, {1, 0, 0}});
  const auto est = from_positions({{1, 0, d}, {0, 1, -d}, {-1, 0, d}, {0, -1, -d}, {0, 0, 0}});
  const TrajectoryEvaluation e = evaluate_trajectory(est, gt);
  ASSERT_EQ(e.ate.count, 4u);
  EXPECT_NEAR(e.ate.rmse, d, 1e-12);
  EXPECT_NEAR(e.ate.max, d, 1e-12);
}

TEST(TrajectoryMetrics, KnownOffsetGivesKnownAteWithoutAlignmentAndZeroWithIt) {
  const auto gt = synthetic_ground_truth(100);
  const SE3d offset(SO3d(), Eigen::Vector3d(0.3, -0.4, 0.0));  // |offset| = 0.5 m
  const auto est = transformed(gt, offset);
  TrajectoryEvalOptions none;
  none.alignment = AlignmentMode::None;
  const TrajectoryEvaluation raw = evaluate_trajectory(est, gt, none);
  EXPECT_NEAR(raw.ate.rmse, 0.5, 1e-12);
  EXPECT_NEAR(raw.ate.median, 0.5, 1e-12);
  EXPECT_LT(raw.rte.rmse, 1e-12);  // a world offset changes no relative pose
  EXPECT_LT(evaluate_trajectory(est, gt).ate.rmse, 1e-9);
}

TEST(TrajectoryMetrics, RigidlyTransformedCopyHasZeroError) {
  const auto gt = synthetic_ground_truth(300);
  const SE3d T(SO3d::exp(Eigen::Vector3d(1.0, -0.5, 2.5)), Eigen::Vector3d(-12, 40, 3));
  const TrajectoryEvaluation e = evaluate_trajectory(transformed(gt, T), gt);
  EXPECT_EQ(e.ate.count, 299u);  // the last estimate is GT's last sample
  EXPECT_LT(e.ate.rmse, 1e-9);
  EXPECT_LT(e.ate.max, 1e-9);
  EXPECT_LT(e.rte.rmse, 1e-9);
  EXPECT_LT((e.alignment.T_gt_est.so3().matrix() - T.inverse().so3().matrix()).norm(), 1e-9);
}

TEST(TrajectoryMetrics, Sim3RecoversScaleAndZeroError) {
  const auto gt = synthetic_ground_truth(200);
  const SE3d T(SO3d::exp(Eigen::Vector3d(0.2, 0.1, -1.0)), Eigen::Vector3d(1, 2, 3));
  const auto est = transformed(gt, T, 0.4);
  TrajectoryEvalOptions sim3;
  sim3.alignment = AlignmentMode::Sim3;
  const TrajectoryEvaluation e = evaluate_trajectory(est, gt, sim3);
  EXPECT_NEAR(e.alignment.scale, 2.5, 1e-9);
  EXPECT_LT(e.ate.rmse, 1e-9);
  EXPECT_LT(e.rte.rmse, 1e-9);                            // RTE uses the recovered scale
  EXPECT_GT(evaluate_trajectory(est, gt).ate.rmse, 0.1);  // SE(3) cannot fix scale
}

TEST(TrajectoryMetrics, RteHandCaseOnAStretchedLine) {
  // GT moves 1 m per frame, the estimate 1.1 m: over Δ = 6 frames the relative error is 0.6 m.
  std::vector<Eigen::Vector3d> gt_p;
  std::vector<Eigen::Vector3d> est_p;
  for (int i = 0; i < 20; ++i) {
    gt_p.emplace_back(i, 0, 0);
    est_p.emplace_back(1.1 * i, 0, 0);
  }
  const TrajectoryEvaluation e = evaluate_trajectory(from_positions(est_p), from_positions(gt_p));
  EXPECT_EQ(e.rte.count, 19u - 6u);  // 19 associated frames (the last is GT's last)
  EXPECT_NEAR(e.rte.rmse, 0.6, 1e-9);
  EXPECT_NEAR(e.rte.median, 0.6, 1e-9);
}

TEST(TrajectoryMetrics, RteIsInTheFirstFramesBody) {
  // Both turn 90° at frame 0 → forward motion is along y in the world, x in the body frame; the
  // estimate drifts 0.1 m sideways per Δ in the world, which stays 0.1 m whatever the frame.
  io::Trajectory gt;
  io::Trajectory est;
  const SO3d yaw90 = SO3d::exp(Eigen::Vector3d(0, 0, M_PI / 2));
  for (int i = 0; i < 8; ++i) {
    gt.poses.push_back({i * kFrameNs, SE3d(yaw90, Eigen::Vector3d(0, i, 0))});
    est.poses.push_back({i * kFrameNs, SE3d(yaw90, Eigen::Vector3d(0.1 * i, i, 0))});
  }
  TrajectoryEvalOptions options;
  options.alignment = AlignmentMode::None;
  options.rte_delta_frames = 1;
  EXPECT_NEAR(evaluate_trajectory(est, gt, options).rte.rmse, 0.1, 1e-12);
}

TEST(TrajectoryMetrics, InterpolatesGroundTruthAtEstimateTimes) {
  // GT at 20 Hz, estimate at times halfway between: a rigid copy of the interpolated GT gives 0.
  io::Trajectory gt;
  io::Trajectory est;
  for (int i = 0; i < 50; ++i) {
    gt.poses.push_back({i * kFrameNs, SE3d(SO3d(), Eigen::Vector3d(i * 0.1, 0, 0))});
    est.poses.push_back({i * kFrameNs + kFrameNs / 2, SE3d(SO3d(), Eigen::Vector3d(i * 0.1 + 0.05, 0, 0))});
  }
  TrajectoryEvalOptions none;
  none.alignment = AlignmentMode::None;
  const TrajectoryEvaluation e = evaluate_trajectory(est, gt, none);
  EXPECT_EQ(e.ate.count, 49u);
  EXPECT_LT(e.ate.max, 1e-12);
}

TEST(TrajectoryMetrics, TooFewAssociatedPosesIsAnError) {
  const auto gt = synthetic_ground_truth(10);
  io::Trajectory est = gt;
  for (auto& p : est.poses) p.t_ns += 1'000'000'000'000LL;  // another clock
  try {
    (void)evaluate_trajectory(est, gt);
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("only 0 of 10 estimated poses"), std::string::npos) << e.what();
  }
}

TEST(TrajectoryMetrics, JsonHasTheDocumentedKeys) {
  const auto gt = synthetic_ground_truth(40);
  const nlohmann::json j = to_json(evaluate_trajectory(gt, gt));
  for (const char* key :
       {"ate_rmse_m", "ate_mean_m", "ate_median_m", "ate_max_m", "rte_rmse_m", "n", "scale", "align"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["n"], 39);
  EXPECT_EQ(j["align"], "se3");
}

TEST(TrajectoryMetricsRealData, RealGroundTruthAgainstANoisyRigidCopy) {
  const io::Trajectory gt = io::read_trajectory(test::repo_data_dir() / "trajectories" / "V101_body.csv");
  const SE3d T(SO3d::exp(Eigen::Vector3d(0.0, 0.0, 1.3)), Eigen::Vector3d(10, -5, 1));
  io::Trajectory est = transformed(gt, T);
  EXPECT_LT(evaluate_trajectory(est, gt).ate.rmse, 1e-9);
  // Add 1 cm isotropic noise per axis: the ATE is ≈ √3 cm (alignment absorbs a negligible part).
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.01);
  for (auto& p : est.poses) p.T_world_body.translation() += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
  EXPECT_NEAR(evaluate_trajectory(est, gt).ate.rmse, std::sqrt(3.0) * 0.01, 0.001);
}

}  // namespace
}  // namespace vkvio::eval
