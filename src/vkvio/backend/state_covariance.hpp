// SPDX-License-Identifier: BSD-3-Clause
// What the estimate can report beyond the newest state, read off the window after optimisation:
// the marginal covariance of the newest state and the window's landmarks in the world frame.
//
// Covariance: the window's Gauss-Newton system is built once more at the optimised estimate (the
// landmark blocks' Schur complement, the IMU factors, the marginalisation prior — the same terms
// and code as one LM iteration, without damping), and the 15×15 block of its inverse that belongs
// to the newest state is taken (an LDLT factorisation and 15 solves). Landmarks are eliminated in
// the Schur complement, so their uncertainty is accounted for. The tangent is the estimator's:
// position (m, world), rotation (rad, world-frame left increment R ← Exp(δφ)·R), velocity (m/s,
// world), gyro bias, accel bias. Cost: about one LM iteration's linearisation per frame, which is
// why BackendConfig::compute_covariance is off by default (bench: docs/mcap_export.md).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "vkvio/backend/sliding_window.hpp"

namespace vkvio::backend {

/// The 15×15 covariance of the newest frame state (order above); nothing when the system is not
/// positive definite, the result is not finite, or the rotation is not determined yet (a std above
/// 1 rad: the first frame or two after initialisation, before the IMU has fixed roll and pitch).
template <typename Scalar>
std::optional<Eigen::Matrix<double, 15, 15>> newest_state_covariance(const SlidingWindow<Scalar>& window);

/// Every landmark of the window with a positive inverse distance, in the world frame (m), in
/// landmark id order.
template <typename Scalar>
std::vector<Eigen::Vector3d> landmarks_in_world(const SlidingWindow<Scalar>& window);

}  // namespace vkvio::backend
