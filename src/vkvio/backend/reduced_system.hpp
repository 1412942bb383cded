// SPDX-License-Identifier: BSD-3-Clause
// The landmark blocks' share of the reduced (pose-only) normal equations, summed in parallel
// without giving up bit-identical results: each task owns one 6×6 block of H (and, on the
// diagonal, 6 entries of b) and adds the blocks touching it in block order, so every entry is the
// same floating-point sum as in the serial loop over blocks, for any thread count.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "vkvio/backend/landmark_block.hpp"

namespace vkvio::backend {

/// H += Σ blocks, b += Σ blocks (LandmarkBlock::add_to_reduced_system in block order). H must be
/// exactly symmetric on entry (e.g. zero): the upper block triangle is summed and mirrored.
template <typename Scalar>
void add_blocks_to_reduced_system(const std::vector<LandmarkBlock<Scalar>>& blocks,
                                  Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& H,
                                  Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& b);

}  // namespace vkvio::backend
