// SPDX-License-Identifier: BSD-3-Clause
// The simulator's trajectories and IMU: splines pass through the ground truth, are C2, procedural
// motions start still, and the synthesised IMU integrates back to the trajectory.
#include <gtest/gtest.h>

#include <cmath>

#include "vkvio/io/calibration_io.hpp"
#include "vkvio/io/trajectory_io.hpp"
#include "vkvio/sim/imu_synthesis.hpp"
#include "vkvio/sim/trajectory.hpp"

namespace vkvio::sim {
namespace {

const std::filesystem::path kData = std::filesystem::path(VKVIO_SOURCE_DIR) / "data";

Scene room() { return load_scene(kData / "scenes" / "room.json"); }

camera::Calibration euroc() { return io::load_calibration(kData / "calib" / "basalt_euroc_ds_calib.json"); }

double angle_deg(const SO3d& a, const SO3d& b) { return (a.inverse() * b).log().norm() * 180.0 / M_PI; }

TEST(SimTrajectory, TheGroundTruthSplinePassesWithinMillimetresOfTheSamples) {
  const auto path = kData / "trajectories" / "V101_body.csv";
  const PoseSpline spline = spline_from_ground_truth(path);
  const io::Trajectory gt = io::read_trajectory(path);
  double max_m = 0, max_deg = 0;
  for (const io::StampedPose& p : gt.poses) {
    if (p.t_ns < spline.begin_ns() || p.t_ns > spline.end_ns()) continue;
    const SE3d T = spline.evaluate(p.t_ns).T_world_body;
    max_m = std::max(max_m, (T.translation() - p.T_world_body.translation()).norm());
    max_deg = std::max(max_deg, angle_deg(T.so3(), p.T_world_body.so3()));
  }
  // The samples are the control points (a smoothing spline): V1_01 at 20 Hz deviates ~mm.
  EXPECT_LT(max_m, 0.01);
  EXPECT_LT(max_deg, 0.5);
}

TEST(SimTrajectory, SplinesAreC2AcrossKnots) {
  ProceduralOptions options;
  options.duration_s = 8;
  const PoseSpline spline = procedural_trajectory(options, room(), head_mount(euroc()));
  // Either side of a knot (10 ms spacing): velocity, acceleration and angular velocity agree.
  for (int64_t knot = spline.first_knot_ns() + 300'000'000; knot < spline.end_ns(); knot += 730'000'000) {
    const int64_t aligned = knot - (knot - spline.first_knot_ns()) % 10'000'000;
    const SplineState a = spline.evaluate(aligned - 1), b = spline.evaluate(aligned);
    EXPECT_LT((a.v_world - b.v_world).norm(), 1e-6);
    EXPECT_LT((a.a_world - b.a_world).norm(), 1e-4);
    EXPECT_LT((a.omega_body - b.omega_body).norm(), 1e-6);
  }
}

TEST(SimTrajectory, ProceduralMotionsStartStillThenMoveInsideTheRoom) {
  const Scene scene = room();
  for (const auto motion : {ProceduralMotion::FigureEight, ProceduralMotion::Walk, ProceduralMotion::Drive}) {
    SCOPED_TRACE(std::string(procedural_motion_name(motion)));
    ProceduralOptions options;
    options.motion = motion;
    options.duration_s = 12;
    options.still_s = 2;
    const PoseSpline spline = procedural_trajectory(options, scene, head_mount(euroc()));
    const SplineState still = spline.evaluate(options.t0_ns + 1'000'000'000);
    EXPECT_LT(still.v_world.norm(), 1e-9);
    EXPECT_LT(still.omega_body.norm(), 1e-9);
    double max_speed = 0;
    for (int64_t t = options.t0_ns; t <= options.t0_ns + 12'000'000'000; t += 100'000'000) {
      const SplineState s = spline.evaluate(t);
      max_speed = std::max(max_speed, s.v_world.norm());
      if (motion != ProceduralMotion::Drive) {
        EXPECT_GT(scene.room_margin_m(s.T_world_body.translation()), 0.3);
      }
    }
    EXPECT_GT(max_speed, 0.3);
  }
}

TEST(SimTrajectory, ProceduralCameraZeroLooksForwardAndUpright) {
  const camera::Calibration calib = euroc();
  const SE3d T_head_imu = head_mount(calib);
  const Eigen::Matrix3d R_head_cam = (T_head_imu * calib.T_imu_cam[0]).rotation_matrix();
  EXPECT_GT(R_head_cam.col(2).dot(Eigen::Vector3d::UnitX()), 0.999);    // optical axis forward
  EXPECT_GT((-R_head_cam.col(1)).dot(Eigen::Vector3d::UnitZ()), 0.99);  // image up is up
}

/// Integrates calibrated IMU samples (trapezoidal, 1 kHz) from the spline's state at the first.
void expect_imu_integrates_back(const PoseSpline& spline, const camera::ImuCalibration& calib, int64_t t0, int64_t t1) {
  ImuSynthesisOptions options;
  options.rate_hz = 1000;
  options.noise = false;
  const SynthesisedImu imu = synthesise_imu(spline, calib, t0, t1, options);
  const SplineState start = spline.evaluate(imu.samples.front().t_ns);
  SO3d R = start.T_world_body.so3();
  Eigen::Vector3d p = start.T_world_body.translation(), v = start.v_world;
  for (std::size_t k = 0; k + 1 < imu.samples.size(); ++k) {
    const ImuSample &s0 = imu.samples[k], &s1 = imu.samples[k + 1];
    const double dt = static_cast<double>(s1.t_ns - s0.t_ns) * 1e-9;
    // calibrate() removes the calibration's bias and scale: what is left is the true motion.
    const Eigen::Vector3d w0 = calib.calibrate_gyro(s0.gyro_rad_s);
    const Eigen::Vector3d w1 = calib.calibrate_gyro(s1.gyro_rad_s);
    const Eigen::Vector3d a0 = R * calib.calibrate_accel(s0.accel_m_s2) + kGravityWorld;
    const SO3d R1 = R * SO3d::exp(0.5 * (w0 + w1) * dt);
    const Eigen::Vector3d a1 = R1 * calib.calibrate_accel(s1.accel_m_s2) + kGravityWorld;
    p += v * dt + (2.0 * a0 + a1) / 6.0 * dt * dt;
    v += 0.5 * (a0 + a1) * dt;
    R = R1;
  }
  const SplineState end = spline.evaluate(imu.samples.back().t_ns);
  EXPECT_LT((p - end.T_world_body.translation()).norm(), 0.005);
  EXPECT_LT((v - end.v_world).norm(), 0.002);
  EXPECT_LT(angle_deg(R, end.T_world_body.so3()), 0.01);
}

TEST(SimImu, NoiseFreeImuIntegratesBackToTheProceduralTrajectory) {
  ProceduralOptions options;
  options.duration_s = 14;
  const PoseSpline spline = procedural_trajectory(options, room(), head_mount(euroc()));
  // With the EuRoC calibration's biases, and with a scale/misalignment matrix besides.
  camera::ImuCalibration calib = euroc().imu;
  expect_imu_integrates_back(spline, calib, options.t0_ns + 1'000'000'000, options.t0_ns + 13'000'000'000);
  calib.calib_accel_bias.tail<6>() << 0.01, -0.004, 0.002, 0.008, 0.001, -0.006;
  calib.calib_gyro_bias.tail<9>() << 0.003, 0.001, -0.002, 0.0, -0.004, 0.002, 0.001, 0.0, 0.005;
  expect_imu_integrates_back(spline, calib, options.t0_ns + 1'000'000'000, options.t0_ns + 13'000'000'000);
}

TEST(SimImu, NoiseFreeImuIntegratesBackToTheRealV101Trajectory) {
  const PoseSpline spline = spline_from_ground_truth(kData / "trajectories" / "V101_body.csv");
  expect_imu_integrates_back(spline, euroc().imu, spline.begin_ns() + 20'000'000'000,
                             spline.begin_ns() + 30'000'000'000);
}

TEST(SimImu, NoiseAndBiasWalksFollowTheCalibrationsDensities) {
  // Still rig: the gyro is bias + white noise only; its per-sample σ must be density·√rate.
  ProceduralOptions options;
  options.duration_s = 60;
  options.still_s = 58;
  const PoseSpline spline = procedural_trajectory(options, room(), SE3d());
  camera::ImuCalibration calib;
  calib.gyro_noise_std.setConstant(0.001);
  calib.gyro_bias_std.setConstant(1e-7);  // negligible walk: σ is the white noise
  ImuSynthesisOptions o;
  o.rate_hz = 200;
  o.seed = 7;
  const SynthesisedImu imu = synthesise_imu(spline, calib, options.t0_ns, options.t0_ns + 50'000'000'000, o);
  double sum_sq = 0;
  for (const ImuSample& s : imu.samples) sum_sq += s.gyro_rad_s.squaredNorm();
  const double sigma = std::sqrt(sum_sq / (3.0 * static_cast<double>(imu.samples.size())));
  EXPECT_NEAR(sigma, 0.001 * std::sqrt(200.0), 0.03 * 0.001 * std::sqrt(200.0));
  // Another seed, other noise; the same seed, the same noise.
  o.seed = 8;
  EXPECT_NE(synthesise_imu(spline, calib, options.t0_ns, options.t0_ns + 1'000'000'000, o).samples[3].gyro_rad_s,
            imu.samples[3].gyro_rad_s);
  o.seed = 7;
  EXPECT_EQ(synthesise_imu(spline, calib, options.t0_ns, options.t0_ns + 1'000'000'000, o).samples[3].gyro_rad_s,
            imu.samples[3].gyro_rad_s);
}

}  // namespace
}  // namespace vkvio::sim
