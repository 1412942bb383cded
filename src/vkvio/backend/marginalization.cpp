// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/backend/marginalization.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <Eigen/Householder>
#include <algorithm>
#include <cmath>
#include <limits>

#include "vkvio/core/error.hpp"

namespace vkvio::backend {
namespace {

/// Columns per task when a reflection is applied to the columns right of it: fixed, so the
/// arithmetic of every column is the same for any thread count.
constexpr Eigen::Index kReflectionChunkCols = 8;
/// Below this many entries (rows × columns) a reflection is applied on the calling thread alone.
constexpr Eigen::Index kParallelReflectionEntries = 16384;

/// In-place Householder elimination of columns [first, last) from row `rank` on; a column whose
/// remaining norm is below the threshold is skipped (rank deficient). Returns the new rank.
template <typename Scalar>
Eigen::Index householder_columns(Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& A, Eigen::Index first,
                                 Eigen::Index last, Eigen::Index rank, Scalar threshold) {
  using VecX = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  const Eigen::Index rows = A.rows();
  const Eigen::Index cols = A.cols();
  VecX essential(rows);
  for (Eigen::Index c = first; c < last && rank < rows; ++c) {
    const Eigen::Index m = rows - rank;
    if (A.col(c).tail(m).norm() < threshold) continue;
    Scalar tau;
    Scalar beta;
    auto v = essential.head(m - 1);
    A.col(c).tail(m).makeHouseholder(v, tau, beta);
    // The reflection acts on each column alone: the columns right of c go in fixed chunks, in
    // parallel when the block is large (a keyframe's marginalisation stacks thousands of rows).
    const Eigen::Index right = cols - c - 1;
    const Eigen::Index chunks = (right + kReflectionChunkCols - 1) / kReflectionChunkCols;
    const auto apply = [&](Eigen::Index k) {
      const Eigen::Index c0 = c + 1 + k * kReflectionChunkCols;
      const Eigen::Index width = std::min(kReflectionChunkCols, cols - c0);
      Scalar workspace[kReflectionChunkCols];
      A.block(rank, c0, m, width).applyHouseholderOnTheLeft(v, tau, workspace);
    };
    if (m * right < kParallelReflectionEntries) {
      for (Eigen::Index k = 0; k < chunks; ++k) apply(k);
    } else {
      tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, chunks, 1), [&](const tbb::blocked_range<Eigen::Index>& r) {
        for (Eigen::Index k = r.begin(); k != r.end(); ++k) apply(k);
      });
    }
    A(rank, c) = beta;
    A.col(c).tail(m - 1).setZero();
    ++rank;
  }
  return rank;
}

}  // namespace

template <typename Scalar>
SqrtPrior<Scalar> marginalize_sqrt(const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& stacked,
                                   const std::vector<int>& marg_cols, const std::vector<int>& keep_cols) {
  using MatX = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  const auto n_m = static_cast<Eigen::Index>(marg_cols.size());
  const auto n_k = static_cast<Eigen::Index>(keep_cols.size());
  const Eigen::Index n = stacked.cols() - 1;
  VKVIO_ENSURE(n_m + n_k <= n, "{} marginalised + {} kept columns exceed {}", n_m, n_k, n);

  MatX A(stacked.rows(), n_m + n_k + 1);
  for (Eigen::Index i = 0; i < n_m; ++i) A.col(i) = stacked.col(marg_cols[i]);
  for (Eigen::Index i = 0; i < n_k; ++i) A.col(n_m + i) = stacked.col(keep_cols[i]);
  A.col(n_m + n_k) = stacked.col(n);

  const Scalar threshold = std::sqrt(std::numeric_limits<Scalar>::epsilon());
  const Eigen::Index rank_m = householder_columns<Scalar>(A, 0, n_m, 0, threshold);
  // Triangularising the kept part too leaves at most n_k + 1 informative rows (the last holds only
  // a constant cost, which is dropped).
  const Eigen::Index rank_k = householder_columns<Scalar>(A, n_m, n_m + n_k, rank_m, threshold);
  const Eigen::Index prior_rows = std::max<Eigen::Index>(1, std::min<Eigen::Index>(rank_k - rank_m, A.rows() - rank_m));

  SqrtPrior<Scalar> prior;
  prior.J = MatX::Zero(prior_rows, n_k);
  prior.r = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>::Zero(prior_rows);
  const Eigen::Index available = std::min<Eigen::Index>(prior_rows, A.rows() - rank_m);
  if (available > 0) {
    prior.J.topRows(available) = A.block(rank_m, n_m, available, n_k);
    prior.r.head(available) = A.col(n_m + n_k).segment(rank_m, available);
  }
  return prior;
}

template SqrtPrior<float> marginalize_sqrt(const Eigen::MatrixXf&, const std::vector<int>&, const std::vector<int>&);
template SqrtPrior<double> marginalize_sqrt(const Eigen::MatrixXd&, const std::vector<int>&, const std::vector<int>&);

}  // namespace vkvio::backend
