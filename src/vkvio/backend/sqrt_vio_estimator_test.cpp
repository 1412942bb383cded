// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/backend/sqrt_vio_estimator.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "vkvio/backend/simulated_world.hpp"
#include "vkvio/core/error.hpp"

namespace vkvio::backend {
namespace {

struct RunResult {
  std::vector<PoseEstimate> estimates;
  std::vector<Eigen::Vector3d> true_positions;
  double ate_m = 0;
  double mean_landmarks = 0;
  double mean_observations = 0;
};

/// RMSE of positions after the SE(3) (no scale) Umeyama alignment.
double ate(const std::vector<PoseEstimate>& estimates, const std::vector<Eigen::Vector3d>& truth) {
  const auto n = static_cast<Eigen::Index>(estimates.size());
  Eigen::Matrix3Xd est(3, n);
  Eigen::Matrix3Xd gt(3, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    est.col(i) = estimates[i].T_world_imu.translation();
    gt.col(i) = truth[i];
  }
  const Eigen::Matrix4d T = Eigen::umeyama(est, gt, false);
  const Eigen::Matrix3Xd aligned = (T.topLeftCorner<3, 3>() * est).colwise() + T.topRightCorner<3, 1>();
  return std::sqrt((aligned - gt).colwise().squaredNorm().mean());
}

/// Feeds IMU up to (and one sample past) each frame, as the odometry pipeline does.
RunResult run(const SimulatedWorld& world, const BackendConfig& config) {
  std::unique_ptr<VioEstimator> estimator = make_vio_estimator(config, world.calib);
  RunResult out;
  std::size_t next_imu = 0;
  for (std::size_t f = 0; f < world.frames.size(); ++f) {
    const int64_t t_ns = world.frames[f].t_ns;
    while (next_imu < world.imu.size() && world.imu[next_imu].t_ns <= t_ns) estimator->add_imu(world.imu[next_imu++]);
    if (next_imu < world.imu.size()) estimator->add_imu(world.imu[next_imu++]);
    const std::optional<PoseEstimate> e = estimator->add_frame(world.frames[f]);
    if (!e) continue;
    EXPECT_EQ(e->t_ns, t_ns);
    out.estimates.push_back(*e);
    out.true_positions.push_back(world.T_world_imu_true[f].translation());
    out.mean_landmarks += e->num_landmarks;
    out.mean_observations += e->num_observations;
  }
  const auto n = static_cast<Eigen::Index>(out.estimates.size());
  out.mean_landmarks /= static_cast<double>(n);
  out.mean_observations /= static_cast<double>(n);
  out.ate_m = ate(out.estimates, out.true_positions);
  return out;
}

SimulatedWorld loop_world(double duration_s) {
  SimulatedWorldConfig cfg;
  cfg.duration_s = duration_s;
  return make_simulated_world(cfg);
}

TEST(SqrtVioEstimator, SimulatedLoopFloatAteBelowOneCentimetre) {
  const SimulatedWorld world = loop_world(24.0);
  BackendConfig config;
  const RunResult r = run(world, config);
  ASSERT_EQ(r.estimates.size(), world.frames.size());
  RecordProperty("ate_m", std::to_string(r.ate_m));
  std::printf("float: ATE %.4f m over %zu frames, %.0f landmarks, %.0f observations in the window\n", r.ate_m,
              r.estimates.size(), r.mean_landmarks, r.mean_observations);
  EXPECT_LT(r.ate_m, 0.01);
  // The biases are observable on this trajectory: the estimate moves towards the truth.
  EXPECT_LT((r.estimates.back().bias_gyro - SimulatedWorldConfig{}.gyro_bias_rad_s).norm(), 1e-3);
}

TEST(SqrtVioEstimator, SimulatedLoopDoubleAteBelowOneCentimetre) {
  const SimulatedWorld world = loop_world(8.0);
  BackendConfig config;
  config.use_double = true;
  const RunResult r = run(world, config);
  std::printf("double: ATE %.4f m over %zu frames\n", r.ate_m, r.estimates.size());
  EXPECT_LT(r.ate_m, 0.01);
}

TEST(SqrtVioEstimator, HuberKeepsTheEstimateThroughOutlierObservations) {
  // 2 % of the observations 15 px off (bad tracks the frontend let through; Basalt's VIO has no
  // outlier rejection, only the Huber norm).
  SimulatedWorldConfig cfg;
  cfg.duration_s = 8.0;
  cfg.outlier_fraction = 0.02;
  const SimulatedWorld world = make_simulated_world(cfg);
  const RunResult r = run(world, BackendConfig{});
  std::printf("float with outliers: ATE %.4f m over %zu frames\n", r.ate_m, r.estimates.size());
  EXPECT_LT(r.ate_m, 0.01);
}

TEST(SqrtVioEstimator, ThreeCameraRigWithNonOverlappingCamera) {
  // The side camera shares no view with the stereo pair: its landmarks are hosted in camera 2
  // (vio_triangulate_with_all_cams) and triangulated over time.
  SimulatedWorldConfig cfg;
  cfg.duration_s = 6.0;
  cfg.side_camera = true;
  const SimulatedWorld world = make_simulated_world(cfg);
  SqrtVioEstimator<float> estimator(BackendConfig{}, world.calib);
  std::size_t next_imu = 0;
  std::size_t hosted_in_side_camera = 0;
  std::vector<PoseEstimate> estimates;
  std::vector<Eigen::Vector3d> truth;
  for (std::size_t f = 0; f < world.frames.size(); ++f) {
    const FrameObservations& frame = world.frames[f];
    while (next_imu < world.imu.size() && world.imu[next_imu].t_ns <= frame.t_ns)
      estimator.add_imu(world.imu[next_imu++]);
    if (next_imu < world.imu.size()) estimator.add_imu(world.imu[next_imu++]);
    const std::optional<PoseEstimate> e = estimator.add_frame(frame);
    ASSERT_TRUE(e.has_value());
    estimates.push_back(*e);
    truth.push_back(world.T_world_imu_true[f].translation());
    std::size_t hosted_now = 0;
    for (const auto& [id, lm] : estimator.window().landmarks.landmarks()) hosted_now += lm.host.cam == 2;
    hosted_in_side_camera += hosted_now;
    // The per-camera counts of the estimate add up to its totals and agree with the window.
    ASSERT_EQ(e->observations_per_camera.size(), 3u);
    ASSERT_EQ(e->landmarks_hosted_per_camera.size(), 3u);
    EXPECT_EQ(e->observations_per_camera[0] + e->observations_per_camera[1] + e->observations_per_camera[2],
              e->num_observations);
    EXPECT_EQ(e->landmarks_hosted_per_camera[0] + e->landmarks_hosted_per_camera[1] + e->landmarks_hosted_per_camera[2],
              e->num_landmarks);
    EXPECT_EQ(static_cast<std::size_t>(e->landmarks_hosted_per_camera[2]), hosted_now);
    if (f + 1 == world.frames.size()) {
      EXPECT_GT(e->observations_per_camera[2], 0);
    }
  }
  EXPECT_GT(hosted_in_side_camera, 0u);
  const double ate_m = ate(estimates, truth);
  std::printf("3 cameras: ATE %.4f m over %zu frames\n", ate_m, estimates.size());
  EXPECT_LT(ate_m, 0.01);
}

TEST(SqrtVioEstimator, WhenCameraZeroSeesNothingTheOtherCamerasStillMakeKeyframes) {
  // Camera 0 blind (black frames, a covered lens) from 2 s on: Basalt's keyframe rule looks at
  // camera 0 only and would take no keyframe, so the other cameras' new points would never become
  // landmarks. The rule then counts all cameras.
  SimulatedWorldConfig cfg;
  cfg.duration_s = 8.0;
  cfg.side_camera = true;
  SimulatedWorld world = make_simulated_world(cfg);
  const std::size_t blind_from = 40;
  for (std::size_t f = blind_from; f < world.frames.size(); ++f) world.frames[f].cams[0].clear();
  const RunResult r = run(world, BackendConfig{});
  ASSERT_EQ(r.estimates.size(), world.frames.size());
  int keyframes_while_blind = 0;
  for (std::size_t f = blind_from; f < r.estimates.size(); ++f) keyframes_while_blind += r.estimates[f].is_keyframe;
  std::printf("camera 0 blind from frame %zu: %d keyframes after, ATE %.4f m\n", blind_from, keyframes_while_blind,
              r.ate_m);
  EXPECT_GE(keyframes_while_blind, 3);
  EXPECT_EQ(r.estimates.back().observations_per_camera[0], 0);
  EXPECT_GT(r.estimates.back().observations_per_camera[1], 0);
  EXPECT_LT(r.ate_m, 0.01);
}

TEST(SqrtVioEstimator, InitialAttitudeAveragesTheAccelerometerBeforeTheFirstFrame) {
  // At rest, level, with accelerometer noise of ±0.05 m/s² along x alternating per sample, and
  // the sample at the frame +0.05: from that one sample (Basalt) the tilt would be 5.1 mrad; the
  // average of the 21 samples of the last 0.1 s leaves 0.24 mrad.
  camera::Calibration calib = loop_world(1.0).calib;
  calib.imu.calib_accel_bias.setZero();
  calib.imu.calib_gyro_bias.setZero();
  SqrtVioEstimator<double> estimator(BackendConfig{}, calib);
  constexpr int64_t kStepNs = 5'000'000;
  constexpr int kFrameSample = 40;  // the frame at 0.2 s
  for (int k = 0; k <= kFrameSample + 2; ++k) {
    ImuSample s;
    s.t_ns = k * kStepNs;
    s.gyro_rad_s.setZero();
    s.accel_m_s2 = Eigen::Vector3d((k % 2 == 0 ? 0.05 : -0.05), 0.0, 9.81);
    estimator.add_imu(s);
  }
  FrameObservations frame;
  frame.t_ns = kFrameSample * kStepNs;
  frame.cams.resize(calib.num_cameras());
  const std::optional<PoseEstimate> e = estimator.add_frame(frame);
  ASSERT_TRUE(e.has_value());
  const Eigen::Vector3d up_in_world = e->T_world_imu.rotation_matrix() * Eigen::Vector3d::UnitZ();
  const double tilt_rad = std::acos(std::min(1.0, up_in_world.z()));
  EXPECT_LT(tilt_rad, 0.5e-3);
}

TEST(SqrtVioEstimator, RunsAreDeterministic) {
  const SimulatedWorld world = loop_world(3.0);
  BackendConfig config;
  const RunResult a = run(world, config);
  const RunResult b = run(world, config);
  ASSERT_EQ(a.estimates.size(), b.estimates.size());
  for (std::size_t i = 0; i < a.estimates.size(); ++i) {
    ASSERT_EQ(a.estimates[i].T_world_imu.translation(), b.estimates[i].T_world_imu.translation()) << "frame " << i;
    ASSERT_EQ(a.estimates[i].num_iterations, b.estimates[i].num_iterations) << "frame " << i;
  }
}

TEST(SqrtVioEstimator, WindowKeepsBasaltSizes) {
  const SimulatedWorld world = loop_world(6.0);
  BackendConfig config;
  SqrtVioEstimator<float> estimator(config, world.calib);
  std::size_t next_imu = 0;
  for (const FrameObservations& frame : world.frames) {
    while (next_imu < world.imu.size() && world.imu[next_imu].t_ns <= frame.t_ns)
      estimator.add_imu(world.imu[next_imu++]);
    if (next_imu < world.imu.size()) estimator.add_imu(world.imu[next_imu++]);
    estimator.add_frame(frame);
    EXPECT_LE(estimator.window().frame_states.size(), 5u);
    EXPECT_LE(estimator.window().frame_poses.size(), static_cast<std::size_t>(config.max_kfs));
  }
  // Steady state after marginalisation: 2 states (the anchor and the newest), ≤ 7 keyframe poses.
  EXPECT_EQ(estimator.window().frame_states.size(), 2u);
  EXPECT_GE(estimator.window().frame_poses.size(), 3u);
  EXPECT_GT(estimator.average_depth_m(), 1.0);
  EXPECT_LT(estimator.average_depth_m(), 9.0);
}

TEST(SqrtVioEstimator, PredictKeypointsLandNearTheTruth) {
  const SimulatedWorld world = loop_world(4.0);
  BackendConfig config;
  std::unique_ptr<VioEstimator> estimator = make_vio_estimator(config, world.calib);
  std::size_t next_imu = 0;
  const std::size_t last = world.frames.size() - 2;
  for (std::size_t f = 0; f <= last; ++f) {
    while (next_imu < world.imu.size() && world.imu[next_imu].t_ns <= world.frames[f].t_ns) {
      estimator->add_imu(world.imu[next_imu++]);
    }
    estimator->add_frame(world.frames[f]);
  }
  // Give it the IMU up to the next frame and predict where the tracked ids land.
  const int64_t t_next = world.frames[last + 1].t_ns;
  while (next_imu < world.imu.size() && world.imu[next_imu].t_ns <= t_next) estimator->add_imu(world.imu[next_imu++]);
  const KeypointsPerCamera predicted = estimator->predict_keypoints(world.frames[last], t_next);
  ASSERT_EQ(predicted.size(), 2u);
  int compared = 0;
  double sum_err = 0;
  for (int cam = 0; cam < 2; ++cam) {
    const auto& truth = world.frames[last + 1].cams[cam];
    for (const Keypoint& p : predicted[cam]) {
      const auto it = std::find_if(truth.begin(), truth.end(), [&](const Keypoint& k) { return k.id == p.id; });
      if (it == truth.end()) continue;
      sum_err += (it->px - p.px).norm();
      ++compared;
    }
  }
  ASSERT_GT(compared, 50);
  EXPECT_LT(sum_err / compared, 2.0);  // 0.5 px measurement noise plus the small prediction error
}

TEST(SqrtVioEstimator, RejectsBadInput) {
  const SimulatedWorld world = loop_world(1.0);
  std::unique_ptr<VioEstimator> estimator = make_vio_estimator(BackendConfig{}, world.calib);
  estimator->add_imu(world.imu[1]);
  EXPECT_THROW(estimator->add_imu(world.imu[0]), Error);  // out of order
  ImuSample nan_sample = world.imu[2];
  nan_sample.accel_m_s2.x() = std::nan("");
  EXPECT_THROW(estimator->add_imu(nan_sample), Error);
  FrameObservations one_cam = world.frames[0];
  one_cam.cams.resize(1);
  EXPECT_THROW(estimator->add_frame(one_cam), Error);
  // No IMU at or after the frame yet: not initialised, no estimate.
  FrameObservations late = world.frames[5];
  EXPECT_FALSE(estimator->add_frame(late).has_value());
}

}  // namespace
}  // namespace vkvio::backend
