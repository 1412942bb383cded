// SPDX-License-Identifier: BSD-3-Clause
// Square-root marginalisation: QR of the stacked whitened rows with the
// marginalised columns first; the rows left after their (rank-revealing) elimination, restricted
// to the kept columns, are the new square-root prior.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace vkvio::backend {

template <typename Scalar>
struct SqrtPrior {
  Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic> J;  ///< rows × kept columns
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1> r;               ///< cost ½|J δ + r|²
};

/// `stacked` is [J | r] (last column the residual). `marg_cols` and `keep_cols` index J's columns;
/// the prior's columns follow `keep_cols`. The prior has at least one row.
template <typename Scalar>
SqrtPrior<Scalar> marginalize_sqrt(const Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>& stacked,
                                   const std::vector<int>& marg_cols, const std::vector<int>& keep_cols);

}  // namespace vkvio::backend
