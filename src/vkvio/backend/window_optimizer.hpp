// SPDX-License-Identifier: BSD-3-Clause
// Levenberg–Marquardt over the whole window: landmarks eliminated by QR, dense reduced
// system (poses, states) solved by LDLT, landmarks back-substituted.
#pragma once

#include <Eigen/Cholesky>
#include <map>
#include <vector>

#include "vkvio/backend/backend_config.hpp"
#include "vkvio/backend/landmark_block.hpp"
#include "vkvio/backend/reduced_system.hpp"
#include "vkvio/backend/sliding_window.hpp"

namespace vkvio::backend {

struct OptimizeStats {
  int iterations = 0;  ///< solves, rejected steps included
  double initial_cost = 0;
  double final_cost = 0;
  // Wall time of the phases, summed over the iterations (ms): where a frame's time goes.
  double linearize_ms = 0;     ///< landmark blocks: Jacobians, QR, their sum into H (parallel)
  double reduce_ms = 0;        ///< zeroing the reduced system (the landmark blocks are summed into it
                               ///< inside the linearisation's or the update's parallel pass)
  double reduce_dense_ms = 0;  ///< IMU factors and prior added to it (serial)
  double solve_ms = 0;         ///< damping and LDLT of the reduced system (serial)
  double update_ms = 0;        ///< back-substitution and increments (parallel over landmarks; from 4
                               ///< threads also the next iteration's blocks and their sum into H)
  double backup_ms = 0;        ///< saving and restoring the estimate around a step
  double cost_ms = 0;          ///< cost at the new estimate
};

/// Total cost ½|·|² of vision (robust), IMU, bias walk and prior at the current estimate.
template <typename Scalar>
double window_cost(const SlidingWindow<Scalar>& window);

/// Prior residual J δ + r with δ the accumulated increments of the prior's variables.
template <typename Scalar>
Eigen::Matrix<Scalar, Eigen::Dynamic, 1> prior_residual(const SlidingWindow<Scalar>& window);

/// What optimize_window() keeps between LM iterations and frames: its buffers hold their capacity,
/// so that once warm a frame allocates almost nothing. Contents between calls mean nothing.
template <typename Scalar>
struct OptimizerWorkspace {
  using MatX = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using VecX = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  std::vector<KeypointId> ids;
  std::vector<Landmark<Scalar>*> landmarks;  ///< landmarks[i] is ids[i]
  std::vector<LandmarkBlock<Scalar>> blocks;
  std::vector<LandmarkBlock<Scalar>> next_blocks;  ///< made in an update pass: the next iteration's blocks
  std::vector<double> next_costs;                  ///< their costs
  std::vector<Scalar> q1_decrease;
  std::vector<double> landmark_costs;
  std::vector<Eigen::Matrix<Scalar, 3, 1>> saved_landmarks;  ///< (u, ρ) before the step
  std::map<int64_t, PoseVar<Scalar>> saved_poses;
  std::map<int64_t, StateVar<Scalar>> saved_states;
  // IMU factors and prior, linearised beside the landmarks: their normal-equation terms, added
  // into H after the landmark blocks in the serial order.
  std::vector<std::pair<int, int>> imu_offsets;  ///< offsets of each factor's two states
  std::vector<Eigen::Matrix<Scalar, 30, 30>> imu_H;
  std::vector<Eigen::Matrix<Scalar, 30, 1>> imu_b;
  std::vector<double> imu_costs;
  MatX prior_H;  ///< prior_J's JᵀJ
  MatX prior_J;  ///< the prior Jacobian prior_H was formed from (empty: none yet)
  VecX prior_b;
  double prior_cost = 0;
  std::vector<int> slot_offsets;  ///< the reduced system's pose slots
  ReductionPlan reduction;
  StreamingReduction<Scalar> pass;  ///< every landmark pass's chunks, and the sum into H beside them
  MatX H;
  VecX b;
  MatX H_next;  ///< the landmark part of the next iteration's H, summed in an update pass
  VecX b_next;
  MatX H_damped;
  VecX delta;
  VecX H_delta;
  Eigen::LDLT<MatX> ldlt;
};

/// Forms the window prior's JᵀJ into the workspace unless it holds it for this very Jacobian
/// already (compared entry by entry): it changes only when a frame is marginalised, so the
/// estimator forms it right after the marginalisation, beside other work, and optimize_window()
/// finds it there (the same bits as forming it in place).
template <typename Scalar>
void prepare_prior_hessian(const SlidingWindow<Scalar>& window, OptimizerWorkspace<Scalar>& workspace);

/// Makes `hessian`, the JᵀJ of window.prior.J formed elsewhere by the same product (PendingPrior's
/// task), the workspace's, so that prepare_prior_hessian() finds it there.
template <typename Scalar>
void adopt_prior_hessian(const SlidingWindow<Scalar>& window, OptimizerWorkspace<Scalar>& workspace,
                         Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>&& hessian);

template <typename Scalar>
OptimizeStats optimize_window(SlidingWindow<Scalar>& window, const BackendConfig& config,
                              OptimizerWorkspace<Scalar>& workspace);

/// The same with buffers of its own (tests, one-off calls).
template <typename Scalar>
OptimizeStats optimize_window(SlidingWindow<Scalar>& window, const BackendConfig& config);

}  // namespace vkvio::backend
