// SPDX-License-Identifier: BSD-3-Clause
// Basalt's IMU preintegration between two frames, in double precision: covariance
// propagation, bias Jacobians, state prediction and the 9-D residual with analytic Jacobians.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "vkvio/backend/imu_state.hpp"
#include "vkvio/camera/calibration.hpp"
#include "vkvio/core/imu_sample.hpp"
#include "vkvio/core/so3.hpp"

namespace vkvio::backend {

class ImuPreintegration {
 public:
  using Vec3 = Eigen::Vector3d;
  using Vec9 = Eigen::Matrix<double, 9, 1>;
  using Mat9 = Eigen::Matrix<double, 9, 9>;
  using Mat93 = Eigen::Matrix<double, 9, 3>;
  using Mat9x15 = Eigen::Matrix<double, 9, 15>;

  /// Starts at `start_t_ns` with the start state's biases as linearisation biases.
  ImuPreintegration(int64_t start_t_ns, const Vec3& bias_gyro_lin, const Vec3& bias_accel_lin);

  /// Integrates one statically calibrated sample whose values hold over (previous end, t_ns].
  /// `accel_var_d`, `gyro_var_d` are the discrete-time variances (σ_d² = density²·rate).
  void integrate(int64_t t_ns, const Vec3& gyro_rad_s, const Vec3& accel_m_s2, const Vec3& accel_var_d,
                 const Vec3& gyro_var_d);

  [[nodiscard]] int64_t start_t_ns() const { return start_t_ns_; }
  [[nodiscard]] int64_t delta_t_ns() const { return delta_t_ns_; }
  [[nodiscard]] const SO3d& delta_R() const { return delta_R_; }
  [[nodiscard]] const Vec3& delta_v() const { return delta_v_; }
  [[nodiscard]] const Vec3& delta_p() const { return delta_p_; }
  /// Covariance of (Δp, ΔR, Δv), in that order.
  [[nodiscard]] const Mat9& covariance() const { return cov_; }
  [[nodiscard]] const Mat93& d_delta_d_bias_gyro() const { return d_delta_d_bg_; }
  [[nodiscard]] const Mat93& d_delta_d_bias_accel() const { return d_delta_d_ba_; }
  [[nodiscard]] const Vec3& bias_gyro_lin() const { return bias_gyro_lin_; }
  [[nodiscard]] const Vec3& bias_accel_lin() const { return bias_accel_lin_; }

  /// R₁ = R₀ΔR, v₁ = v₀ + gΔt + R₀Δv, p₁ = p₀ + v₀Δt + ½gΔt² + R₀Δp (biases carried over).
  [[nodiscard]] ImuState<double> predict(const ImuState<double>& state0, const Vec3& gravity_world) const;

  /// Residual (r_p, r_R, r_v) between state0 and state1 with state0's current biases; Jacobians
  /// w.r.t. the 15-D tangents of both states when non-null (∂/∂bias of state1 is zero).
  Vec9 residual(const ImuState<double>& state0, const ImuState<double>& state1, const Vec3& gravity_world,
                Mat9x15* d_r_d_state0 = nullptr, Mat9x15* d_r_d_state1 = nullptr) const;

  /// L with Lᵀ L = Σ⁻¹ (LDLT with pivoting; D entries below the smallest normal float are zero).
  [[nodiscard]] Mat9 sqrt_information() const;

 private:
  int64_t start_t_ns_;
  int64_t delta_t_ns_ = 0;
  Vec3 bias_gyro_lin_;
  Vec3 bias_accel_lin_;
  SO3d delta_R_;
  Vec3 delta_v_ = Vec3::Zero();
  Vec3 delta_p_ = Vec3::Zero();
  Mat9 cov_ = Mat9::Zero();
  Mat93 d_delta_d_bg_ = Mat93::Zero();
  Mat93 d_delta_d_ba_ = Mat93::Zero();
};

/// Discrete-time white-noise variances of one IMU sample: σ_d² = (density·√rate)².
struct ImuNoise {
  Eigen::Vector3d accel_var_d = Eigen::Vector3d::Zero();  ///< (m/s²)²
  Eigen::Vector3d gyro_var_d = Eigen::Vector3d::Zero();   ///< (rad/s)²

  static ImuNoise from_calibration(const camera::ImuCalibration& calib);
};

/// Preintegrates `samples` (statically calibrated, in time order) from `t0_ns` to `t1_ns` with
/// Basalt's sample selection: samples with t ≤ t0 are skipped, every sample with
/// t0 < t ≤ t1 is one step, and if they end before t1 one more step runs to t1 with the values of
/// the first sample after t1. Throws vkvio::Error when no sample reaches t1 (the IMU must cover
/// the interval) or when t1 < t0.
ImuPreintegration integrate_between(const std::vector<ImuSample>& samples, int64_t t0_ns, int64_t t1_ns,
                                    const Eigen::Vector3d& bias_gyro_lin, const Eigen::Vector3d& bias_accel_lin,
                                    const ImuNoise& noise);

/// The same on raw samples: each one is corrected by the static calibration `calib` first, and
/// the noise comes from `calib` too.
ImuPreintegration integrate_raw_between(const std::vector<ImuSample>& raw_samples, int64_t t0_ns, int64_t t1_ns,
                                        const Eigen::Vector3d& bias_gyro_lin, const Eigen::Vector3d& bias_accel_lin,
                                        const camera::ImuCalibration& calib);

/// A raw sample corrected by the static IMU calibration, time unchanged.
ImuSample calibrate_sample(const camera::ImuCalibration& calib, const ImuSample& raw);

}  // namespace vkvio::backend
