// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/backend/simulated_world.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <random>

#include "vkvio/backend/vio_estimator.hpp"

namespace vkvio::backend {
namespace {

constexpr int64_t kStartNs = 1'000'000'000;

/// Time warp g(t) with g(0) = g'(0) = g''(0) = 0 that joins g(t) = t − T/2 with C² continuity at T.
struct Warp {
  double T;
  [[nodiscard]] double g(double t) const {
    if (t >= T) return T / 2 + (t - T);
    const double x = t / T;
    return T * (x * x * x - 0.5 * x * x * x * x);
  }
  [[nodiscard]] double dg(double t) const {
    if (t >= T) return 1;
    const double x = t / T;
    return 3 * x * x - 2 * x * x * x;
  }
  [[nodiscard]] double ddg(double t) const {
    if (t >= T) return 0;
    const double x = t / T;
    return (6 * x - 6 * x * x) / T;
  }
};

struct Trajectory {
  Warp warp;
  double radius;
  double omega;

  // Position along the warped parameter s: a circle with a gentle vertical wave.
  [[nodiscard]] Eigen::Vector3d P(double s) const {
    return {radius * std::cos(omega * s), radius * std::sin(omega * s), 1.0 + 0.2 * std::sin(2 * omega * s)};
  }
  [[nodiscard]] Eigen::Vector3d dP(double s) const {
    return {-radius * omega * std::sin(omega * s), radius * omega * std::cos(omega * s),
            0.4 * omega * std::cos(2 * omega * s)};
  }
  [[nodiscard]] Eigen::Vector3d ddP(double s) const {
    return {-radius * omega * omega * std::cos(omega * s), -radius * omega * omega * std::sin(omega * s),
            -0.8 * omega * omega * std::sin(2 * omega * s)};
  }
  [[nodiscard]] Eigen::Vector3d position(double t) const { return P(warp.g(t)); }
  [[nodiscard]] Eigen::Vector3d acceleration(double t) const {
    const double s = warp.g(t);
    return ddP(s) * warp.dg(t) * warp.dg(t) + dP(s) * warp.ddg(t);
  }
  /// IMU x looks along the direction of travel, with small roll and pitch oscillations.
  [[nodiscard]] SO3d rotation(double t) const {
    const double s = warp.g(t);
    const double yaw = omega * s + std::numbers::pi / 2;
    const double pitch = 0.08 * std::sin(0.7 * s);
    const double roll = 0.1 * std::sin(0.5 * s);
    return SO3d::exp(Eigen::Vector3d(0, 0, yaw)) * SO3d::exp(Eigen::Vector3d(0, pitch, 0)) *
           SO3d::exp(Eigen::Vector3d(roll, 0, 0));
  }
  /// Body angular rate from a central difference on SO(3) (error ~1e-10 rad/s).
  [[nodiscard]] Eigen::Vector3d angular_velocity_body(double t) const {
    const double h = 1e-5;
    return (rotation(t - h).inverse() * rotation(t + h)).log() / (2 * h);
  }
};

}  // namespace

SimulatedWorld make_simulated_world(const SimulatedWorldConfig& config) {
  SimulatedWorld world;
  std::mt19937 rng(config.seed);
  std::normal_distribution<double> normal(0, 1);
  std::uniform_real_distribution<double> uniform01(0, 1);

  // Rig: camera z along IMU x, camera x along −IMU y, camera y along −IMU z.
  Eigen::Matrix3d R_i_c;
  R_i_c << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  const SE3d T_i_c0(SO3d(R_i_c), Eigen::Vector3d(0.02, 0.055, -0.01));
  const SE3d T_c0_c1(SO3d(), Eigen::Vector3d(0.11, 0, 0));
  Eigen::VectorXd intrinsics(4);
  intrinsics << 458.0, 457.0, 367.0, 248.0;
  const int num_cams = config.side_camera ? 3 : 2;
  for (int i = 0; i < num_cams; ++i) {
    world.calib.cameras.emplace_back(camera::CameraType::Pinhole, intrinsics);
    world.calib.resolution.emplace_back(752, 480);
  }
  world.calib.T_imu_cam = {T_i_c0, T_i_c0 * T_c0_c1};
  if (config.side_camera) {
    // Looking along IMU +y (left of the direction of travel), 90° away from the stereo pair.
    Eigen::Matrix3d R_i_c2;
    R_i_c2 << 1, 0, 0, 0, 0, 1, 0, -1, 0;
    world.calib.T_imu_cam.emplace_back(SO3d(R_i_c2), Eigen::Vector3d(0.0, 0.08, 0.0));
  }
  world.calib.imu.imu_update_rate_hz = config.imu_rate_hz;

  const Trajectory traj{Warp{config.ramp_s}, config.loop_radius_m, 2 * std::numbers::pi / config.loop_period_s};
  const Eigen::Vector3d gravity(0, 0, -9.81);

  // IMU: specific force and body rate, plus constant biases and white noise.
  const int num_imu = static_cast<int>(std::floor(config.duration_s * config.imu_rate_hz)) + 1;
  const double imu_dt = 1.0 / config.imu_rate_hz;
  const Eigen::Vector3d accel_std_d = world.calib.imu.accel_noise_std * std::sqrt(config.imu_rate_hz);
  const Eigen::Vector3d gyro_std_d = world.calib.imu.gyro_noise_std * std::sqrt(config.imu_rate_hz);
  for (int k = 0; k < num_imu; ++k) {
    const double t = k * imu_dt;
    const SO3d R = traj.rotation(t);
    ImuSample s;
    s.t_ns = kStartNs + static_cast<int64_t>(std::llround(t * 1e9));
    s.accel_m_s2 = R.inverse() * (traj.acceleration(t) - gravity) + config.accel_bias_m_s2;
    s.gyro_rad_s = traj.angular_velocity_body(t) + config.gyro_bias_rad_s;
    if (config.imu_noise) {
      for (int a = 0; a < 3; ++a) {
        s.accel_m_s2(a) += accel_std_d(a) * normal(rng);
        s.gyro_rad_s(a) += gyro_std_d(a) * normal(rng);
      }
    }
    world.imu.push_back(s);
  }

  // Points in a 10 × 10 × 4 m room, outside a 2.5 m cylinder around the loop.
  std::uniform_real_distribution<double> ux(-5, 5);
  std::uniform_real_distribution<double> uz(-1, 3);
  while (static_cast<int>(world.points_world.size()) < config.num_points) {
    const Eigen::Vector3d p(ux(rng), ux(rng), uz(rng));
    if (p.head<2>().norm() > 2.5) world.points_world.push_back(p);
  }

  // Frames: a point keeps its track id while some camera sees it; a new id when it reappears.
  const int num_frames = static_cast<int>(std::floor(config.duration_s * config.frame_rate_hz)) + 1;
  std::vector<KeypointId> track_id(world.points_world.size());
  std::vector<bool> was_visible(world.points_world.size(), false);
  KeypointId next_id = 0;
  for (int f = 0; f < num_frames; ++f) {
    const double t = f / config.frame_rate_hz;
    const SE3d T_w_i(traj.rotation(t), traj.position(t));
    FrameObservations obs;
    obs.t_ns = kStartNs + static_cast<int64_t>(std::llround(t * 1e9));
    obs.frame_index = static_cast<std::size_t>(f);
    obs.cams.resize(static_cast<std::size_t>(num_cams));
    for (std::size_t p = 0; p < world.points_world.size(); ++p) {
      bool visible_any = false;
      Eigen::Vector2d px[3];
      bool visible[3] = {false, false, false};
      for (int c = 0; c < num_cams; ++c) {
        const Eigen::Vector3d p_c = (T_w_i * world.calib.T_imu_cam[c]).inverse() * world.points_world[p];
        if (p_c.z() < 0.2 || p_c.norm() > 9.0) continue;
        if (!world.calib.cameras[c].project(p_c, px[c])) continue;
        if (px[c].x() < 0 || px[c].y() < 0 || px[c].x() >= 752 || px[c].y() >= 480) continue;
        visible[c] = true;
        visible_any = true;
      }
      if (!visible_any) {
        was_visible[p] = false;
        continue;
      }
      if (!was_visible[p]) track_id[p] = next_id++;
      was_visible[p] = true;
      for (int c = 0; c < num_cams; ++c) {
        if (!visible[c]) continue;
        Keypoint kp;
        kp.id = track_id[p];
        Eigen::Vector2d noisy = px[c] + config.pixel_noise_std_px * Eigen::Vector2d(normal(rng), normal(rng));
        if (config.outlier_fraction > 0 && uniform01(rng) < config.outlier_fraction) {
          const double angle = 2 * std::numbers::pi * uniform01(rng);
          noisy += config.outlier_offset_px * Eigen::Vector2d(std::cos(angle), std::sin(angle));
        }
        kp.px = noisy.cast<float>();
        obs.cams[c].push_back(kp);
      }
    }
    for (auto& kps : obs.cams) {
      std::sort(kps.begin(), kps.end(), [](const Keypoint& a, const Keypoint& b) { return a.id < b.id; });
    }
    world.frames.push_back(std::move(obs));
    world.T_world_imu_true.push_back(T_w_i);
  }
  return world;
}

double simulated_run_ate_m(const SimulatedWorld& world, const BackendConfig& config) {
  std::unique_ptr<VioEstimator> estimator = make_vio_estimator(config, world.calib);
  std::vector<Eigen::Vector3d> est, gt;
  std::size_t next_imu = 0;
  for (std::size_t f = 0; f < world.frames.size(); ++f) {
    const int64_t t_ns = world.frames[f].t_ns;
    while (next_imu < world.imu.size() && world.imu[next_imu].t_ns <= t_ns) estimator->add_imu(world.imu[next_imu++]);
    if (next_imu < world.imu.size()) estimator->add_imu(world.imu[next_imu++]);
    const auto e = estimator->add_frame(world.frames[f]);
    if (!e) continue;
    est.push_back(e->T_world_imu.translation());
    gt.push_back(world.T_world_imu_true[f].translation());
  }
  const auto n = static_cast<Eigen::Index>(est.size());
  Eigen::Matrix3Xd E(3, n), G(3, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    E.col(i) = est[static_cast<std::size_t>(i)];
    G.col(i) = gt[static_cast<std::size_t>(i)];
  }
  const Eigen::Matrix4d T = Eigen::umeyama(E, G, false);
  const Eigen::Matrix3Xd aligned = (T.topLeftCorner<3, 3>() * E).colwise() + T.topRightCorner<3, 1>();
  return std::sqrt((aligned - G).colwise().squaredNorm().mean());
}

}  // namespace vkvio::backend
