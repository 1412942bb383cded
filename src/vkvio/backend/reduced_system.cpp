// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/backend/reduced_system.hpp"

#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <limits>
#include <thread>

#include "vkvio/core/error.hpp"

namespace vkvio::backend {

void ReductionPlan::reset(const std::vector<int>& slot_offsets, int rows, std::size_t num_blocks) {
  slot_offsets_.assign(slot_offsets.begin(), slot_offsets.end());
  slot_of_offset_.assign(static_cast<std::size_t>(std::max(rows, 0)), -1);
  for (std::size_t s = 0; s < slot_offsets_.size(); ++s) {
    const int offset = slot_offsets_[s];
    VKVIO_ENSURE(offset >= 0 && offset + 6 <= rows, "pose slot offset {} outside the {}-row system", offset, rows);
    VKVIO_ENSURE(s == 0 || offset >= slot_offsets_[s - 1] + 6, "pose slot offsets {} and {} overlap or descend",
                 slot_offsets_[s == 0 ? 0 : s - 1], offset);
    slot_of_offset_[static_cast<std::size_t>(offset)] = static_cast<int>(s);
  }
  num_blocks_ = num_blocks;
  local_.assign(num_blocks * slot_offsets_.size(), std::int16_t{-1});
  pairs_.clear();
  for (std::size_t a = 0; a < slot_offsets_.size(); ++a) {
    for (std::size_t c = a; c < slot_offsets_.size(); ++c)
      pairs_.emplace_back(static_cast<int>(a), static_cast<int>(c));
  }
}

template <typename Scalar>
void ReductionPlan::record(std::size_t i, const LandmarkBlock<Scalar>& block) {
  std::int16_t* row = local_.data() + i * num_slots();
  std::fill(row, row + num_slots(), std::int16_t{-1});
  if (!block.contributes_to_reduced_system()) return;
  const std::vector<int>& offsets = block.pose_offsets();
  VKVIO_ENSURE(offsets.size() <= std::size_t{std::numeric_limits<std::int16_t>::max()}, "block has {} pose slots",
               offsets.size());
  for (std::size_t l = 0; l < offsets.size(); ++l) {
    const int offset = offsets[l];
    const int s = offset >= 0 && static_cast<std::size_t>(offset) < slot_of_offset_.size()
                      ? slot_of_offset_[static_cast<std::size_t>(offset)]
                      : -1;
    VKVIO_ENSURE(s >= 0, "landmark block {}: pose offset {} is not a slot of the reduced system", i, offset);
    row[s] = static_cast<std::int16_t>(l);
  }
}

void ReductionPlan::collect_writers() {
  if (writers_.size() < num_slots()) writers_.resize(num_slots());
  for (auto& w : writers_) w.clear();  // keeps the capacity
  for (std::size_t i = 0; i < num_blocks_; ++i) {
    const std::int16_t* row = local_.data() + i * num_slots();
    for (std::size_t s = 0; s < num_slots(); ++s) {
      if (row[s] >= 0) writers_[s].emplace_back(static_cast<int>(i), row[s]);
    }
  }
}

template <typename Scalar>
void add_blocks_to_reduced_system(const std::vector<LandmarkBlock<Scalar>>& blocks, ReductionPlan& plan,
                                  Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& H,
                                  Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& b) {
  VKVIO_ENSURE(plan.num_blocks() == blocks.size(), "reduction plan for {} blocks, given {}", plan.num_blocks(),
               blocks.size());
  plan.collect_writers();
  const std::vector<std::pair<int, int>>& pairs = plan.pairs();
  // One task per 6×6 block of H's upper block triangle (a window of ~10 slots gives ~55): the
  // rows of one slot alone would leave most threads idle behind the newest frames' slots, which
  // every landmark touches. Each task adds its blocks in block order: bit-identical sums.
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, pairs.size(), 1), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t p = r.begin(); p != r.end(); ++p) {
      const auto a = static_cast<std::size_t>(pairs[p].first);
      const auto c = static_cast<std::size_t>(pairs[p].second);
      const int oa = plan.slot_offset(a);
      const int oc = plan.slot_offset(c);
      // Summed in registers and stored once: neighbouring tasks' 6×6 blocks share cache lines of
      // H (false sharing made 16 threads slower than 1).
      Eigen::Matrix<Scalar, 6, 6> H_acc = H.template block<6, 6>(oa, oc);
      Eigen::Matrix<Scalar, 6, 1> b_acc = b.template segment<6>(oa);
      for (const auto& [i, la] : plan.writers(a)) {
        const int lc = a == c ? la : plan.local_slot(static_cast<std::size_t>(i), c);
        if (lc < 0) continue;
        const LandmarkBlock<Scalar>& block = blocks[static_cast<std::size_t>(i)];
        H_acc += block.reduced_hessian_block(la, lc);
        if (a == c) b_acc += block.reduced_gradient(la);
      }
      H.template block<6, 6>(oa, oc) = H_acc;
      if (a == c) {
        b.template segment<6>(oa) = b_acc;
      } else {
        // Lower block = the upper one's mirror: every block's contribution is exactly symmetric,
        // so the serial loop's lower entries are these same sums.
        H.template block<6, 6>(oc, oa) = H_acc.transpose();
      }
    }
  });
}

