// SPDX-License-Identifier: BSD-3-Clause
// The landmark blocks' share of the reduced (pose-only) normal equations, summed in parallel
// without giving up bit-identical results: each task owns one 6×6 block of H (and, on the
// diagonal, 6 entries of b) and adds the blocks touching it in block order, so every entry is the
// same floating-point sum as in the serial loop over blocks, for any thread count.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "vkvio/backend/landmark_block.hpp"

namespace vkvio::backend {

/// Which pose slots of the reduced system each landmark block touches, as one small row per block.
/// The rows are recorded where the blocks are made (in the landmarks' parallel linearisation), so
/// the reduction's tasks read this table instead of every block, and nothing walks all the blocks
/// on one thread (at 16 threads such a walk was mostly cache misses on other cores' blocks).
/// Kept by the caller so that its buffers keep their capacity.
class ReductionPlan {
 public:
  /// The system's pose slots: the global offsets of 6 pose columns, ascending, in a `rows`-row
  /// system; forgets the recorded blocks and makes room for `num_blocks`.
  void reset(const std::vector<int>& slot_offsets, int rows, std::size_t num_blocks);
  /// Records block i's slots. Distinct i may be recorded concurrently.
  template <typename Scalar>
  void record(std::size_t i, const LandmarkBlock<Scalar>& block);

  [[nodiscard]] std::size_t num_slots() const { return slot_offsets_.size(); }
  [[nodiscard]] std::size_t num_blocks() const { return num_blocks_; }
  [[nodiscard]] int slot_offset(std::size_t slot) const { return slot_offsets_[slot]; }
  /// Block i's local slot of global slot s, or −1 (also for every slot of a block that adds nothing).
  [[nodiscard]] int local_slot(std::size_t i, std::size_t s) const { return local_[i * num_slots() + s]; }
  /// Slot pairs (a, c) with offset(a) ≤ offset(c): the tasks of the reduction.
  [[nodiscard]] const std::vector<std::pair<int, int>>& pairs() const { return pairs_; }
  /// After every block is recorded: lists, per slot, the blocks touching it in block order (one
  /// pass over the table, not over the blocks), so that each pair's task visits only those.
  void collect_writers();
  /// Slot s's (block, local slot) in block order, as collect_writers() left them.
  [[nodiscard]] const std::vector<std::pair<int, int>>& writers(std::size_t s) const { return writers_[s]; }

 private:
  std::vector<int> slot_offsets_;
  std::vector<int> slot_of_offset_;  ///< global offset → slot, or −1
  std::vector<std::int16_t> local_;  ///< num_blocks × num_slots
  std::vector<std::pair<int, int>> pairs_;
  std::vector<std::vector<std::pair<int, int>>> writers_;
  std::size_t num_blocks_ = 0;
};

/// H += Σ blocks, b += Σ blocks (LandmarkBlock::add_to_reduced_system in block order), with every
/// block recorded in `plan`. H must be exactly symmetric on entry (e.g. zero): the upper block
/// triangle is summed and mirrored.
template <typename Scalar>
void add_blocks_to_reduced_system(const std::vector<LandmarkBlock<Scalar>>& blocks, ReductionPlan& plan,
                                  Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& H,
                                  Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& b);

/// The same with a plan of its own over the offsets the blocks use.
template <typename Scalar>
void add_blocks_to_reduced_system(const std::vector<LandmarkBlock<Scalar>>& blocks,
                                  Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& H,
                                  Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& b);

}  // namespace vkvio::backend
