// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/backend/imu_preintegration.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>

#include "vkvio/core/error.hpp"
#include "vkvio/core/time.hpp"

namespace vkvio::backend {

namespace {

using Mat3 = Eigen::Matrix3d;
using Vec3 = Eigen::Vector3d;

// Blocks of the 9-D delta state in the order of Basalt's covariance: [p | R | v].
constexpr int kP = 0;
constexpr int kR = 3;
constexpr int kV = 6;

// And of the 15-D tangent of a frame state: [p | R | v | b_g | b_a].
constexpr int kStateP = 0;
constexpr int kStateR = 3;
constexpr int kStateV = 6;
constexpr int kStateBg = 9;
constexpr int kStateBa = 12;

}  // namespace

ImuPreintegration integrate_between(const std::vector<ImuSample>& samples, int64_t t0_ns, int64_t t1_ns,
                                    const Vec3& bias_gyro_lin, const Vec3& bias_accel_lin, const ImuNoise& noise) {
  if (t1_ns < t0_ns) {
    throw make_error("IMU preintegration: end time {} ns precedes start time {} ns", t1_ns, t0_ns);
  }
  ImuPreintegration preint(t0_ns, bias_gyro_lin, bias_accel_lin);
  auto it =
      std::upper_bound(samples.begin(), samples.end(), t0_ns, [](int64_t t, const ImuSample& s) { return t < s.t_ns; });
  for (; it != samples.end() && it->t_ns <= t1_ns; ++it) {
    preint.integrate(it->t_ns, it->gyro_rad_s, it->accel_m_s2, noise.accel_var_d, noise.gyro_var_d);
  }
  if (preint.start_t_ns() + preint.delta_t_ns() < t1_ns) {
    if (it == samples.end()) {
      const int64_t last_t_ns = samples.empty() ? t0_ns : samples.back().t_ns;
      throw make_error("IMU preintegration: the IMU ends at {} ns, before the frame at {} ns", last_t_ns, t1_ns);
    }
    // The sample after t1 stands in for the part of the interval the samples do not cover.
    preint.integrate(t1_ns, it->gyro_rad_s, it->accel_m_s2, noise.accel_var_d, noise.gyro_var_d);
  }
  return preint;
}

ImuNoise ImuNoise::from_calibration(const camera::ImuCalibration& calib) {
  const double sqrt_rate = std::sqrt(calib.imu_update_rate_hz);
  ImuNoise noise;
  noise.accel_var_d = (calib.accel_noise_std * sqrt_rate).array().square();
  noise.gyro_var_d = (calib.gyro_noise_std * sqrt_rate).array().square();
  return noise;
}

ImuPreintegration::ImuPreintegration(int64_t start_t_ns, const Vec3& bias_gyro_lin, const Vec3& bias_accel_lin)
    : start_t_ns_(start_t_ns), bias_gyro_lin_(bias_gyro_lin), bias_accel_lin_(bias_accel_lin) {}

void ImuPreintegration::integrate(int64_t t_ns, const Vec3& gyro_rad_s, const Vec3& accel_m_s2, const Vec3& accel_var_d,
                                  const Vec3& gyro_var_d) {
  const int64_t dt_ns = t_ns - (start_t_ns_ + delta_t_ns_);
  VKVIO_ENSURE(dt_ns >= 0, "IMU sample at t_ns {} precedes the preintegration end {}", t_ns, start_t_ns_ + delta_t_ns_);
  VKVIO_ENSURE(gyro_rad_s.allFinite() && accel_m_s2.allFinite(), "non-finite IMU sample at t_ns {}", t_ns);
  if (dt_ns == 0) return;  // a zero-length step changes nothing (F = I, A = G = 0)

  const double dt = ns_to_s(dt_ns);
  const Vec3 omega = gyro_rad_s - bias_gyro_lin_;
  const Vec3 accel = accel_m_s2 - bias_accel_lin_;

  // Each step uses the sample at the end of the interval for the whole interval, and rotates
  // the acceleration with the rotation at the interval's midpoint.
  const Vec3 half_rotvec = 0.5 * dt * omega;
  const Vec3 full_rotvec = dt * omega;
  const SO3d R_half = delta_R_ * SO3d::exp(half_rotvec);
  const Mat3 R_half_m = R_half.matrix();
  const Vec3 accel_world = R_half * accel;
  const SO3d delta_R_next = delta_R_ * SO3d::exp(full_rotvec);

  // Linearised error propagation; the rotation error is a left (world-of-the-start) perturbation
  // ΔR_true = Exp(δφ) ΔR, which is what makes F_RR = I.
  const Mat3 accel_dt_hat = SO3d::hat(accel_world * dt);
  Mat9 F = Mat9::Identity();
  F.block<3, 3>(kP, kV) = dt * Mat3::Identity();
  F.block<3, 3>(kV, kR) = -accel_dt_hat;
  F.block<3, 3>(kP, kR) = 0.5 * dt * F.block<3, 3>(kV, kR);

  Mat93 A = Mat93::Zero();
  A.block<3, 3>(kP, 0) = 0.5 * dt * dt * R_half_m;
  A.block<3, 3>(kV, 0) = dt * R_half_m;

  Mat93 G = Mat93::Zero();
  G.block<3, 3>(kR, 0) = delta_R_next.matrix() * SO3d::right_jacobian(full_rotvec) * dt;
  G.block<3, 3>(kV, 0) = -accel_dt_hat * R_half_m * SO3d::right_jacobian(half_rotvec) * (0.5 * dt);
  G.block<3, 3>(kP, 0) = 0.5 * dt * G.block<3, 3>(kV, 0);

  cov_ = F * cov_ * F.transpose() + A * accel_var_d.asDiagonal() * A.transpose() +
         G * gyro_var_d.asDiagonal() * G.transpose();
  // A bias offset acts on the measurement with the opposite sign of the noise.
  d_delta_d_ba_ = F * d_delta_d_ba_ - A;
  d_delta_d_bg_ = F * d_delta_d_bg_ - G;

  // The position update uses the velocity before this step.
  delta_p_ += delta_v_ * dt + 0.5 * dt * dt * accel_world;
  delta_v_ += accel_world * dt;
  delta_R_ = delta_R_next;
  delta_t_ns_ += dt_ns;
}

ImuState<double> ImuPreintegration::predict(const ImuState<double>& state0, const Vec3& gravity_world) const {
  const double dt = ns_to_s(delta_t_ns_);
  const SO3d& R0 = state0.T_world_imu.so3();
  const Vec3& p0 = state0.T_world_imu.translation();
  const Vec3& v0 = state0.v_world_imu;

  ImuState<double> state1 = state0;
  state1.t_ns = state0.t_ns + delta_t_ns_;
  state1.T_world_imu = SE3d(R0 * delta_R_, p0 + v0 * dt + 0.5 * dt * dt * gravity_world + R0 * delta_p_);
  state1.v_world_imu = v0 + gravity_world * dt + R0 * delta_v_;
  return state1;
}

ImuPreintegration::Vec9 ImuPreintegration::residual(const ImuState<double>& state0, const ImuState<double>& state1,
                                                    const Vec3& gravity_world, Mat9x15* d_r_d_state0,
                                                    Mat9x15* d_r_d_state1) const {
  const double dt = ns_to_s(delta_t_ns_);
  const Mat3 R0_inv = state0.T_world_imu.so3().inverse().matrix();
  const SO3d R1_inv = state1.T_world_imu.so3().inverse();
  const Vec3& p0 = state0.T_world_imu.translation();
  const Vec3& p1 = state1.T_world_imu.translation();
  const Vec3& v0 = state0.v_world_imu;
  const Vec3& v1 = state1.v_world_imu;

  // First-order bias correction of the deltas around the linearisation biases.
  const Vec3 d_bg = state0.bias_gyro - bias_gyro_lin_;
  const Vec3 d_ba = state0.bias_accel - bias_accel_lin_;
  const Vec9 correction = d_delta_d_bg_ * d_bg + d_delta_d_ba_ * d_ba;
  const SO3d delta_R_corrected = SO3d::exp(correction.segment<3>(kR)) * delta_R_;

  const Vec3 tmp_p = R0_inv * (p1 - p0 - v0 * dt - 0.5 * dt * dt * gravity_world);
  const Vec3 tmp_v = R0_inv * (v1 - v0 - gravity_world * dt);

  Vec9 r;
  r.segment<3>(kP) = tmp_p - (delta_p_ + correction.segment<3>(kP));
  r.segment<3>(kR) = (delta_R_corrected * R1_inv * state0.T_world_imu.so3()).log();
  r.segment<3>(kV) = tmp_v - (delta_v_ + correction.segment<3>(kV));

  if (d_r_d_state0 != nullptr || d_r_d_state1 != nullptr) {
    const Mat3 J_r_inv = SO3d::right_jacobian_inverse(r.segment<3>(kR));
    if (d_r_d_state0 != nullptr) {
      Mat9x15& J = *d_r_d_state0;
      J.setZero();
      J.block<3, 3>(kP, kStateP) = -R0_inv;
      J.block<3, 3>(kP, kStateR) = SO3d::hat(tmp_p) * R0_inv;
      J.block<3, 3>(kP, kStateV) = -R0_inv * dt;
      J.block<3, 3>(kR, kStateR) = J_r_inv * R0_inv;
      J.block<3, 3>(kV, kStateR) = SO3d::hat(tmp_v) * R0_inv;
      J.block<3, 3>(kV, kStateV) = -R0_inv;
      J.block<9, 3>(0, kStateBg) = -d_delta_d_bg_;
      J.block<9, 3>(0, kStateBa) = -d_delta_d_ba_;
      // The bias enters the rotation residual from the left of ΔR.
      J.block<3, 3>(kR, kStateBg) = SO3d::left_jacobian_inverse(r.segment<3>(kR)) * d_delta_d_bg_.block<3, 3>(kR, 0);
    }
    if (d_r_d_state1 != nullptr) {
      Mat9x15& J = *d_r_d_state1;
      J.setZero();
      J.block<3, 3>(kP, kStateP) = R0_inv;
      J.block<3, 3>(kR, kStateR) = -J_r_inv * R0_inv;
      J.block<3, 3>(kV, kStateV) = R0_inv;
    }
  }
  return r;
}

ImuPreintegration::Mat9 ImuPreintegration::sqrt_information() const {
  // Σ = Pᵀ L D Lᵀ P  ⇒  Σ⁻¹ = (D^{-½} L⁻¹ P)ᵀ (D^{-½} L⁻¹ P).
  const Eigen::LDLT<Mat9> ldlt(cov_);
  Mat9 sqrt_info = Mat9::Identity();
  sqrt_info = ldlt.transpositionsP() * sqrt_info;
  ldlt.matrixL().solveInPlace(sqrt_info);
  const Vec9 d = ldlt.vectorD();
  for (int i = 0; i < 9; ++i) {
    // A direction without variance (e.g. before any sample) carries no information here rather
    // than infinite information: Basalt zeroes D entries below the smallest normal float.
    const double scale = d(i) < static_cast<double>(std::numeric_limits<float>::min()) ? 0.0 : 1.0 / std::sqrt(d(i));
    sqrt_info.row(i) *= scale;
  }
  return sqrt_info;
}

}  // namespace vkvio::backend
