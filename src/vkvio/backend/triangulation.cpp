// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/backend/triangulation.hpp"

#include <Eigen/SVD>

namespace vkvio::backend {

template <typename Scalar>
TriangulatedPoint<Scalar> triangulate_dlt(const Eigen::Matrix<Scalar, 3, 1>& f0, const Eigen::Matrix<Scalar, 3, 1>& f1,
                                          const SE3<Scalar>& T_0_1) {
  // Solved in double: the 4x4 SVD is cheap and float loses the small singular value.
  const Eigen::Vector3d b0 = f0.template cast<double>();
  const Eigen::Vector3d b1 = f1.template cast<double>();
  Eigen::Matrix<double, 3, 4> P0 = Eigen::Matrix<double, 3, 4>::Zero();
  P0.leftCols<3>().setIdentity();
  const Eigen::Matrix<double, 3, 4> P1 = T_0_1.template cast<double>().inverse().matrix().template topRows<3>();

  Eigen::Matrix4d A;
  A.row(0) = b0.x() * P0.row(2) - b0.z() * P0.row(0);
  A.row(1) = b0.y() * P0.row(2) - b0.z() * P0.row(1);
  A.row(2) = b1.x() * P1.row(2) - b1.z() * P1.row(0);
  A.row(3) = b1.y() * P1.row(2) - b1.z() * P1.row(1);

  const Eigen::JacobiSVD<Eigen::Matrix4d> svd(A, Eigen::ComputeFullV);
  Eigen::Vector4d X = svd.matrixV().col(3);
  X /= X.head<3>().norm();
  if (X.head<3>().dot(b0) < 0) X = -X;

  TriangulatedPoint<Scalar> result;
  result.bearing = X.head<3>().cast<Scalar>();
  result.inverse_distance = static_cast<Scalar>(X(3));
  return result;
}

template TriangulatedPoint<float> triangulate_dlt(const Eigen::Vector3f&, const Eigen::Vector3f&, const SE3f&);
template TriangulatedPoint<double> triangulate_dlt(const Eigen::Vector3d&, const Eigen::Vector3d&, const SE3d&);

}  // namespace vkvio::backend
