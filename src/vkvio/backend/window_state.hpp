// SPDX-License-Identifier: BSD-3-Clause
// Window variables with first-estimate linearisation: once a variable is part of the
// marginalisation prior its linearisation point is frozen and increments accumulate in `delta`.
#pragma once

#include <Eigen/Core>

#include "vkvio/backend/imu_state.hpp"
#include "vkvio/core/se3.hpp"

namespace vkvio::backend {

/// p ← p + δp, R ← Exp(δφ)·R: the decoupled (world-frame) pose update of the spec.
template <typename Scalar>
void apply_pose_increment(SE3<Scalar>& T, const Eigen::Matrix<Scalar, 6, 1>& inc) {
  T.translation() += inc.template head<3>();
  T.so3() = SO3<Scalar>::exp(inc.template tail<3>()) * T.so3();
}

/// 6-DoF keyframe pose.
template <typename Scalar>
struct PoseVar {
  using Vec6 = Eigen::Matrix<Scalar, 6, 1>;
  SE3<Scalar> T_lin;          ///< linearisation point (= current value while not linearised)
  Vec6 delta = Vec6::Zero();  ///< accumulated increment since linearisation
  bool linearized = false;

  [[nodiscard]] SE3<Scalar> current() const {
    if (!linearized) return T_lin;
    SE3<Scalar> T = T_lin;
    apply_pose_increment(T, delta);
    return T;
  }
  void apply_increment(const Vec6& inc) {
    if (linearized) {
      delta += inc;
    } else {
      apply_pose_increment(T_lin, inc);
    }
  }
};

/// 15-DoF frame state.
template <typename Scalar>
struct StateVar {
  using Vec15 = Eigen::Matrix<Scalar, 15, 1>;
  ImuState<Scalar> lin;  ///< linearisation point (= current value while not linearised)
  Vec15 delta = Vec15::Zero();
  bool linearized = false;

  [[nodiscard]] ImuState<Scalar> current() const {
    if (!linearized) return lin;
    ImuState<Scalar> s = lin;
    s.apply_increment(delta);
    return s;
  }
  void apply_increment(const Vec15& inc) {
    if (linearized) {
      delta += inc;
    } else {
      lin.apply_increment(inc);
    }
  }
  /// Freezes the current value as linearisation point (no-op when already linearised).
  void set_linearized() {
    if (linearized) return;
    delta.setZero();
    linearized = true;
  }
};

template <typename Scalar>
ImuState<double> to_double(const ImuState<Scalar>& s) {
  ImuState<double> d;
  d.t_ns = s.t_ns;
  d.T_world_imu = s.T_world_imu.template cast<double>();
  d.v_world_imu = s.v_world_imu.template cast<double>();
  d.bias_gyro = s.bias_gyro.template cast<double>();
  d.bias_accel = s.bias_accel.template cast<double>();
  return d;
}

template <typename Scalar>
ImuState<Scalar> from_double(const ImuState<double>& d) {
  ImuState<Scalar> s;
  s.t_ns = d.t_ns;
  s.T_world_imu = d.T_world_imu.template cast<Scalar>();
  s.v_world_imu = d.v_world_imu.template cast<Scalar>();
  s.bias_gyro = d.bias_gyro.template cast<Scalar>();
  s.bias_accel = d.bias_accel.template cast<Scalar>();
  return s;
}

}  // namespace vkvio::backend
