// SPDX-License-Identifier: BSD-3-Clause
// SE(2) for the KLT patch warp. Tangent δ = (υx, υy, θ), translation first (Sophus convention):
// Exp(δ) = (R(θ), V(θ) υ) with V = [[sinθ/θ, −(1−cosθ)/θ], [(1−cosθ)/θ, sinθ/θ]].
#pragma once

#include <Eigen/Core>
#include <cmath>

#include "vkvio/core/so3.hpp"

namespace vkvio {

template <typename Scalar>
class SE2 {
 public:
  using Vec2 = Eigen::Matrix<Scalar, 2, 1>;
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;
  using Mat2 = Eigen::Matrix<Scalar, 2, 2>;
  using Mat3 = Eigen::Matrix<Scalar, 3, 3>;

  SE2() : cos_(1), sin_(0), t_(Vec2::Zero()) {}
  SE2(Scalar theta, const Vec2& t) : cos_(std::cos(theta)), sin_(std::sin(theta)), t_(t) {}

  /// V(θ) of the exponential map, with the series near θ = 0.
  static Mat2 v_matrix(Scalar theta) {
    Scalar s_over_t;
    Scalar one_minus_c_over_t;
    if (std::abs(theta) < LieConstants<Scalar>::small_angle()) {
      const Scalar t2 = theta * theta;
      s_over_t = Scalar(1) - t2 / Scalar(6);
      one_minus_c_over_t = theta / Scalar(2) - theta * t2 / Scalar(24);
    } else {
      s_over_t = std::sin(theta) / theta;
      // 1 − cos θ = 2 sin²(θ/2) avoids the cancellation that costs float all its digits near θ = 1e-3.
      const Scalar s_half = std::sin(theta / Scalar(2));
      one_minus_c_over_t = Scalar(2) * s_half * s_half / theta;
    }
    Mat2 V;
    V << s_over_t, -one_minus_c_over_t, one_minus_c_over_t, s_over_t;
    return V;
  }

  static SE2 exp(const Vec3& delta) {
    const Scalar theta = delta.z();
    SE2 r;
    r.cos_ = std::cos(theta);
    r.sin_ = std::sin(theta);
    r.t_ = v_matrix(theta) * delta.template head<2>();
    return r;
  }
  [[nodiscard]] Vec3 log() const {
    const Scalar theta = angle();
    Vec3 delta;
    delta.template head<2>() = v_matrix(theta).inverse() * t_;
    delta.z() = theta;
    return delta;
  }

  static Mat3 hat(const Vec3& d) {
    Mat3 m;
    m << Scalar(0), -d.z(), d.x(), d.z(), Scalar(0), d.y(), Scalar(0), Scalar(0), Scalar(0);
    return m;
  }
  static Vec3 vee(const Mat3& m) { return Vec3(m(0, 2), m(1, 2), m(1, 0)); }

  [[nodiscard]] SE2 inverse() const {
    SE2 r;
    r.cos_ = cos_;
    r.sin_ = -sin_;
    r.t_ = -(r.rotation_matrix() * t_);
    return r;
  }
  SE2 operator*(const SE2& o) const {
    SE2 r;
    // Renormalise the unit complex number so long chains of products stay on the group.
    const Scalar c = cos_ * o.cos_ - sin_ * o.sin_;
    const Scalar s = sin_ * o.cos_ + cos_ * o.sin_;
    const Scalar n = std::sqrt(c * c + s * s);
    r.cos_ = c / n;
    r.sin_ = s / n;
    r.t_ = rotation_matrix() * o.t_ + t_;
    return r;
  }
  Vec2 operator*(const Vec2& p) const { return rotation_matrix() * p + t_; }

  /// Adj(T) with T Exp(δ) T⁻¹ = Exp(Adj δ), for δ = (υx, υy, θ).
  [[nodiscard]] Mat3 adjoint() const {
    Mat3 adj = Mat3::Zero();
    adj.template topLeftCorner<2, 2>() = rotation_matrix();
    adj(0, 2) = t_.y();
    adj(1, 2) = -t_.x();
    adj(2, 2) = Scalar(1);
    return adj;
  }

  [[nodiscard]] Mat2 rotation_matrix() const {
    Mat2 R;
    R << cos_, -sin_, sin_, cos_;
    return R;
  }
  [[nodiscard]] Mat3 matrix() const {
    Mat3 m = Mat3::Identity();
    m.template topLeftCorner<2, 2>() = rotation_matrix();
    m.template topRightCorner<2, 1>() = t_;
    return m;
  }
  [[nodiscard]] Scalar angle() const { return std::atan2(sin_, cos_); }
  [[nodiscard]] const Vec2& translation() const { return t_; }
  Vec2& translation() { return t_; }

 private:
  Scalar cos_;
  Scalar sin_;
  Vec2 t_;
};

using SE2d = SE2<double>;
using SE2f = SE2<float>;

}  // namespace vkvio
