// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/backend/landmark_block.hpp"

#include <Eigen/Householder>
#include <algorithm>
#include <cmath>
#include <limits>

namespace vkvio::backend {

template <typename Scalar>
void LandmarkBlock<Scalar>::reset(const std::vector<int>& pose_offsets, int num_rows) {
  pose_offsets_.assign(pose_offsets.begin(), pose_offsets.end());
  storage_.setZero(num_rows, num_pose_cols() + kLandmarkSize + 1);
  H_pose_.setZero(num_pose_cols(), num_pose_cols());
  b_pose_.setZero(num_pose_cols());
}

template <typename Scalar>
void LandmarkBlock<Scalar>::set_observation_rows(int row, int host_slot, const Eigen::Matrix<Scalar, 2, 6>& d_r_d_host,
                                                 int target_slot, const Eigen::Matrix<Scalar, 2, 6>& d_r_d_target,
                                                 const Eigen::Matrix<Scalar, 2, 3>& d_r_d_landmark,
                                                 const Eigen::Matrix<Scalar, 2, 1>& r) {
  if (host_slot >= 0) storage_.template block<2, 6>(row, kPoseSize * host_slot) = d_r_d_host;
  if (target_slot >= 0) storage_.template block<2, 6>(row, kPoseSize * target_slot) = d_r_d_target;
  if (host_slot >= 0 && target_slot >= 0) {
    const int h = kPoseSize * host_slot;
    const int t = kPoseSize * target_slot;
    H_pose_.template block<6, 6>(h, h).noalias() += d_r_d_host.transpose() * d_r_d_host;
    H_pose_.template block<6, 6>(t, t).noalias() += d_r_d_target.transpose() * d_r_d_target;
    const Eigen::Matrix<Scalar, 6, 6> H_th = d_r_d_target.transpose() * d_r_d_host;
    H_pose_.template block<6, 6>(t, h) += H_th;
    H_pose_.template block<6, 6>(h, t) += H_th.transpose();
    b_pose_.template segment<6>(h).noalias() += d_r_d_host.transpose() * r;
    b_pose_.template segment<6>(t).noalias() += d_r_d_target.transpose() * r;
  }
  storage_.template block<2, 3>(row, landmark_col()) = d_r_d_landmark;
  storage_.template block<2, 1>(row, residual_col()) = r;
}

template <typename Scalar>
void LandmarkBlock<Scalar>::eliminate_landmark() {
  // Column-by-column reflections: the blocks are small (≈ 20 × 50), where Eigen's blocked
  // gemv/outer-product path costs more in set-up than in arithmetic.
  const Eigen::Index rows = storage_.rows();
  const Eigen::Index cols = storage_.cols();
  if (householder_.size() < rows) householder_.resize(rows);
  for (Eigen::Index j = 0; j < kLandmarkSize && j + 1 < rows; ++j) {
    const Eigen::Index c = landmark_col() + j;
    const Eigen::Index m = rows - j;
    Scalar tau;
    Scalar beta;
    auto essential = householder_.segment(1, m - 1);
    storage_.col(c).tail(m).makeHouseholder(essential, tau, beta);
    if (tau == Scalar(0)) continue;  // already triangular in this column
    householder_(0) = Scalar(1);
    const auto vm = householder_.head(m);
    for (Eigen::Index k = 0; k < cols; ++k) {
      if (k == c) continue;
      auto col = storage_.col(k).tail(m);
      const Scalar d = tau * vm.dot(col);
      if (d != Scalar(0)) col -= d * vm;
    }
    storage_(j, c) = beta;
    storage_.col(c).tail(m - 1).setZero();
  }
  if (rows >= kLandmarkSize) top_ = storage_.topRows(kLandmarkSize);
  const Eigen::Index top = std::min<Eigen::Index>(kLandmarkSize, rows);
  const Eigen::Index pc = num_pose_cols();
  if (pc > 0 && top > 0) {
    const auto T = storage_.topLeftCorner(top, pc);
    H_pose_.noalias() -= T.transpose() * T;
    b_pose_.noalias() -= T.transpose() * storage_.col(residual_col()).head(top);
  }
}

template <typename Scalar>
typename LandmarkBlock<Scalar>::MatX LandmarkBlock<Scalar>::reduced_rows() const {
  const int n = num_reduced_rows();
  MatX out(n, num_pose_cols() + 1);
  if (n == 0) return out;
  out.leftCols(num_pose_cols()) = storage_.bottomLeftCorner(n, num_pose_cols());
  out.col(num_pose_cols()) = storage_.col(residual_col()).tail(n);
  return out;
}

template <typename Scalar>
void LandmarkBlock<Scalar>::copy_reduced_rows(MatX& out, int row, int residual_col_out) const {
  const int n = num_reduced_rows();
  if (n == 0) return;
  for (std::size_t i = 0; i < pose_offsets_.size(); ++i) {
    out.block(row, pose_offsets_[i], n, kPoseSize) =
        storage_.block(kLandmarkSize, kPoseSize * static_cast<int>(i), n, kPoseSize);
  }
  out.col(residual_col_out).segment(row, n) = storage_.col(residual_col()).tail(n);
}

template <typename Scalar>
void LandmarkBlock<Scalar>::add_to_reduced_system(MatX& H, VecX& b) const {
  if (num_reduced_rows() == 0 || pose_offsets_.empty()) return;
  const int k = static_cast<int>(pose_offsets_.size());
  for (int i = 0; i < k; ++i) {
    const int oi = pose_offsets_[i];
    b.template segment<6>(oi) += b_pose_.template segment<6>(kPoseSize * i);
    for (int j = 0; j < k; ++j) {
      H.template block<6, 6>(oi, pose_offsets_[j]) += H_pose_.template block<6, 6>(kPoseSize * i, kPoseSize * j);
    }
  }
}

template <typename Scalar>
void LandmarkBlock<Scalar>::add_slot_rows_to_reduced_system(int slot, MatX& H, VecX& b) const {
  if (!contributes_to_reduced_system()) return;
  const int k = static_cast<int>(pose_offsets_.size());
  const int oi = pose_offsets_[slot];
  b.template segment<6>(oi) += b_pose_.template segment<6>(kPoseSize * slot);
  for (int j = 0; j < k; ++j) {
    if (pose_offsets_[j] < oi) continue;
    H.template block<6, 6>(oi, pose_offsets_[j]) += H_pose_.template block<6, 6>(kPoseSize * slot, kPoseSize * j);
  }
}

template <typename Scalar>
typename LandmarkBlock<Scalar>::Vec3 LandmarkBlock<Scalar>::back_substitute(const VecX& delta,
                                                                            Scalar* model_decrease_q1_out) const {
  if (model_decrease_q1_out != nullptr) *model_decrease_q1_out = 0;
  // Fewer than three rows cannot constrain the landmark: leave it where it is.
  if (num_rows() < kLandmarkSize) return Vec3::Zero();
  const Vec3 r_top = top_.col(residual_col()).template head<3>();
  Vec3 rhs = r_top;
  for (std::size_t i = 0; i < pose_offsets_.size(); ++i) {
    rhs += top_.template block<3, 6>(0, kPoseSize * static_cast<int>(i)) * delta.template segment<6>(pose_offsets_[i]);
  }
  // Solve R δl = −rhs; a zero pivot (direction the observations do not constrain) keeps δl = 0 there.
  const Eigen::Matrix<Scalar, 3, 3> R = top_.template block<3, 3>(0, landmark_col());
  Vec3 dl = Vec3::Zero();
  const Scalar tiny = std::numeric_limits<Scalar>::min();
  for (int j = kLandmarkSize - 1; j >= 0; --j) {
    if (std::abs(R(j, j)) <= tiny) continue;
    Scalar acc = -rhs(j);
    for (int c = j + 1; c < kLandmarkSize; ++c) acc -= R(j, c) * dl(c);
    dl(j) = acc / R(j, j);
  }
  if (model_decrease_q1_out != nullptr) {
    const Vec3 after = rhs + R.template triangularView<Eigen::Upper>() * dl;
    *model_decrease_q1_out = Scalar(0.5) * (r_top.squaredNorm() - after.squaredNorm());
  }
  return dl;
}

template class LandmarkBlock<float>;
template class LandmarkBlock<double>;

}  // namespace vkvio::backend
