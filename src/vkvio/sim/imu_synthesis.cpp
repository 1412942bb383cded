// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/sim/imu_synthesis.hpp"

#include <Eigen/LU>
#include <cmath>

#include "vkvio/core/error.hpp"
#include "vkvio/sim/random.hpp"

namespace vkvio::sim {
namespace {

/// (I + M) of calibrated = (I + M)·raw − b, recovered column by column through calibrate().
template <typename Calibrate>
Eigen::Matrix3d scale_matrix(Calibrate calibrate, const Eigen::Vector3d& bias) {
  Eigen::Matrix3d m;
  for (int i = 0; i < 3; ++i) m.col(i) = calibrate(Eigen::Vector3d::Unit(i)) + bias;
  return m;
}

Eigen::Vector3d normal3(RandomStream& rng) { return {rng.normal(), rng.normal(), rng.normal()}; }

}  // namespace

SynthesisedImu synthesise_imu(const PoseSpline& spline, const camera::ImuCalibration& calibration, int64_t t_begin_ns,
                              int64_t t_end_ns, const ImuSynthesisOptions& options) {
  if (!(options.rate_hz > 0.0 && options.rate_hz <= 100000.0)) {
    throw make_error("IMU rate {} Hz is outside (0, 100000]", options.rate_hz);
  }
  const Eigen::Vector3d b_g0 = calibration.calib_gyro_bias.head<3>();
  const Eigen::Vector3d b_a0 = calibration.calib_accel_bias.head<3>();
  const Eigen::Matrix3d gyro_scale_inv =
      scale_matrix([&](const Eigen::Vector3d& v) { return calibration.calibrate_gyro(v); }, b_g0).inverse();
  const Eigen::Matrix3d accel_scale_inv =
      scale_matrix([&](const Eigen::Vector3d& v) { return calibration.calibrate_accel(v); }, b_a0).inverse();
  const double dt = 1.0 / options.rate_hz;
  const Eigen::Vector3d gyro_sigma = calibration.gyro_noise_std / std::sqrt(dt);
  const Eigen::Vector3d accel_sigma = calibration.accel_noise_std / std::sqrt(dt);
  const Eigen::Vector3d gyro_walk = calibration.gyro_bias_std * std::sqrt(dt);
  const Eigen::Vector3d accel_walk = calibration.accel_bias_std * std::sqrt(dt);

  SynthesisedImu out;
  RandomStream rng(options.seed, 0x1A1);
  Eigen::Vector3d b_g = b_g0, b_a = b_a0;
  const int64_t begin = std::max(t_begin_ns, spline.begin_ns());
  const int64_t end = std::min(t_end_ns, spline.end_ns());
  for (int64_t k = 0;; ++k) {
    const int64_t t = begin + static_cast<int64_t>(std::llround(static_cast<double>(k) * dt * 1e9));
    if (t > end) break;
    const SplineState s = spline.evaluate(t);
    Eigen::Vector3d gyro = s.omega_body + b_g;
    Eigen::Vector3d accel = s.T_world_body.so3().inverse() * (s.a_world - kGravityWorld) + b_a;
    if (options.noise) {
      gyro += gyro_sigma.cwiseProduct(normal3(rng));
      accel += accel_sigma.cwiseProduct(normal3(rng));
    }
    ImuSample sample;
    sample.t_ns = t;
    sample.gyro_rad_s = gyro_scale_inv * gyro;
    sample.accel_m_s2 = accel_scale_inv * accel;
    out.samples.push_back(sample);
    out.gyro_bias.push_back(b_g);
    out.accel_bias.push_back(b_a);
    if (options.noise) {
      b_g += gyro_walk.cwiseProduct(normal3(rng));
      b_a += accel_walk.cwiseProduct(normal3(rng));
    }
  }
  if (out.samples.empty()) throw make_error("no IMU sample fits the span [{}, {}] ns", t_begin_ns, t_end_ns);
  return out;
}

}  // namespace vkvio::sim
