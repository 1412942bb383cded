// SPDX-License-Identifier: BSD-3-Clause
// Two-view linear (DLT) triangulation of a landmark in the first camera's frame.
#pragma once

#include <Eigen/Core>

#include "vkvio/core/se3.hpp"

namespace vkvio::backend {

/// Unit bearing from camera 0 plus inverse distance (1/m); may be non-finite or negative: the
/// caller checks (Basalt accepts 0 < inverse distance < 3).
template <typename Scalar>
struct TriangulatedPoint {
  Eigen::Matrix<Scalar, 3, 1> bearing;
  Scalar inverse_distance = 0;
};

/// `f0`, `f1` are bearings in cameras 0 and 1, `T_0_1` maps camera-1 points into camera 0.
template <typename Scalar>
TriangulatedPoint<Scalar> triangulate_dlt(const Eigen::Matrix<Scalar, 3, 1>& f0, const Eigen::Matrix<Scalar, 3, 1>& f1,
                                          const SE3<Scalar>& T_0_1);

}  // namespace vkvio::backend