template <typename Scalar>
void StreamingReduction<Scalar>::begin(std::size_t num_blocks, const std::vector<LandmarkBlock<Scalar>>* blocks,
                                       ReductionPlan* plan, MatX* H, VecX* b) {
  if (plan != nullptr) {
    VKVIO_ENSURE(plan->num_blocks() == num_blocks && blocks != nullptr && H != nullptr && b != nullptr,
                 "streaming reduction of {} blocks given a plan for {} (or no blocks or system)", num_blocks,
                 plan->num_blocks());
  }
  blocks_ = blocks;
  plan_ = plan;
  H_ = H;
  b_ = b;
  num_blocks_ = num_blocks;
  num_chunks_ = (num_blocks + kChunkSize - 1) / kChunkSize;
  if (chunk_capacity_ < num_chunks_) {
    chunk_capacity_ = std::max(num_chunks_, 2 * chunk_capacity_);
    chunk_ready_ = std::make_unique<std::atomic<std::uint8_t>[]>(chunk_capacity_);
  }
  // Relaxed: the region that uses them starts after this (spawning its tasks orders it).
  for (std::size_t c = 0; c < num_chunks_; ++c) chunk_ready_[c].store(0, std::memory_order_relaxed);
  next_chunk_.store(0, std::memory_order_relaxed);
  next_pair_.store(0, std::memory_order_relaxed);
  aborted_.store(false, std::memory_order_relaxed);
}

template <typename Scalar>
bool StreamingReduction<Scalar>::claim_chunk(std::size_t* first, std::size_t* last) {
  const std::size_t chunk = next_chunk_.fetch_add(1, std::memory_order_relaxed);
  if (chunk >= num_chunks_) return false;
  *first = chunk * kChunkSize;
  *last = std::min(*first + kChunkSize, num_blocks_);
  return true;
}

template <typename Scalar>
void StreamingReduction<Scalar>::chunk_done(std::size_t first) {
  chunk_ready_[first / kChunkSize].store(1, std::memory_order_release);
}

template <typename Scalar>
void StreamingReduction<Scalar>::abort() {
  aborted_.store(true, std::memory_order_release);
}

template <typename Scalar>
bool StreamingReduction<Scalar>::wait_for_chunk(std::size_t chunk) const {
  // Only claimed chunks are waited for (every chunk is claimed before a pair task starts), so the
  // wait ends once the running thread that claimed it gets there: a chunk's few µs. Yielding after
  // a short spin keeps a loaded machine's preempted maker from being starved by its waiter.
  constexpr int kSpinsBeforeYield = 64;
  for (int spins = 0; chunk_ready_[chunk].load(std::memory_order_acquire) == 0; ++spins) {
    if (aborted_.load(std::memory_order_acquire)) return false;
    if (spins >= kSpinsBeforeYield) std::this_thread::yield();
  }
  return true;
}

