// SPDX-License-Identifier: BSD-3-Clause
// The landmark blocks' share of the reduced (pose-only) normal equations, summed in parallel
// without giving up bit-identical results: each task owns one 6×6 block of H (and, on the
// diagonal, 6 entries of b) and adds the blocks touching it in block order, so every entry is the
// same floating-point sum as in the serial loop over blocks, for any thread count.
#pragma once

#include <Eigen/Core>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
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

/// add_blocks_to_reduced_system() run inside the parallel pass that makes the blocks, so that a
/// landmark pass and its reduction are one parallel region (one fork/join per LM iteration less:
/// at 16 threads each region's start and tail were serial wall time). The pass makes the blocks in
/// chunks of kChunkSize, claimed in ascending order (claim_chunk()), marks each one done
/// (chunk_done()), and a thread that finds no chunk left runs pair tasks (reduce()). A pair task
/// adds the blocks touching its 6×6 block of H in block order, as the serial loop does, waiting at
/// a chunk another thread is still making: the same bits for any thread count. Kept by the caller
/// so that its buffers keep their capacity.
template <typename Scalar>
class StreamingReduction {
 public:
  using MatX = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using VecX = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  static constexpr std::size_t kChunkSize = 4;  ///< landmarks per chunk (as the landmark passes' grain)

  /// Before the region: the pass makes `num_blocks` blocks; with a `plan` (reset for them, and
  /// every block recorded in it before its chunk is done) they are summed into H and b, which
  /// must be sized and exactly symmetric (e.g. zero). Without one, reduce() does nothing.
  void begin(std::size_t num_blocks, const std::vector<LandmarkBlock<Scalar>>* blocks, ReductionPlan* plan, MatX* H,
             VecX* b);
  /// The next chunk's blocks [*first, *last), or false when every chunk is claimed.
  bool claim_chunk(std::size_t* first, std::size_t* last);
  /// The chunk that starts at `first` is made and recorded.
  void chunk_done(std::size_t first);
  /// A chunk's maker failed: the pair tasks stop (the error travels with the maker's task).
  void abort();
  /// Runs pair tasks until none is left; call once claim_chunk() has returned false.
  void reduce();

 private:
  [[nodiscard]] bool wait_for_chunk(std::size_t chunk) const;  ///< false: aborted
  bool reduce_pair(std::size_t pair);                          ///< false: aborted

  const std::vector<LandmarkBlock<Scalar>>* blocks_ = nullptr;
  ReductionPlan* plan_ = nullptr;
  MatX* H_ = nullptr;
  VecX* b_ = nullptr;
  std::size_t num_blocks_ = 0;
  std::size_t num_chunks_ = 0;
  std::unique_ptr<std::atomic<std::uint8_t>[]> chunk_ready_;
  std::size_t chunk_capacity_ = 0;
  std::atomic<std::size_t> next_chunk_{0};
  std::atomic<std::size_t> next_pair_{0};
  std::atomic<bool> aborted_{false};
};

/// Runs `body` once on each of the arena's threads that joins within the region (at most
/// max_concurrency times, at least once on the caller): the frame of a pass whose work is
/// claimed from shared counters, such as a StreamingReduction's chunks.
void run_on_arena_threads(const std::function<void()>& body);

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
