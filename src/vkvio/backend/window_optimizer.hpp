// SPDX-License-Identifier: BSD-3-Clause
// Levenberg–Marquardt over the whole window (spec B.8): landmarks eliminated by QR, dense reduced
// system (poses, states) solved by LDLT, landmarks back-substituted.
#pragma once

#include "vkvio/backend/backend_config.hpp"
#include "vkvio/backend/sliding_window.hpp"

namespace vkvio::backend {

struct OptimizeStats {
  int iterations = 0;          ///< solves, rejected steps included
  double initial_cost = 0;
  double final_cost = 0;
  // Wall time of the phases, summed over the iterations (ms): where a frame's time goes.
  double linearize_ms = 0;     ///< landmark blocks: Jacobians, QR of the landmark columns
  double reduce_ms = 0;        ///< blocks, IMU factors and prior summed into the reduced system
  double solve_ms = 0;         ///< damping and LDLT
  double update_ms = 0;        ///< back-substitution, increments, backup/restore
  double cost_ms = 0;          ///< cost at the new estimate
};

/// Total cost ½|·|² of vision (robust), IMU, bias walk and prior at the current estimate.
template <typename Scalar>
double window_cost(const SlidingWindow<Scalar>& window);

/// Prior residual J δ + r with δ the accumulated increments of the prior's variables.
template <typename Scalar>
Eigen::Matrix<Scalar, Eigen::Dynamic, 1> prior_residual(const SlidingWindow<Scalar>& window);

template <typename Scalar>
OptimizeStats optimize_window(SlidingWindow<Scalar>& window, const BackendConfig& config);

}  // namespace vkvio::backend
