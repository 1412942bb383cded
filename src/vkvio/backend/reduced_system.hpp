// SPDX-License-Identifier: BSD-3-Clause
// The landmark blocks' share of the reduced (pose-only) normal equations, summed in parallel
// without giving up bit-identical results: each task owns one 6×6 block of H (and, on the
// diagonal, 6 entries of b) and adds the blocks touching it in block order, so every entry is the
// same floating-point sum as in the serial loop over blocks, for any thread count.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <utility>
#include <vector>

#include "vkvio/backend/landmark_block.hpp"

namespace vkvio::backend {

/// Which blocks write which pose slot: rebuilt by every call, kept by the caller so that its
/// buffers keep their capacity (a frame's reductions then allocate nothing).
struct ReductionPlan {
  struct SlotRef {
    int block;
    int local_slot;
  };
  std::vector<int> slot_of_offset;            ///< global offset → slot, or −1
  std::vector<int> slot_offsets;              ///< slot → global offset
  std::vector<std::vector<SlotRef>> writers;  ///< per slot, (block, local slot) in block order
  std::vector<std::pair<int, int>> pairs;     ///< slot pairs (a, c) with offset(a) ≤ offset(c)
  std::size_t num_slots = 0;
};

/// H += Σ blocks, b += Σ blocks (LandmarkBlock::add_to_reduced_system in block order). H must be
/// exactly symmetric on entry (e.g. zero): the upper block triangle is summed and mirrored.
template <typename Scalar>
void add_blocks_to_reduced_system(const std::vector<LandmarkBlock<Scalar>>& blocks,
                                  Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& H,
                                  Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& b, ReductionPlan& plan);

/// The same with a plan of its own.
template <typename Scalar>
void add_blocks_to_reduced_system(const std::vector<LandmarkBlock<Scalar>>& blocks,
                                  Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& H,
                                  Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& b);

}  // namespace vkvio::backend
