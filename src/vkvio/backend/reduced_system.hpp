// SPDX-License-Identifier: BSD-3-Clause
// The landmark blocks' share of the reduced (pose-only) normal equations, summed in parallel
// without giving up bit-identical results: each task owns one 6×6 block of H (and, on the
// diagonal, 6 entries of b) and adds the blocks touching it in block order, so every entry is the
// same floating-point sum as in the serial loop over blocks, for any thread count.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <utility>
#include <vector>

#include "vkvio/backend/landmark_block.hpp"

namespace vkvio::backend {

/// The landmark blocks' contributions to the reduced system, recorded where the blocks are made
/// (in the landmarks' parallel linearisation): for every block, which pose slots it touches, and
/// a copy of each of its 6×6 blocks of H's upper block triangle (and 6 entries of b), stored by
/// pair of slots and then by block. The reduction's task for one pair of slots then reads one
/// contiguous run of small blocks instead of a few scattered columns of every landmark block, and
/// nothing walks all the blocks on one thread (at 16 threads such a walk was mostly cache misses
/// on other cores' blocks). Kept by the caller so that its buffers keep their capacity.
class ReductionPlan {
 public:
  /// The system's pose slots: the global offsets of 6 pose columns, ascending, in a `rows`-row
  /// system; forgets the recorded blocks and makes room for `num_blocks` of scalar type Scalar.
  template <typename Scalar>
  void reset(const std::vector<int>& slot_offsets, int rows, std::size_t num_blocks) {
    reset_slots(slot_offsets, rows, num_blocks);
    // Grown, never shrunk: a frame's resets allocate nothing once warm.
    if (hessians<Scalar>().size() < pairs_.size() * num_blocks) hessians<Scalar>().resize(pairs_.size() * num_blocks);
    if (gradients<Scalar>().size() < num_slots() * num_blocks) gradients<Scalar>().resize(num_slots() * num_blocks);
  }
  /// Records block i (what LandmarkBlock::add_to_reduced_system() would add). Distinct i may be
  /// recorded concurrently.
  template <typename Scalar>
  void record(std::size_t i, const LandmarkBlock<Scalar>& block);

  [[nodiscard]] std::size_t num_slots() const { return slot_offsets_.size(); }
  [[nodiscard]] std::size_t num_blocks() const { return num_blocks_; }
  [[nodiscard]] int slot_offset(std::size_t slot) const { return slot_offsets_[slot]; }
  /// Whether block i touches global slot s (false for every slot of a block that adds nothing).
  [[nodiscard]] bool touches(std::size_t i, std::size_t s) const { return local_[i * num_slots() + s] >= 0; }
  /// Slot pairs (a, c) with offset(a) ≤ offset(c): the tasks of the reduction.
  [[nodiscard]] const std::vector<std::pair<int, int>>& pairs() const { return pairs_; }
  /// Block i's recorded contribution to pair `pair`'s 6×6 block of H / to slot s's 6 entries of b
  /// (meaningful where it touches both slots / slot s).
  template <typename Scalar>
  [[nodiscard]] const Eigen::Matrix<Scalar, 6, 6>& hessian(std::size_t pair, std::size_t i) const {
    return hessians<Scalar>()[pair * num_blocks_ + i];
  }
  template <typename Scalar>
  [[nodiscard]] const Eigen::Matrix<Scalar, 6, 1>& gradient(std::size_t s, std::size_t i) const {
    return gradients<Scalar>()[s * num_blocks_ + i];
  }

 private:
  void reset_slots(const std::vector<int>& slot_offsets, int rows, std::size_t num_blocks);
  /// Position of pair (a, c), a ≤ c, in pairs().
  [[nodiscard]] std::size_t pair_index(std::size_t a, std::size_t c) const {
    return a * (2 * num_slots() - a + 1) / 2 + (c - a);
  }
  template <typename Scalar>
  [[nodiscard]] auto& hessians() {
    if constexpr (std::is_same_v<Scalar, float>)
      return hessians_f_;
    else
      return hessians_d_;
  }
  template <typename Scalar>
  [[nodiscard]] auto& gradients() {
    if constexpr (std::is_same_v<Scalar, float>)
      return gradients_f_;
    else
      return gradients_d_;
  }
  template <typename Scalar>
  [[nodiscard]] const auto& hessians() const {
    if constexpr (std::is_same_v<Scalar, float>)
      return hessians_f_;
    else
      return hessians_d_;
  }
  template <typename Scalar>
  [[nodiscard]] const auto& gradients() const {
    if constexpr (std::is_same_v<Scalar, float>)
      return gradients_f_;
    else
      return gradients_d_;
  }

  std::vector<int> slot_offsets_;
  std::vector<int> slot_of_offset_;  ///< global offset → slot, or −1
  std::vector<std::int16_t> local_;  ///< num_blocks × num_slots: local slot, or −1
  std::vector<std::pair<int, int>> pairs_;
  std::size_t num_blocks_ = 0;
  // pairs × num_blocks and slots × num_blocks; one pair for each scalar type, the other stays empty.
  std::vector<Eigen::Matrix<float, 6, 6>> hessians_f_;
  std::vector<Eigen::Matrix<float, 6, 1>> gradients_f_;
  std::vector<Eigen::Matrix<double, 6, 6>> hessians_d_;
  std::vector<Eigen::Matrix<double, 6, 1>> gradients_d_;
};

/// H += Σ blocks, b += Σ blocks (LandmarkBlock::add_to_reduced_system in block order), with every
/// block recorded in `plan`. H must be exactly symmetric on entry (e.g. zero): the upper block
/// triangle is summed and mirrored.
template <typename Scalar>
void add_blocks_to_reduced_system(const std::vector<LandmarkBlock<Scalar>>& blocks, const ReductionPlan& plan,
                                  Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& H,
                                  Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& b);

/// The same with a plan of its own over the offsets the blocks use.
template <typename Scalar>
void add_blocks_to_reduced_system(const std::vector<LandmarkBlock<Scalar>>& blocks,
                                  Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& H,
                                  Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& b);

}  // namespace vkvio::backend
