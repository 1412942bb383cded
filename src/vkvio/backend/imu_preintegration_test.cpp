// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/backend/imu_preintegration.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>
#include <vector>

#include "vkvio/core/error.hpp"
#include "vkvio/core/time.hpp"

namespace vkvio::backend {
namespace {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Vec9 = ImuPreintegration::Vec9;
using Mat9 = ImuPreintegration::Mat9;

const Vec3 kGravity(0, 0, -9.81);

/// A body trajectory with everything an ideal IMU would measure, at time t (s).
struct TrajectoryPoint {
  SO3d R_world_imu;
  Vec3 p_world;
  Vec3 v_world;
  Vec3 gyro_rad_s;  ///< body angular velocity
  Vec3 accel_m_s2;  ///< specific force in the body frame, Rᵀ(a − g)
};
using Trajectory = std::function<TrajectoryPoint(double)>;

/// Constant angular velocity ω and constant body specific force along ω: the world acceleration
/// is then constant, so the one-sample-per-interval scheme has no discretisation error.
Trajectory screw_motion() {
  const SO3d R0 = SO3d::exp(Vec3(0.4, -0.2, 1.3));
  const Vec3 p0(1.0, -2.0, 0.5);
  const Vec3 v0(0.3, 0.7, -0.2);
  const Vec3 omega(0.3, -0.5, 0.8);
  const Vec3 accel_body = 2.5 * omega.normalized();
  return [=](double t) {
    TrajectoryPoint s;
    s.R_world_imu = R0 * SO3d::exp(omega * t);
    const Vec3 a_world = R0 * accel_body + kGravity;
    s.p_world = p0 + v0 * t + 0.5 * a_world * t * t;
    s.v_world = v0 + a_world * t;
    s.gyro_rad_s = omega;
    s.accel_m_s2 = accel_body;
    return s;
  };
}

/// A smooth MAV-like motion: sinusoidal position (±1 m, up to 1.5 m/s) and rotation vector
/// φ(t); body rate ω = J_r(φ) φ̇ since d/dt Exp(φ) = Exp(φ) hat(J_r(φ) φ̇).
Trajectory smooth_motion() {
  return [](double t) {
    TrajectoryPoint s;
    const Vec3 phi(0.3 * std::sin(1.1 * t), 0.2 * std::sin(0.7 * t + 1.0), 0.5 * t + 0.1 * std::cos(1.3 * t));
    const Vec3 phi_dot(0.33 * std::cos(1.1 * t), 0.14 * std::cos(0.7 * t + 1.0), 0.5 - 0.13 * std::sin(1.3 * t));
    s.R_world_imu = SO3d::exp(phi);
    s.gyro_rad_s = SO3d::right_jacobian(phi) * phi_dot;
    s.p_world = Vec3(std::sin(1.5 * t), 0.8 * std::cos(0.9 * t), 1.0 + 0.3 * std::sin(2.0 * t));
    s.v_world = Vec3(1.5 * std::cos(1.5 * t), -0.72 * std::sin(0.9 * t), 0.6 * std::cos(2.0 * t));
    const Vec3 a_world(-2.25 * std::sin(1.5 * t), -0.648 * std::cos(0.9 * t), -1.2 * std::sin(2.0 * t));
    s.accel_m_s2 = s.R_world_imu.inverse() * (a_world - kGravity);
    return s;
  };
}

ImuState<double> state_at(const Trajectory& traj, double t_s) {
  const TrajectoryPoint s = traj(t_s);
  ImuState<double> state;
  state.t_ns = s_to_ns(t_s);
  state.T_world_imu = SE3d(s.R_world_imu, s.p_world);
  state.v_world_imu = s.v_world;
  return state;
}

/// Ideal samples at `rate_hz` over (t0, t1] (plus the biases the sensor adds).
std::vector<ImuSample> sample_imu(const Trajectory& traj, double t0_s, double t1_s, double rate_hz,
                                  const Vec3& bias_gyro = Vec3::Zero(), const Vec3& bias_accel = Vec3::Zero()) {
  std::vector<ImuSample> samples;
  const auto n = static_cast<int>(std::llround((t1_s - t0_s) * rate_hz));
  for (int k = 1; k <= n; ++k) {
    const double t = t0_s + k / rate_hz;
    const TrajectoryPoint s = traj(t);
    samples.push_back({s_to_ns(t), s.gyro_rad_s + bias_gyro, s.accel_m_s2 + bias_accel});
  }
  return samples;
}

ImuPreintegration integrate_all(const std::vector<ImuSample>& samples, int64_t t0_ns, const Vec3& bg, const Vec3& ba,
                                const ImuNoise& noise = {}) {
  ImuPreintegration preint(t0_ns, bg, ba);
  for (const auto& s : samples)
    preint.integrate(s.t_ns, s.gyro_rad_s, s.accel_m_s2, noise.accel_var_d, noise.gyro_var_d);
  return preint;
}

/// The 9-D difference of two deltas in the covariance's own coordinates: [p | left rotation | v].
Vec9 delta_difference(const ImuPreintegration& a, const ImuPreintegration& b) {
  Vec9 d;
  d.segment<3>(0) = a.delta_p() - b.delta_p();
  d.segment<3>(3) = (a.delta_R() * b.delta_R().inverse()).log();
  d.segment<3>(6) = a.delta_v() - b.delta_v();
  return d;
}

double rotation_error_rad(const SO3d& a, const SO3d& b) { return (a * b.inverse()).log().norm(); }

ImuNoise euroc_noise() {
  ImuNoise noise;
  // Basalt's EuRoC calibration values at 200 Hz (σ_d = density·√rate).
  noise.accel_var_d = Vec3::Constant(std::pow(0.016 * std::sqrt(200.0), 2));
  noise.gyro_var_d = Vec3::Constant(std::pow(0.000282 * std::sqrt(200.0), 2));
  return noise;
}

TEST(ImuPreintegration, PredictionIsExactOnScrewMotion) {
  const Trajectory traj = screw_motion();
  const Vec3 bg(0.01, -0.02, 0.005);
  const Vec3 ba(0.1, 0.05, -0.08);
  const auto samples = sample_imu(traj, 0.0, 1.0, 200.0, bg, ba);
  const ImuState<double> start = state_at(traj, 0.0);
  const ImuPreintegration preint = integrate_all(samples, start.t_ns, bg, ba);
  ImuState<double> start_with_bias = start;
  start_with_bias.bias_gyro = bg;
  start_with_bias.bias_accel = ba;
  const ImuState<double> predicted = preint.predict(start_with_bias, kGravity);
  const ImuState<double> truth = state_at(traj, 1.0);
  EXPECT_EQ(preint.delta_t_ns(), s_to_ns(1.0));
  EXPECT_EQ(predicted.t_ns, truth.t_ns);
  // Only rounding remains: 200 steps of double arithmetic on O(10) quantities, far below 1e-9.
  EXPECT_LT((predicted.T_world_imu.translation() - truth.T_world_imu.translation()).norm(), 1e-9);
  EXPECT_LT((predicted.v_world_imu - truth.v_world_imu).norm(), 1e-9);
  EXPECT_LT(rotation_error_rad(predicted.T_world_imu.so3(), truth.T_world_imu.so3()), 1e-9);
  EXPECT_EQ(predicted.bias_gyro, bg);
  EXPECT_EQ(predicted.bias_accel, ba);
  // The residual against the true end state is zero too.
  const Vec9 r = preint.residual(start_with_bias, truth, kGravity);
  EXPECT_LT(r.norm(), 1e-9);
}

TEST(ImuPreintegration, SmoothMotionErrorIsFirstOrderInTheSamplePeriod) {
  // The sample at the end of each interval stands for the whole interval: a right-rectangle rule,
  // so the error over a fixed window falls linearly with the sample period.
  const Trajectory traj = smooth_motion();
  const ImuState<double> start = state_at(traj, 0.3);
  const ImuState<double> truth = state_at(traj, 1.3);
  double position_error[2];
  double rotation_error[2];
  double velocity_error[2];
  const double rates[2] = {200.0, 1600.0};
  for (int i = 0; i < 2; ++i) {
    const auto samples = sample_imu(traj, 0.3, 1.3, rates[i]);
    const ImuState<double> predicted =
        integrate_all(samples, start.t_ns, Vec3::Zero(), Vec3::Zero()).predict(start, kGravity);
    position_error[i] = (predicted.T_world_imu.translation() - truth.T_world_imu.translation()).norm();
    velocity_error[i] = (predicted.v_world_imu - truth.v_world_imu).norm();
    rotation_error[i] = rotation_error_rad(predicted.T_world_imu.so3(), truth.T_world_imu.so3());
  }
  // At 200 Hz over 1 s: |ω̇|·T·dt/2 ≈ 0.4 rad/s² · 1 s · 2.5 ms ≈ 1e-3 rad, and the tilt error
  // times g leaks into velocity (≈ 1e-2 m/s) and position (≈ 5e-3 m).
  EXPECT_LT(rotation_error[0], 3e-3);
  EXPECT_LT(velocity_error[0], 3e-2);
  EXPECT_LT(position_error[0], 1.5e-2);
  // 8× the rate → 8× smaller, within 20 % (the second-order terms are tiny at these rates).
  EXPECT_NEAR(rotation_error[0] / rotation_error[1], 8.0, 1.6);
  EXPECT_NEAR(velocity_error[0] / velocity_error[1], 8.0, 1.6);
  EXPECT_NEAR(position_error[0] / position_error[1], 8.0, 1.6);
}

/// A random but well-conditioned pair of states and a preintegration between them.
struct ResidualCase {
  ImuPreintegration preint{0, Vec3::Zero(), Vec3::Zero()};
  ImuState<double> state0;
  ImuState<double> state1;
};

ResidualCase make_residual_case(const Vec3& bias_offset_gyro, const Vec3& bias_offset_accel) {
  const Trajectory traj = smooth_motion();
  const Vec3 bg_lin(0.002, -0.003, 0.001);
  const Vec3 ba_lin(0.05, -0.02, 0.03);
  const auto samples = sample_imu(traj, 0.5, 0.6, 200.0, bg_lin, ba_lin);
  ResidualCase c;
  c.state0 = state_at(traj, 0.5);
  c.preint = integrate_all(samples, c.state0.t_ns, bg_lin, ba_lin, euroc_noise());
  c.state0.bias_gyro = bg_lin + bias_offset_gyro;
  c.state0.bias_accel = ba_lin + bias_offset_accel;
  // Move state1 away from the prediction so every residual block is non-zero.
  c.state1 = state_at(traj, 0.6);
  Eigen::Matrix<double, 15, 1> off;
  off << 0.02, -0.01, 0.015, 0.03, -0.02, 0.01, 0.05, 0.02, -0.04, 0.001, 0.002, -0.001, 0.01, -0.02, 0.01;
  c.state1.apply_increment(off);
  return c;
}

/// Central differences of the residual over the 15-D tangent of one state.
ImuPreintegration::Mat9x15 numerical_jacobian(const ResidualCase& c, bool wrt_state0) {
  constexpr double kStep = 1e-6;
  ImuPreintegration::Mat9x15 J;
  for (int j = 0; j < 15; ++j) {
    Eigen::Matrix<double, 15, 1> inc = Eigen::Matrix<double, 15, 1>::Zero();
    inc(j) = kStep;
    ImuState<double> plus0 = c.state0, minus0 = c.state0, plus1 = c.state1, minus1 = c.state1;
    if (wrt_state0) {
      plus0.apply_increment(inc);
      minus0.apply_increment(-inc);
    } else {
      plus1.apply_increment(inc);
      minus1.apply_increment(-inc);
    }
    J.col(j) = (c.preint.residual(plus0, plus1, kGravity) - c.preint.residual(minus0, minus1, kGravity)) / (2 * kStep);
  }
  return J;
}

TEST(ImuPreintegration, ResidualJacobiansMatchNumericalDifferentiationAtTheLinearisationBiases) {
  const ResidualCase c = make_residual_case(Vec3::Zero(), Vec3::Zero());
  ImuPreintegration::Mat9x15 J0, J1;
  const Vec9 r = c.preint.residual(c.state0, c.state1, kGravity, &J0, &J1);
  EXPECT_GT(r.norm(), 1e-2);
  // Central differences with h = 1e-6 on O(1) residuals: truncation ~h² and rounding ~1e-16/h.
  const auto N0 = numerical_jacobian(c, true);
  const auto N1 = numerical_jacobian(c, false);
  EXPECT_LT((J0 - N0).cwiseAbs().maxCoeff(), 1e-7) << "analytic\n" << J0 << "\nnumerical\n" << N0;
  EXPECT_LT((J1 - N1).cwiseAbs().maxCoeff(), 1e-7) << "analytic\n" << J1 << "\nnumerical\n" << N1;
}

TEST(ImuPreintegration, ResidualJacobiansMatchNumericalDifferentiationAwayFromTheLinearisationBiases) {
  const Vec3 d_bg(0.004, -0.003, 0.005);
  const Vec3 d_ba(0.03, 0.02, -0.04);
  const ResidualCase c = make_residual_case(d_bg, d_ba);
  ImuPreintegration::Mat9x15 J0, J1;
  c.preint.residual(c.state0, c.state1, kGravity, &J0, &J1);
  const auto N0 = numerical_jacobian(c, true);
  const auto N1 = numerical_jacobian(c, false);
  EXPECT_LT((J1 - N1).cwiseAbs().maxCoeff(), 1e-7);
  // Every block is exact except ∂r_R/∂b_g: like Basalt it is J_l⁻¹(r_R)·J_R^g, which drops the
  // factor J_l(J_R^g δb_g) = I + O(|J_R^g δb_g|) ≈ I + O(5e-4) here.
  ImuPreintegration::Mat9x15 exact_part = J0 - N0;
  const Mat3 rot_bg_error = exact_part.block<3, 3>(3, 9);
  exact_part.block<3, 3>(3, 9).setZero();
  EXPECT_LT(exact_part.cwiseAbs().maxCoeff(), 1e-7);
  const double rot_bg_norm = N0.block<3, 3>(3, 9).norm();
  EXPECT_LT(rot_bg_error.norm(), 1e-3 * rot_bg_norm);
}

/// Entries of a − b relative to b's standard deviations: |a_ij − b_ij| / √(b_ii b_jj).
double max_normalised_difference(const Mat9& a, const Mat9& b) {
  const Vec9 sd = b.diagonal().cwiseSqrt();
  return ((a - b).array() / (sd * sd.transpose()).array()).abs().maxCoeff();
}

/// Gyro-only and accelerometer-only noise as well as both: a term that is small next to the
/// other sensor's (e.g. G_p next to A_p) must still be right.
std::vector<ImuNoise> noise_cases() {
  const ImuNoise both = euroc_noise();
  ImuNoise gyro_only = both;
  gyro_only.accel_var_d.setZero();
  ImuNoise accel_only = both;
  accel_only.gyro_var_d.setZero();
  return {both, gyro_only, accel_only};
}

TEST(ImuPreintegration, CovarianceMatchesNumericallyPropagatedSampleNoise) {
  // Σ of the first-order model is Σ_k J_k diag(σ²) J_kᵀ with J_k = ∂Δ/∂(noise of sample k);
  // the J_k come from re-integrating with one perturbed sample value.
  const Trajectory traj = smooth_motion();
  const auto samples = sample_imu(traj, 0.2, 0.3, 200.0);
  const int64_t t0_ns = s_to_ns(0.2);
  for (const ImuNoise& noise : noise_cases()) {
    const ImuPreintegration nominal = integrate_all(samples, t0_ns, Vec3::Zero(), Vec3::Zero(), noise);
    Mat9 expected = Mat9::Zero();
    constexpr double kStep = 1e-6;
    for (std::size_t k = 0; k < samples.size(); ++k) {
      for (int axis = 0; axis < 6; ++axis) {
        auto plus = samples;
        auto minus = samples;
        if (axis < 3) {
          plus[k].gyro_rad_s(axis) += kStep;
          minus[k].gyro_rad_s(axis) -= kStep;
        } else {
          plus[k].accel_m_s2(axis - 3) += kStep;
          minus[k].accel_m_s2(axis - 3) -= kStep;
        }
        const Vec9 column = delta_difference(integrate_all(plus, t0_ns, Vec3::Zero(), Vec3::Zero()),
                                             integrate_all(minus, t0_ns, Vec3::Zero(), Vec3::Zero())) /
                            (2 * kStep);
        const double var = axis < 3 ? noise.gyro_var_d(axis) : noise.accel_var_d(axis - 3);
        expected += var * column * column.transpose();
      }
    }
    Mat9 propagated = nominal.covariance();
    // Accelerometer noise does not reach the rotation: those rows and columns are exactly zero.
    if (noise.gyro_var_d.isZero()) {
      EXPECT_TRUE((propagated.block<3, 9>(3, 0).isZero(0.0)));
      for (int i = 3; i < 6; ++i) expected(i, i) = propagated(i, i) = 1.0;  // keeps the normalisation finite
    }
    // Exact up to the difference quotients (relative ~1e-8 of each standard deviation product).
    EXPECT_LT(max_normalised_difference(propagated, expected), 1e-6) << "propagated\n"
                                                                     << propagated << "\nnumerical\n"
                                                                     << expected;
  }
}

TEST(ImuPreintegration, CovarianceAgreesWithMonteCarlo) {
  const Trajectory traj = smooth_motion();
  const auto samples = sample_imu(traj, 0.0, 0.2, 200.0);
  // EuRoC noise, and gyro noise 20x stronger so that the rotation error's leak into velocity and
  // position matters. (Gyro noise alone leaves Σ nearly singular along the acceleration, where
  // only second-order effects act, so a linear model cannot be checked by sampling there.)
  ImuNoise strong_gyro = euroc_noise();
  strong_gyro.gyro_var_d *= 400.0;
  const ImuNoise cases[2] = {euroc_noise(), strong_gyro};
  for (std::size_t c = 0; c < 2; ++c) {
    const ImuNoise& noise = cases[c];
    const ImuPreintegration nominal = integrate_all(samples, 0, Vec3::Zero(), Vec3::Zero(), noise);
    const Mat9 L = nominal.sqrt_information();
    std::mt19937_64 rng(7);
    std::normal_distribution<double> normal;
    constexpr int kRuns = 3000;
    Mat9 sum = Mat9::Zero();
    for (int run = 0; run < kRuns; ++run) {
      auto noisy = samples;
      for (auto& s : noisy) {
        for (int a = 0; a < 3; ++a) {
          s.gyro_rad_s(a) += std::sqrt(noise.gyro_var_d(a)) * normal(rng);
          s.accel_m_s2(a) += std::sqrt(noise.accel_var_d(a)) * normal(rng);
        }
      }
      const Vec9 e = L * delta_difference(integrate_all(noisy, 0, Vec3::Zero(), Vec3::Zero()), nominal);
      sum += e * e.transpose();
    }
    // Whitened by the propagated Σ the sample covariance must be I. With 3000 runs each entry has
    // a sampling std of ≤ √(2/3000) ≈ 0.026, so 0.14 is > 5σ (fixed seed: deterministic).
    const Mat9 whitened = sum / kRuns;
    EXPECT_LT((whitened - Mat9::Identity()).cwiseAbs().maxCoeff(), 0.14) << "case " << c << "\n" << whitened;
  }
}

TEST(ImuPreintegration, BiasJacobiansMatchReintegrationWithPerturbedBiases) {
  const Trajectory traj = smooth_motion();
  const Vec3 bg_lin(0.001, 0.002, -0.001);
  const Vec3 ba_lin(0.02, -0.01, 0.05);
  const auto samples = sample_imu(traj, 1.0, 1.5, 200.0, bg_lin, ba_lin);
  const int64_t t0_ns = s_to_ns(1.0);
  const ImuPreintegration nominal = integrate_all(samples, t0_ns, bg_lin, ba_lin);
  constexpr double kStep = 1e-6;
  ImuPreintegration::Mat93 num_bg, num_ba;
  for (int j = 0; j < 3; ++j) {
    const Vec3 e = Vec3::Unit(j) * kStep;
    num_bg.col(j) = delta_difference(integrate_all(samples, t0_ns, bg_lin + e, ba_lin),
                                     integrate_all(samples, t0_ns, bg_lin - e, ba_lin)) /
                    (2 * kStep);
    num_ba.col(j) = delta_difference(integrate_all(samples, t0_ns, bg_lin, ba_lin + e),
                                     integrate_all(samples, t0_ns, bg_lin, ba_lin - e)) /
                    (2 * kStep);
  }
  EXPECT_LT((nominal.d_delta_d_bias_gyro() - num_bg).cwiseAbs().maxCoeff(), 1e-7)
      << nominal.d_delta_d_bias_gyro() << "\n\n"
      << num_bg;
  EXPECT_LT((nominal.d_delta_d_bias_accel() - num_ba).cwiseAbs().maxCoeff(), 1e-7);
  // A finite bias change: the first-order correction leaves only a second-order remainder.
  const Vec3 d_bg(0.003, -0.002, 0.004);
  const Vec3 d_ba(0.05, 0.03, -0.02);
  const Vec9 actual = delta_difference(integrate_all(samples, t0_ns, bg_lin + d_bg, ba_lin + d_ba), nominal);
  const Vec9 linear = nominal.d_delta_d_bias_gyro() * d_bg + nominal.d_delta_d_bias_accel() * d_ba;
  EXPECT_LT((actual - linear).norm(), 1e-2 * linear.norm());
}

TEST(ImuPreintegration, SqrtInformationWhitensTheCovariance) {
  const Trajectory traj = smooth_motion();
  const ImuPreintegration preint =
      integrate_all(sample_imu(traj, 0.0, 0.1, 200.0), 0, Vec3::Zero(), Vec3::Zero(), euroc_noise());
  const Mat9 L = preint.sqrt_information();
  EXPECT_LT((L * preint.covariance() * L.transpose() - Mat9::Identity()).cwiseAbs().maxCoeff(), 1e-9);
  // Before any sample Σ = 0: no information, and no inf/NaN.
  const ImuPreintegration empty(0, Vec3::Zero(), Vec3::Zero());
  EXPECT_TRUE(empty.sqrt_information().isZero(0.0));
}

TEST(ImuPreintegration, IntegrateBetweenSelectsSamplesAsBasalt) {
  const Trajectory traj = smooth_motion();
  const auto samples = sample_imu(traj, 0.0, 1.0, 200.0);  // t = 5, 10, ..., 1000 ms
  const ImuNoise noise = euroc_noise();
  // Window (12 ms, 31 ms]: samples 15, 20, 25, 30 ms, then the 35 ms sample's values up to 31 ms.
  const int64_t t0 = 12'000'000, t1 = 31'000'000;
  const ImuPreintegration got = integrate_between(samples, t0, t1, Vec3::Zero(), Vec3::Zero(), noise);
  ImuPreintegration manual(t0, Vec3::Zero(), Vec3::Zero());
  for (int k = 2; k <= 5; ++k) {
    manual.integrate(samples[k].t_ns, samples[k].gyro_rad_s, samples[k].accel_m_s2, noise.accel_var_d,
                     noise.gyro_var_d);
  }
  manual.integrate(t1, samples[6].gyro_rad_s, samples[6].accel_m_s2, noise.accel_var_d, noise.gyro_var_d);
  EXPECT_EQ(got.start_t_ns(), t0);
  EXPECT_EQ(got.delta_t_ns(), t1 - t0);
  EXPECT_EQ(got.delta_p(), manual.delta_p());
  EXPECT_EQ(got.delta_v(), manual.delta_v());
  EXPECT_EQ(got.covariance(), manual.covariance());
  // A window ending on a sample needs no extra step.
  const ImuPreintegration aligned =
      integrate_between(samples, 10'000'000, 30'000'000, Vec3::Zero(), Vec3::Zero(), noise);
  ImuPreintegration manual_aligned(10'000'000, Vec3::Zero(), Vec3::Zero());
  for (int k = 2; k <= 5; ++k) {
    manual_aligned.integrate(samples[k].t_ns, samples[k].gyro_rad_s, samples[k].accel_m_s2, noise.accel_var_d,
                             noise.gyro_var_d);
  }
  EXPECT_EQ(aligned.delta_v(), manual_aligned.delta_v());
  // No sample inside but one after: a single step with that sample's values (an IMU gap).
  const ImuPreintegration gap = integrate_between(samples, 5'000'001, 9'000'000, Vec3::Zero(), Vec3::Zero(), noise);
  EXPECT_EQ(gap.delta_t_ns(), 3'999'999);
  // The IMU must reach t1; an empty window is the identity.
  EXPECT_THROW(integrate_between(samples, 990'000'000, 1'000'000'001, Vec3::Zero(), Vec3::Zero(), noise), Error);
  EXPECT_THROW(integrate_between(samples, 20, 10, Vec3::Zero(), Vec3::Zero(), noise), Error);
  EXPECT_EQ(integrate_between(samples, 20, 20, Vec3::Zero(), Vec3::Zero(), noise).delta_t_ns(), 0);
}

TEST(ImuPreintegration, RejectsSamplesThatGoBackInTime) {
  ImuPreintegration preint(100, Vec3::Zero(), Vec3::Zero());
  preint.integrate(200, Vec3::Zero(), Vec3(0, 0, 9.81), Vec3::Ones(), Vec3::Ones());
  EXPECT_THROW(preint.integrate(150, Vec3::Zero(), Vec3::Zero(), Vec3::Ones(), Vec3::Ones()), Error);
  EXPECT_THROW(preint.integrate(300, Vec3::Constant(NAN), Vec3::Zero(), Vec3::Ones(), Vec3::Ones()), Error);
}

}  // namespace
}  // namespace vkvio::backend
