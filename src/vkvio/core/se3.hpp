// SPDX-License-Identifier: BSD-3-Clause
// SE(3) as (SO(3), t). Tangent ξ = (υ, ω) with translation first, as Sophus and Basalt.
// T_a_b maps points from frame b into frame a: p_a = T_a_b * p_b.
#pragma once

#include "vkvio/core/so3.hpp"

namespace vkvio {

template <typename Scalar>
class SE3 {
 public:
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;
  using Vec6 = Eigen::Matrix<Scalar, 6, 1>;
  using Mat3 = Eigen::Matrix<Scalar, 3, 3>;
  using Mat4 = Eigen::Matrix<Scalar, 4, 4>;
  using Mat6 = Eigen::Matrix<Scalar, 6, 6>;

  SE3() : t_(Vec3::Zero()) {}
  SE3(const SO3<Scalar>& R, const Vec3& t) : R_(R), t_(t) {}
  SE3(const Eigen::Quaternion<Scalar>& q, const Vec3& t) : R_(q), t_(t) {}

  static SE3 exp(const Vec6& xi) {
    const Vec3 upsilon = xi.template head<3>();
    const Vec3 omega = xi.template tail<3>();
    return SE3(SO3<Scalar>::exp(omega), SO3<Scalar>::left_jacobian(omega) * upsilon);
  }
  [[nodiscard]] Vec6 log() const {
    const Vec3 omega = R_.log();
    Vec6 xi;
    xi.template head<3>() = SO3<Scalar>::left_jacobian_inverse(omega) * t_;
    xi.template tail<3>() = omega;
    return xi;
  }

  static Mat4 hat(const Vec6& xi) {
    Mat4 m = Mat4::Zero();
    m.template topLeftCorner<3, 3>() = SO3<Scalar>::hat(xi.template tail<3>());
    m.template topRightCorner<3, 1>() = xi.template head<3>();
    return m;
  }
  static Vec6 vee(const Mat4& m) {
    Vec6 xi;
    xi.template head<3>() = m.template topRightCorner<3, 1>();
    xi.template tail<3>() = SO3<Scalar>::vee(m.template topLeftCorner<3, 3>());
    return xi;
  }

  [[nodiscard]] SE3 inverse() const {
    const SO3<Scalar> R_inv = R_.inverse();
    return SE3(R_inv, -(R_inv * t_));
  }
  SE3 operator*(const SE3& o) const { return SE3(R_ * o.R_, R_ * o.t_ + t_); }
  SE3& operator*=(const SE3& o) { return *this = *this * o; }
  Vec3 operator*(const Vec3& p) const { return R_ * p + t_; }

  /// Adj(T) with T Exp(ξ) T⁻¹ = Exp(Adj ξ), for ξ = (υ, ω).
  [[nodiscard]] Mat6 adjoint() const {
    const Mat3 R = R_.matrix();
    Mat6 adj;
    adj.template topLeftCorner<3, 3>() = R;
    adj.template topRightCorner<3, 3>() = SO3<Scalar>::hat(t_) * R;
    adj.template bottomLeftCorner<3, 3>().setZero();
    adj.template bottomRightCorner<3, 3>() = R;
    return adj;
  }

  [[nodiscard]] Mat4 matrix() const {
    Mat4 m = Mat4::Identity();
    m.template topLeftCorner<3, 3>() = R_.matrix();
    m.template topRightCorner<3, 1>() = t_;
    return m;
  }
  [[nodiscard]] const SO3<Scalar>& so3() const { return R_; }
  SO3<Scalar>& so3() { return R_; }
  [[nodiscard]] const Vec3& translation() const { return t_; }
  Vec3& translation() { return t_; }
  [[nodiscard]] Mat3 rotation_matrix() const { return R_.matrix(); }
  [[nodiscard]] const Eigen::Quaternion<Scalar>& unit_quaternion() const { return R_.unit_quaternion(); }

  template <typename Other>
  [[nodiscard]] SE3<Other> cast() const {
    return SE3<Other>(R_.template cast<Other>(), t_.template cast<Other>());
  }

 private:
  SO3<Scalar> R_;
  Vec3 t_;
};

using SE3d = SE3<double>;
using SE3f = SE3<float>;

}  // namespace vkvio