template <typename Scalar>
bool StreamingReduction<Scalar>::reduce_pair(std::size_t pair) {
  const ReductionPlan& plan = *plan_;
  const auto a = static_cast<std::size_t>(plan.pairs()[pair].first);
  const auto c = static_cast<std::size_t>(plan.pairs()[pair].second);
  const int oa = plan.slot_offset(a);
  const int oc = plan.slot_offset(c);
  // As add_blocks_to_reduced_system()'s pair tasks: summed in registers in block order, stored once.
  Eigen::Matrix<Scalar, 6, 6> H_acc = H_->template block<6, 6>(oa, oc);
  Eigen::Matrix<Scalar, 6, 1> b_acc = b_->template segment<6>(oa);
  for (std::size_t chunk = 0; chunk < num_chunks_; ++chunk) {
    if (!wait_for_chunk(chunk)) return false;
    const std::size_t last = std::min((chunk + 1) * kChunkSize, num_blocks_);
    for (std::size_t i = chunk * kChunkSize; i < last; ++i) {
      const int la = plan.local_slot(i, a);
      if (la < 0) continue;
      const int lc = a == c ? la : plan.local_slot(i, c);
      if (lc < 0) continue;
      const LandmarkBlock<Scalar>& block = (*blocks_)[i];
      H_acc += block.reduced_hessian_block(la, lc);
      if (a == c) b_acc += block.reduced_gradient(la);
    }
  }
  H_->template block<6, 6>(oa, oc) = H_acc;
  if (a == c) {
    b_->template segment<6>(oa) = b_acc;
  } else {
    H_->template block<6, 6>(oc, oa) = H_acc.transpose();
  }
  return true;
}

template <typename Scalar>
void StreamingReduction<Scalar>::reduce() {
  if (plan_ == nullptr) return;
  const std::size_t num_pairs = plan_->pairs().size();
  // Newest slots first (the pairs list ascends): every landmark touches them, so theirs are the
  // longest tasks, and the older keyframes' short ones fill the tail.
  for (;;) {
    const std::size_t k = next_pair_.fetch_add(1, std::memory_order_relaxed);
    if (k >= num_pairs || !reduce_pair(num_pairs - 1 - k)) return;
  }
}

void run_on_arena_threads(const std::function<void()>& body) {
  const auto threads = static_cast<int>(
      std::min<std::size_t>(static_cast<std::size_t>(std::max(1, tbb::this_task_arena::max_concurrency())),
                            tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism)));
  if (threads <= 1) {
    body();
    return;
  }
  tbb::parallel_for(
      tbb::blocked_range<int>(0, threads, 1), [&](const tbb::blocked_range<int>&) { body(); },
      tbb::simple_partitioner());
}

template <typename Scalar>
void add_blocks_to_reduced_system(const std::vector<LandmarkBlock<Scalar>>& blocks,
                                  Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& H,
                                  Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& b) {
  std::vector<int> offsets;
  for (const LandmarkBlock<Scalar>& block : blocks) {
    if (block.contributes_to_reduced_system()) {
      offsets.insert(offsets.end(), block.pose_offsets().begin(), block.pose_offsets().end());
    }
  }
  std::sort(offsets.begin(), offsets.end());
  offsets.erase(std::unique(offsets.begin(), offsets.end()), offsets.end());
  ReductionPlan plan;
  plan.reset(offsets, static_cast<int>(H.rows()), blocks.size());
  for (std::size_t i = 0; i < blocks.size(); ++i) plan.record(i, blocks[i]);
  add_blocks_to_reduced_system(blocks, plan, H, b);
}

template class StreamingReduction<float>;
template class StreamingReduction<double>;
template void ReductionPlan::record(std::size_t, const LandmarkBlock<float>&);
template void ReductionPlan::record(std::size_t, const LandmarkBlock<double>&);
template void add_blocks_to_reduced_system(const std::vector<LandmarkBlock<float>>&, ReductionPlan&, Eigen::MatrixXf&,
                                           Eigen::VectorXf&);
template void add_blocks_to_reduced_system(const std::vector<LandmarkBlock<double>>&, ReductionPlan&, Eigen::MatrixXd&,
                                           Eigen::VectorXd&);
template void add_blocks_to_reduced_system(const std::vector<LandmarkBlock<float>>&, Eigen::MatrixXf&,
                                           Eigen::VectorXf&);
template void add_blocks_to_reduced_system(const std::vector<LandmarkBlock<double>>&, Eigen::MatrixXd&,
                                           Eigen::VectorXd&);

}  // namespace vkvio::backend
