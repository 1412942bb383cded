// SPDX-License-Identifier: BSD-3-Clause
// Linearises the landmarks of a window into QR-eliminated landmark blocks and
// evaluates the robust reprojection cost. Landmarks are independent, so both run in parallel
// with results kept in landmark order (deterministic sums).
#pragma once

#include <vector>

#include "vkvio/backend/landmark_block.hpp"
#include "vkvio/backend/reduced_system.hpp"
#include "vkvio/backend/sliding_window.hpp"

namespace vkvio::backend {

/// Builds and eliminates one block per landmark id (blocks_out[i] for ids[i]). Observations in
/// frames outside `order` are skipped; a landmark whose host is outside gets an empty block.
/// Returns the robust cost Σ ½(2 − w) w |r|²/σ² at the current estimate. With a `plan` (reset
/// for ids.size() blocks), every block is recorded in it as it is made; with a `pass` (begun for
/// ids.size() blocks over blocks_out, with that plan), the blocks are also summed into its reduced
/// system in the same parallel region.
template <typename Scalar>
double linearize_landmarks(const SlidingWindow<Scalar>& window, const VariableOrder& order,
                           const std::vector<KeypointId>& ids, std::vector<LandmarkBlock<Scalar>>& blocks_out,
                           ReductionPlan* plan = nullptr, StreamingReduction<Scalar>* pass = nullptr);

/// Robust reprojection cost of every landmark at the current estimate.
template <typename Scalar>
double vision_cost(const SlidingWindow<Scalar>& window);

/// The landmark half of an LM step and the vision cost after it, in one parallel pass: for every
/// i, saves landmarks[i]'s (u, ρ) into saved[i], moves it by blocks[i]'s back-substitution of the
/// pose increment `delta` (q1_decrease[i]: that block's model decrease beyond the reduced part),
/// then evaluates its cost. The window's poses must already carry the step. `landmarks` must be
/// every landmark of the window in database order: the result is then bit-identical to
/// vision_cost() after the same update.
///
/// With `next`, the same pass also linearises every landmark again at its new value, as
/// linearize_landmarks(window, *next->order, ids, *next->blocks, next->plan) would right after
/// it (ids: the landmarks' ids), with landmark i's cost into (*next->costs)[i]: the next LM
/// iteration's landmark blocks, made without a pass of their own, in case the step is accepted.
/// `pass` is begun for landmarks.size() blocks: with `next`, over *next->blocks and next->plan,
/// so that the same region also sums them into the next iteration's reduced system; without,
/// with no plan.
template <typename Scalar>
struct NextLinearization {
  const VariableOrder* order = nullptr;
  std::vector<LandmarkBlock<Scalar>>* blocks = nullptr;
  std::vector<double>* costs = nullptr;
  ReductionPlan* plan = nullptr;  ///< reset for the landmarks' count
};

template <typename Scalar>
double update_landmarks_and_cost(const SlidingWindow<Scalar>& window, const std::vector<Landmark<Scalar>*>& landmarks,
                                 const std::vector<LandmarkBlock<Scalar>>& blocks,
                                 const Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& delta,
                                 std::vector<Scalar>& q1_decrease, std::vector<Eigen::Matrix<Scalar, 3, 1>>& saved,
                                 std::vector<double>& costs, StreamingReduction<Scalar>& pass,
                                 const NextLinearization<Scalar>* next = nullptr);

}  // namespace vkvio::backend
