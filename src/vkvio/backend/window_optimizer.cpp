// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/backend/window_optimizer.hpp"

#include <tbb/global_control.h>
#include <tbb/task_arena.h>
#include <tbb/task_group.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "vkvio/backend/reduced_system.hpp"
#include "vkvio/backend/vision_linearizer.hpp"
#include "vkvio/core/error.hpp"
#include "vkvio/core/time.hpp"

namespace vkvio::backend {
namespace {

/// Threads from which an update pass also makes the next iteration's landmark blocks.
constexpr std::size_t kRelinearizeInUpdateMinThreads = 4;

template <typename Scalar>
using MatX = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
template <typename Scalar>
using VecX = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;

/// Accumulated increments of the prior's variables, in the prior's column order.
template <typename Scalar>
VecX<Scalar> prior_delta(const SlidingWindow<Scalar>& window) {
  VecX<Scalar> delta(window.prior_dim());
  int offset = 0;
  for (const auto& [t_ns, pose] : window.frame_poses) {
    delta.template segment<6>(offset) = pose.delta;
    offset += 6;
  }
  delta.template segment<15>(offset) = window.frame_states.begin()->second.delta;
  return delta;
}

template <typename Scalar>
double imu_cost(const SlidingWindow<Scalar>& window) {
  double cost = 0;
  for (auto it = window.frame_states.begin(); it != window.frame_states.end(); ++it) {
    const auto next = std::next(it);
    if (next == window.frame_states.end()) break;
    const ImuFactor& f = window.imu_factors.at(it->first);
    cost += imu_block_cost(f.preint, f.sqrt_info, it->second, next->second, window.gravity_world, window.bias_walk);
  }
  return cost;
}

/// The IMU factors' and the prior's normal-equation terms and costs at the current estimate
/// (each product evaluated exactly as when added into H directly). The prior's JᵀJ does not move
/// with the estimate: see prepare_prior_hessian().
template <typename Scalar>
void linearize_dense_terms(const SlidingWindow<Scalar>& window, const VariableOrder& order,
                           OptimizerWorkspace<Scalar>& ws) {
  ws.imu_offsets.clear();
  ws.imu_costs.clear();
  std::size_t i = 0;
  for (auto s = window.frame_states.begin(); s != window.frame_states.end(); ++s, ++i) {
    const auto next = std::next(s);
    if (next == window.frame_states.end()) break;
    const ImuFactor& f = window.imu_factors.at(s->first);
    const ImuBlockLinearization<Scalar> imu =
        linearize_imu_block(f.preint, f.sqrt_info, s->second, next->second, window.gravity_world, window.bias_walk);
    ws.imu_offsets.emplace_back(order.slots.at(s->first).offset, order.slots.at(next->first).offset);
    if (ws.imu_H.size() <= i) {
      ws.imu_H.resize(i + 1);
      ws.imu_b.resize(i + 1);
    }
    ws.imu_H[i] = imu.J.transpose() * imu.J;
    ws.imu_b[i] = imu.J.transpose() * imu.r;
    ws.imu_costs.push_back(0.5 * double(imu.r.squaredNorm()));
  }
  const VecX<Scalar> r_prior = prior_residual(window);
  prepare_prior_hessian(window, ws);
  ws.prior_b = window.prior.J.transpose() * r_prior;
  ws.prior_cost = 0.5 * double(r_prior.squaredNorm());
}

}  // namespace

template <typename Scalar>
void prepare_prior_hessian(const SlidingWindow<Scalar>& window, OptimizerWorkspace<Scalar>& ws) {
  const MatX<Scalar>& J = window.prior.J;
  if (ws.prior_J.rows() == J.rows() && ws.prior_J.cols() == J.cols() && J.size() > 0 &&
      std::memcmp(ws.prior_J.data(), J.data(), sizeof(Scalar) * static_cast<std::size_t>(J.size())) == 0) {
    return;
  }
  ws.prior_H.noalias() = J.transpose() * J;
  ws.prior_J = J;
}

template <typename Scalar>
void adopt_prior_hessian(const SlidingWindow<Scalar>& window, OptimizerWorkspace<Scalar>& ws, MatX<Scalar>&& hessian) {
  const MatX<Scalar>& J = window.prior.J;
  VKVIO_ENSURE(hessian.rows() == J.cols() && hessian.cols() == J.cols(), "prior JᵀJ is {}×{}, the prior has {} columns",
               hessian.rows(), hessian.cols(), J.cols());
  ws.prior_H = std::move(hessian);
  ws.prior_J = J;
}

template <typename Scalar>
VecX<Scalar> prior_residual(const SlidingWindow<Scalar>& window) {
  return window.prior.J * prior_delta(window) + window.prior.r;
}

template <typename Scalar>
double window_cost(const SlidingWindow<Scalar>& window) {
  return vision_cost(window) + imu_cost(window) + 0.5 * double(prior_residual(window).squaredNorm());
}

template <typename Scalar>
OptimizeStats optimize_window(SlidingWindow<Scalar>& window, const BackendConfig& config,
                              OptimizerWorkspace<Scalar>& ws) {
  OptimizeStats stats;
  Stopwatch phase;
  const VariableOrder order = make_variable_order(window);
  const int n = order.total;
  VKVIO_ENSURE(window.prior.J.cols() == window.prior_dim(), "prior has {} columns, window expects {}",
               window.prior.J.cols(), window.prior_dim());

  ws.ids.clear();
  ws.landmarks.clear();  // landmarks[i] is ids[i]; the map does not change here
  for (auto& [id, lm] : window.landmarks.landmarks()) {
    ws.ids.push_back(id);
    ws.landmarks.push_back(&lm);
  }
  // The reduction's pose slots: every frame's 6 pose columns (a state's first 6 of 15).
  ws.slot_offsets.clear();
  for (const auto& [t_ns, slot] : order.slots) ws.slot_offsets.push_back(slot.offset);
  std::sort(ws.slot_offsets.begin(), ws.slot_offsets.end());
  std::vector<LandmarkBlock<Scalar>>& blocks = ws.blocks;
  MatX<Scalar>& H = ws.H;
  VecX<Scalar>& b = ws.b;
  VecX<Scalar>& delta = ws.delta;
  stats.backup_ms += phase.elapsed_ms();

  double lambda = config.lm_lambda_initial;
  double nu = 2.0;
  int it = 0;
  bool terminated = false;
  bool first = true;
  // With kRelinearizeInUpdateMinThreads threads or more, an LM step that may be followed by
  // another linearises the landmarks again in its own update pass, into next_blocks (the IMU
  // factors and prior beside it): one parallel pass less per iteration, whose start and tail were
  // serial wall time at 16 threads. Used when the step is accepted, dropped when not (12 % of the
  // steps on V1_01: +7 % CPU, which fewer threads would not earn back). The same bits either way.
  const bool relinearize_in_update =
      std::min<std::size_t>(static_cast<std::size_t>(tbb::this_task_arena::max_concurrency()),
                            tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism)) >=
      kRelinearizeInUpdateMinThreads;
  bool have_next = false;  // next_blocks, next_costs and the dense terms are at the current estimate

