// SPDX-License-Identifier: BSD-3-Clause
// SO(3) as a unit quaternion, with the exponential map, its Jacobians and hat/vee.
// Conventions follow Sophus: tangent ω ∈ R³, Exp(ω) = exp(hat(ω)), right Jacobian J_r with
// Exp(ω + δ) ≈ Exp(ω) Exp(J_r(ω) δ).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <limits>

namespace vkvio {

template <typename Scalar>
struct LieConstants {
  /// Below this angle the closed forms are replaced by their Taylor series.
  static Scalar small_angle() { return std::sqrt(std::numeric_limits<Scalar>::epsilon()); }
};

template <typename Scalar>
class SO3 {
 public:
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;
  using Mat3 = Eigen::Matrix<Scalar, 3, 3>;
  using Quat = Eigen::Quaternion<Scalar>;

  SO3() : q_(Quat::Identity()) {}
  /// Normalises the quaternion.
  explicit SO3(const Quat& q) : q_(q.normalized()) {}
  explicit SO3(const Mat3& R) : q_(Quat(R).normalized()) {}

  static SO3 exp(const Vec3& omega) {
    const Scalar theta_sq = omega.squaredNorm();
    const Scalar theta = std::sqrt(theta_sq);
    const Scalar half = theta / Scalar(2);
    Scalar imag_factor;
    Scalar real;
    if (theta < LieConstants<Scalar>::small_angle()) {
      const Scalar theta_po4 = theta_sq * theta_sq;
      imag_factor = Scalar(0.5) - theta_sq / Scalar(48) + theta_po4 / Scalar(3840);
      real = Scalar(1) - theta_sq / Scalar(8) + theta_po4 / Scalar(384);
    } else {
      imag_factor = std::sin(half) / theta;
      real = std::cos(half);
    }
    SO3 result;
    result.q_ = Quat(real, imag_factor * omega.x(), imag_factor * omega.y(), imag_factor * omega.z());
    return result;
  }

  [[nodiscard]] Vec3 log() const {
    // Use the quaternion with w ≥ 0 so the angle is in [0, π].
    Scalar w = q_.w();
    Vec3 v = q_.vec();
    if (w < 0) {
      w = -w;
      v = -v;
    }
    const Scalar n = v.norm();
    if (n < LieConstants<Scalar>::small_angle()) {
      // atan(n/w)/n ≈ 1/w (1 - n²/(3w²))
      const Scalar scale = Scalar(2) / w - Scalar(2) / Scalar(3) * n * n / (w * w * w);
      return scale * v;
    }
    const Scalar theta = Scalar(2) * std::atan2(n, w);
    return (theta / n) * v;
  }

  static Mat3 hat(const Vec3& w) {
    Mat3 m;
    m << Scalar(0), -w.z(), w.y(), w.z(), Scalar(0), -w.x(), -w.y(), w.x(), Scalar(0);
    return m;
  }
  static Vec3 vee(const Mat3& m) { return Vec3(m(2, 1), m(0, 2), m(1, 0)); }

  /// J_r(ω): Exp(ω + δ) ≈ Exp(ω) Exp(J_r δ).
  static Mat3 right_jacobian(const Vec3& omega) { return left_jacobian(-omega); }
  static Mat3 right_jacobian_inverse(const Vec3& omega) { return left_jacobian_inverse(-omega); }

  /// J_l(ω): Exp(ω + δ) ≈ Exp(J_l δ) Exp(ω).
  static Mat3 left_jacobian(const Vec3& omega) {
    const Scalar theta_sq = omega.squaredNorm();
    const Mat3 W = hat(omega);
    // (1 − cos θ)/θ² and (θ − sin θ)/θ³ cancel catastrophically for small θ (in float already at
    // θ ≈ 1e-3), so below θ = 0.1 both come from their Taylor series (truncation < 1e-15).
    Scalar a;
    Scalar b;
    if (theta_sq < kSeriesAngleSq) {
      a = Scalar(0.5) - theta_sq / Scalar(24) + theta_sq * theta_sq / Scalar(720) -
          theta_sq * theta_sq * theta_sq / Scalar(40320);
      b = Scalar(1) / Scalar(6) - theta_sq / Scalar(120) + theta_sq * theta_sq / Scalar(5040) -
          theta_sq * theta_sq * theta_sq / Scalar(362880);
    } else {
      const Scalar theta = std::sqrt(theta_sq);
      a = (Scalar(1) - std::cos(theta)) / theta_sq;
      b = (theta - std::sin(theta)) / (theta_sq * theta);
    }
    return Mat3::Identity() + a * W + b * W * W;
  }
  static Mat3 left_jacobian_inverse(const Vec3& omega) {
    const Scalar theta_sq = omega.squaredNorm();
    const Mat3 W = hat(omega);
    // c = (1 − (θ/2) cot(θ/2))/θ², series below θ = 0.1 for the same cancellation reason.
    Scalar c;
    if (theta_sq < kSeriesAngleSq) {
      c = Scalar(1) / Scalar(12) + theta_sq / Scalar(720) + theta_sq * theta_sq / Scalar(30240) +
          theta_sq * theta_sq * theta_sq / Scalar(1209600);
    } else {
      const Scalar theta = std::sqrt(theta_sq);
      const Scalar half = theta / Scalar(2);
      c = (Scalar(1) - half * std::cos(half) / std::sin(half)) / theta_sq;
    }
    return Mat3::Identity() - Scalar(0.5) * W + c * W * W;
  }

  [[nodiscard]] SO3 inverse() const {
    SO3 r;
    r.q_ = q_.conjugate();
    return r;
  }
  SO3 operator*(const SO3& other) const {
    SO3 r;
    r.q_ = (q_ * other.q_).normalized();
    return r;
  }
  SO3& operator*=(const SO3& other) { return *this = *this * other; }
  Vec3 operator*(const Vec3& p) const { return q_ * p; }

  /// Adjoint: R Exp(ω) R⁻¹ = Exp(Adj ω), for SO(3) the rotation matrix itself.
  [[nodiscard]] Mat3 adjoint() const { return matrix(); }
  [[nodiscard]] Mat3 matrix() const { return q_.toRotationMatrix(); }
  [[nodiscard]] const Quat& unit_quaternion() const { return q_; }

  template <typename Other>
  [[nodiscard]] SO3<Other> cast() const {
    return SO3<Other>(q_.template cast<Other>());
  }

 private:
  static constexpr Scalar kSeriesAngleSq = Scalar(0.01);  // θ < 0.1 rad
  Quat q_;
};

using SO3d = SO3<double>;
using SO3f = SO3<float>;

}  // namespace vkvio
