// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/backend/reduced_system.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "vkvio/core/error.hpp"

namespace vkvio::backend {
namespace {

using SlotRef = ReductionPlan::SlotRef;

template <typename Scalar>
void plan_reduction(const std::vector<LandmarkBlock<Scalar>>& blocks, int rows, ReductionPlan& plan) {
  plan.slot_of_offset.assign(static_cast<std::size_t>(rows), -1);
  plan.slot_offsets.clear();
  for (auto& w : plan.writers) w.clear();
  plan.num_slots = 0;
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    const LandmarkBlock<Scalar>& block = blocks[i];
    if (!block.contributes_to_reduced_system()) continue;
    const std::vector<int>& offsets = block.pose_offsets();
    for (std::size_t s = 0; s < offsets.size(); ++s) {
      VKVIO_ENSURE(offsets[s] >= 0 && offsets[s] + 6 <= rows, "pose offset {} outside the {}-row system", offsets[s],
                   rows);
      int& slot = plan.slot_of_offset[static_cast<std::size_t>(offsets[s])];
      if (slot < 0) {
        slot = static_cast<int>(plan.num_slots++);
        plan.slot_offsets.push_back(offsets[s]);
        if (plan.writers.size() < plan.num_slots) plan.writers.emplace_back();
      }
      plan.writers[static_cast<std::size_t>(slot)].push_back({static_cast<int>(i), static_cast<int>(s)});
    }
  }
  plan.pairs.clear();
  for (std::size_t a = 0; a < plan.num_slots; ++a) {
    for (std::size_t c = 0; c < plan.num_slots; ++c) {
      if (plan.slot_offsets[c] >= plan.slot_offsets[a])
        plan.pairs.emplace_back(static_cast<int>(a), static_cast<int>(c));
    }
  }
}

}  // namespace

template <typename Scalar>
void add_blocks_to_reduced_system(const std::vector<LandmarkBlock<Scalar>>& blocks,
                                  Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& H,
                                  Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& b, ReductionPlan& plan) {
  plan_reduction(blocks, static_cast<int>(H.rows()), plan);
  // One task per 6×6 block of H's upper block triangle (a window of ~10 slots gives ~55): the
  // rows of one slot alone would leave most threads idle behind the newest frames' slots, which
  // every landmark touches. Each task adds its blocks in block order: bit-identical sums.
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, plan.pairs.size(), 1),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t p = r.begin(); p != r.end(); ++p) {
                        const auto [a, c] = plan.pairs[p];
                        const int oa = plan.slot_offsets[static_cast<std::size_t>(a)];
                        const int oc = plan.slot_offsets[static_cast<std::size_t>(c)];
                        // Summed in registers and stored once: neighbouring tasks' 6×6 blocks
                        // share cache lines of H (false sharing made 16 threads slower than 1).
                        Eigen::Matrix<Scalar, 6, 6> H_acc = H.template block<6, 6>(oa, oc);
                        Eigen::Matrix<Scalar, 6, 1> b_acc = b.template segment<6>(oa);
                        for (const SlotRef& ref : plan.writers[static_cast<std::size_t>(a)]) {
                          const LandmarkBlock<Scalar>& block = blocks[static_cast<std::size_t>(ref.block)];
                          const int j = a == c ? ref.local_slot : block.slot_of_offset(oc);
                          if (j < 0) continue;
                          H_acc += block.reduced_hessian_block(ref.local_slot, j);
                          if (a == c) b_acc += block.reduced_gradient(ref.local_slot);
                        }
                        H.template block<6, 6>(oa, oc) = H_acc;
                        if (a == c) b.template segment<6>(oa) = b_acc;
                      }
                    });
  // Lower block triangle = upper's mirror: every block's contribution is exactly symmetric, so the
  // serial loop's lower entries are these same sums.
  for (const auto& [a, c] : plan.pairs) {
    if (a == c) continue;
    const int oa = plan.slot_offsets[static_cast<std::size_t>(a)];
    const int oc = plan.slot_offsets[static_cast<std::size_t>(c)];
    H.template block<6, 6>(oc, oa) = H.template block<6, 6>(oa, oc).transpose();
  }
}

template <typename Scalar>
void add_blocks_to_reduced_system(const std::vector<LandmarkBlock<Scalar>>& blocks,
                                  Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& H,
                                  Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& b) {
  ReductionPlan plan;
  add_blocks_to_reduced_system(blocks, H, b, plan);
}

template void add_blocks_to_reduced_system(const std::vector<LandmarkBlock<float>>&, Eigen::MatrixXf&, Eigen::VectorXf&,
                                           ReductionPlan&);
template void add_blocks_to_reduced_system(const std::vector<LandmarkBlock<double>>&, Eigen::MatrixXd&,
                                           Eigen::VectorXd&, ReductionPlan&);
template void add_blocks_to_reduced_system(const std::vector<LandmarkBlock<float>>&, Eigen::MatrixXf&,
                                           Eigen::VectorXf&);
template void add_blocks_to_reduced_system(const std::vector<LandmarkBlock<double>>&, Eigen::MatrixXd&,
                                           Eigen::VectorXd&);

}  // namespace vkvio::backend