  while (it <= config.max_iterations && !terminated) {
    // Linearise at the current estimate: the IMU factors and the prior (a few dense products,
    // serial) as one task beside the landmarks' parallel pass; both only read the window.
    phase.reset();
    double f_before = 0;
    if (have_next) {
      // The update pass made the blocks and summed them into H_next and b_next.
      std::swap(blocks, ws.next_blocks);
      H.swap(ws.H_next);
      b.swap(ws.b_next);
      for (const double c : ws.next_costs) f_before += c;  // linearize_landmarks()'s sum
      have_next = false;
    } else {
      H.setZero(n, n);
      b.setZero(n);
      stats.reduce_ms += phase.elapsed_ms();
      phase.reset();
      tbb::task_group dense_task;
      dense_task.run([&] { linearize_dense_terms(window, order, ws); });
      ws.reduction.reset(ws.slot_offsets, n, ws.ids.size());
      blocks.resize(ws.ids.size());
      ws.pass.begin(ws.ids.size(), &blocks, &ws.reduction, &H, &b);
      f_before = linearize_landmarks(window, order, ws.ids, blocks, &ws.reduction, &ws.pass);
      dense_task.wait();
    }
    stats.linearize_ms += phase.elapsed_ms();
    phase.reset();
    // Added in the serial order: landmark blocks, IMU factors oldest first, the prior.
    for (std::size_t i = 0; i < ws.imu_offsets.size(); ++i) {
      const auto [o0, o1] = ws.imu_offsets[i];
      const Eigen::Matrix<Scalar, 30, 30>& H_local = ws.imu_H[i];
      const Eigen::Matrix<Scalar, 30, 1>& b_local = ws.imu_b[i];
      H.template block<15, 15>(o0, o0) += H_local.template block<15, 15>(0, 0);
      H.template block<15, 15>(o0, o1) += H_local.template block<15, 15>(0, 15);
      H.template block<15, 15>(o1, o0) += H_local.template block<15, 15>(15, 0);
      H.template block<15, 15>(o1, o1) += H_local.template block<15, 15>(15, 15);
      b.template segment<15>(o0) += b_local.template head<15>();
      b.template segment<15>(o1) += b_local.template tail<15>();
      f_before += ws.imu_costs[i];
    }
    {
      const int np = window.prior_dim();
      H.topLeftCorner(np, np) += ws.prior_H;
      b.head(np) += ws.prior_b;
      f_before += ws.prior_cost;
    }
    stats.reduce_dense_ms += phase.elapsed_ms();
    if (first) {
      stats.initial_cost = f_before;
      first = false;
    }
    stats.final_cost = f_before;

    // Damped solves on this linearisation until a step is accepted.
    while (it <= config.max_iterations && !terminated) {
      phase.reset();
      // The estimate's copy (to restore a rejected step) only reads the window, which the solve
      // does not touch: a task beside it (node-reusing copies: no allocation once warm).
      tbb::task_group backup_task;
      backup_task.run([&] {
        ws.saved_poses = window.frame_poses;
        ws.saved_states = window.frame_states;
      });
      bool solved = false;
      for (int attempt = 0; attempt < 3 && !solved; ++attempt) {
        ws.H_damped = H;
        for (int i = 0; i < n; ++i) {
          ws.H_damped(i, i) += static_cast<Scalar>(std::max(lambda * double(H(i, i)), config.lm_lambda_min));
        }
        ws.ldlt.compute(ws.H_damped);
        delta = ws.ldlt.solve(b);
        delta = -delta;
        solved = delta.allFinite();
        if (!solved) {
          lambda *= nu;
          nu *= 2;
        }
      }
      stats.solve_ms += phase.elapsed_ms();
      phase.reset();
      backup_task.wait();
      if (!solved) throw Error("backend: the reduced system has no finite solution (numerical failure)");
      for (auto& [t_ns, pose] : window.frame_poses) {
        pose.apply_increment(delta.template segment<6>(order.slots.at(t_ns).offset));
      }
      for (auto& [t_ns, state] : window.frame_states) {
        state.apply_increment(delta.template segment<15>(order.slots.at(t_ns).offset));
      }
      stats.backup_ms += phase.elapsed_ms();
      phase.reset();
      // Landmarks are independent: back-substitution and their cost at the new estimate in one
      // pass; the decreases and costs are summed afterwards in landmark order. Beside it, as a
      // task, what reads only the poses and states: the reduced model's decrease (undamped
      // Gauss-Newton) and the IMU and prior costs at the new estimate.
      const double max_inc = delta.size() > 0 ? double(delta.cwiseAbs().maxCoeff()) : 0.0;
      // An accepted step is followed by a linearisation unless it is the last iteration or too
      // small (the termination test below); the cost test there ends a run too, rarely.
      const bool next_pass = relinearize_in_update && it + 1 <= config.max_iterations && !(max_inc < 1e-4);
      NextLinearization<Scalar> next{&order, &ws.next_blocks, &ws.next_costs, &ws.reduction};
      if (next_pass) {
        // Into H_next: H stays this linearisation's for a rejected step's next solve.
        ws.reduction.reset(ws.slot_offsets, n, ws.ids.size());
        ws.H_next.setZero(n, n);
        ws.b_next.setZero(n);
        ws.next_blocks.resize(ws.ids.size());
        ws.pass.begin(ws.ids.size(), &ws.next_blocks, &ws.reduction, &ws.H_next, &ws.b_next);
      } else {
        ws.pass.begin(ws.ids.size(), nullptr, nullptr, nullptr, nullptr);
      }
      double l_diff = 0;
      double f_imu = 0;
      double f_prior = 0;
      tbb::task_group dense_cost_task;
      dense_cost_task.run([&] {
        ws.H_delta.noalias() = H * delta;
        l_diff = -double(delta.dot(b) + Scalar(0.5) * delta.dot(ws.H_delta));
        f_imu = imu_cost(window);
        f_prior = 0.5 * double(prior_residual(window).squaredNorm());
        if (next_pass) linearize_dense_terms(window, order, ws);
      });
      const double f_vision =
          update_landmarks_and_cost(window, ws.landmarks, blocks, delta, ws.q1_decrease, ws.saved_landmarks,
                                    ws.landmark_costs, ws.pass, next_pass ? &next : nullptr);
      stats.update_ms += phase.elapsed_ms();
      phase.reset();
      dense_cost_task.wait();
      for (const Scalar q : ws.q1_decrease) l_diff += double(q);
      const double f_after = f_vision + f_imu + f_prior;
      stats.cost_ms += phase.elapsed_ms();
      phase.reset();
      const double f_diff = f_before - f_after;
      const double step_quality = f_diff / l_diff;
      ++it;
      ++stats.iterations;

      if (l_diff > 0 && step_quality > 0) {
        lambda *= std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * step_quality - 1.0, 3));
        lambda = std::max(config.lm_lambda_min, lambda);
        nu = 2.0;
        stats.final_cost = f_after;
        if ((f_diff > 0 && f_diff < 1e-6) || max_inc < 1e-4) terminated = true;
        have_next = next_pass;
        break;  // relinearise
      }
      window.frame_poses = ws.saved_poses;
      window.frame_states = ws.saved_states;
      for (std::size_t i = 0; i < ws.landmarks.size(); ++i) {
        ws.landmarks[i]->u = ws.saved_landmarks[i].template head<2>();
        ws.landmarks[i]->inverse_distance = ws.saved_landmarks[i](2);
      }
      stats.backup_ms += phase.elapsed_ms();
      lambda *= nu;
      nu *= 2;
      if (lambda > config.lm_lambda_max) terminated = true;
    }
  }
  return stats;
}

