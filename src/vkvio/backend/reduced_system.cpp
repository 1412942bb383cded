// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/backend/reduced_system.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "vkvio/core/error.hpp"

namespace vkvio::backend {

template <typename Scalar>
void add_blocks_to_reduced_system(const std::vector<LandmarkBlock<Scalar>>& blocks,
                                  Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& H,
                                  Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& b) {
  struct SlotRef {
    int block;
    int local_slot;
  };
  // Per global pose offset, the (block, local slot) pairs that write its rows, in block order.
  std::vector<int> slot_of_offset(static_cast<std::size_t>(H.rows()), -1);
  std::vector<std::vector<SlotRef>> writers;
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    const LandmarkBlock<Scalar>& block = blocks[i];
    if (!block.contributes_to_reduced_system()) continue;
    const std::vector<int>& offsets = block.pose_offsets();
    for (std::size_t s = 0; s < offsets.size(); ++s) {
      VKVIO_ENSURE(offsets[s] >= 0 && offsets[s] + 6 <= H.rows(), "pose offset {} outside the {}-row system",
                   offsets[s], H.rows());
      int& slot = slot_of_offset[static_cast<std::size_t>(offsets[s])];
      if (slot < 0) {
        slot = static_cast<int>(writers.size());
        writers.emplace_back();
      }
      writers[static_cast<std::size_t>(slot)].push_back({static_cast<int>(i), static_cast<int>(s)});
    }
  }
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, writers.size(), 1), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t w = r.begin(); w != r.end(); ++w) {
      for (const SlotRef& ref : writers[w]) {
        blocks[static_cast<std::size_t>(ref.block)].add_slot_rows_to_reduced_system(ref.local_slot, H, b);
      }
    }
  });
  // Lower block triangle = upper's mirror: every block's contribution is exactly symmetric, so the
  // serial loop's lower entries are these same sums.
  std::vector<int> offsets;
  for (std::size_t o = 0; o < slot_of_offset.size(); ++o) {
    if (slot_of_offset[o] >= 0) offsets.push_back(static_cast<int>(o));
  }
  for (std::size_t i = 0; i < offsets.size(); ++i) {
    for (std::size_t j = i + 1; j < offsets.size(); ++j) {
      H.template block<6, 6>(offsets[j], offsets[i]) = H.template block<6, 6>(offsets[i], offsets[j]).transpose();
    }
  }
}

template void add_blocks_to_reduced_system(const std::vector<LandmarkBlock<float>>&, Eigen::MatrixXf&, Eigen::VectorXf&);
template void add_blocks_to_reduced_system(const std::vector<LandmarkBlock<double>>&, Eigen::MatrixXd&, Eigen::VectorXd&);

}  // namespace vkvio::backend