template <typename Scalar>
OptimizeStats optimize_window(SlidingWindow<Scalar>& window, const BackendConfig& config) {
  OptimizerWorkspace<Scalar> workspace;
  return optimize_window(window, config, workspace);
}

template double window_cost(const SlidingWindow<float>&);
template double window_cost(const SlidingWindow<double>&);
template void prepare_prior_hessian(const SlidingWindow<float>&, OptimizerWorkspace<float>&);
template void prepare_prior_hessian(const SlidingWindow<double>&, OptimizerWorkspace<double>&);
template void adopt_prior_hessian(const SlidingWindow<float>&, OptimizerWorkspace<float>&, MatX<float>&&);
template void adopt_prior_hessian(const SlidingWindow<double>&, OptimizerWorkspace<double>&, MatX<double>&&);
template VecX<float> prior_residual(const SlidingWindow<float>&);
template VecX<double> prior_residual(const SlidingWindow<double>&);
template OptimizeStats optimize_window(SlidingWindow<float>&, const BackendConfig&, OptimizerWorkspace<float>&);
template OptimizeStats optimize_window(SlidingWindow<double>&, const BackendConfig&, OptimizerWorkspace<double>&);
template OptimizeStats optimize_window(SlidingWindow<float>&, const BackendConfig&);
template OptimizeStats optimize_window(SlidingWindow<double>&, const BackendConfig&);

}  // namespace vkvio::backend
