// SPDX-License-Identifier: BSD-3-Clause
// One landmark's linearised observations as a dense block [J_pose | J_landmark | r], and its
// elimination by Householder QR ("ABS_QR"): the rows orthogonal to the landmark Jacobian
// (Q₂ᵀ) constrain the poses alone; the top three (R, Q₁ᵀ) back-substitute the landmark increment.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace vkvio::backend {

template <typename Scalar>
class LandmarkBlock {
 public:
  using MatX = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using VecX = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;

  static constexpr int kPoseSize = 6;
  static constexpr int kLandmarkSize = 3;

  /// `pose_offsets`: where each local 6-column pose slot lives in the global system.
  /// Keeps the buffers: a block reset to the same shape (the next LM iteration) allocates nothing.
  void reset(const std::vector<int>& pose_offsets, int num_rows);

  /// Writes two whitened rows; a negative slot means "no pose Jacobian" (host = target frame).
  void set_observation_rows(int row, int host_slot, const Eigen::Matrix<Scalar, 2, 6>& d_r_d_host, int target_slot,
                            const Eigen::Matrix<Scalar, 2, 6>& d_r_d_target,
                            const Eigen::Matrix<Scalar, 2, 3>& d_r_d_landmark, const Eigen::Matrix<Scalar, 2, 1>& r);

  /// Householder QR on the landmark columns, applied to the whole block. Rows beyond the first
  /// three are then the landmark-free (nullspace) rows; their normal equations are formed here.
  void eliminate_landmark();

  [[nodiscard]] int num_rows() const { return static_cast<int>(storage_.rows()); }
  [[nodiscard]] int num_pose_cols() const { return kPoseSize * static_cast<int>(pose_offsets_.size()); }
  [[nodiscard]] const std::vector<int>& pose_offsets() const { return pose_offsets_; }
  /// Rows after elimination that hold pose information (0 when the block has < 4 rows).
  [[nodiscard]] int num_reduced_rows() const { return num_rows() > kLandmarkSize ? num_rows() - kLandmarkSize : 0; }
  /// Reduced (Q₂ᵀ) rows as [J_pose | r]: num_reduced_rows() × (num_pose_cols() + 1).
  [[nodiscard]] MatX reduced_rows() const;
  /// Writes reduced_rows() into `out` from row `row` on: each slot's 6 columns at its global
  /// offset, the residual into column `residual_col` (no temporary).
  void copy_reduced_rows(MatX& out, int row, int residual_col) const;

  /// H += (Q₂ᵀJ)ᵀ(Q₂ᵀJ), b += (Q₂ᵀJ)ᵀ Q₂ᵀr at the global offsets (H is the full symmetric matrix).
  void add_to_reduced_system(MatX& H, VecX& b) const;
  /// The part of add_to_reduced_system() in the 6 rows of local pose slot `slot` (H's rows at
  /// pose_offsets()[slot]; b's 6 entries there), in the columns of the slots at or right of it
  /// (the block is exactly symmetric, so the rest is the mirror image). Calling it for every slot
  /// adds to H's upper block triangle exactly what add_to_reduced_system() adds there.
  void add_slot_rows_to_reduced_system(int slot, MatX& H, VecX& b) const;
  /// Slot i's 6 rows and slot j's 6 columns of the (Q₂ᵀJ)ᵀ(Q₂ᵀJ) add_to_reduced_system() adds.
  [[nodiscard]] auto reduced_hessian_block(int i, int j) const {
    return H_pose_.template block<kPoseSize, kPoseSize>(kPoseSize * i, kPoseSize * j);
  }
  /// Slot i's 6 entries of the (Q₂ᵀJ)ᵀ Q₂ᵀr add_to_reduced_system() adds.
  [[nodiscard]] auto reduced_gradient(int i) const { return b_pose_.template segment<kPoseSize>(kPoseSize * i); }
  /// Local slot of a global pose offset, or −1.
  [[nodiscard]] int slot_of_offset(int offset) const {
    for (std::size_t i = 0; i < pose_offsets_.size(); ++i) {
      if (pose_offsets_[i] == offset) return static_cast<int>(i);
    }
    return -1;
  }
  /// Whether add_to_reduced_system() adds anything.
  [[nodiscard]] bool contributes_to_reduced_system() const { return num_reduced_rows() > 0 && !pose_offsets_.empty(); }

  /// Landmark increment −R⁻¹(Q₁ᵀr + Q₁ᵀJ Δ) for the global pose increment Δ; also returns the
  /// decrease of this block's linear-model cost ½|J Δ_full + r|² beyond the reduced part.
  Vec3 back_substitute(const VecX& delta, Scalar* model_decrease_q1_out) const;

 private:
  [[nodiscard]] int landmark_col() const { return num_pose_cols(); }
  [[nodiscard]] int residual_col() const { return num_pose_cols() + kLandmarkSize; }

  std::vector<int> pose_offsets_;
  MatX storage_;
  VecX householder_;  ///< scratch of eliminate_landmark(), kept to avoid an allocation per column
  // (Q₂ᵀJ)ᵀ(Q₂ᵀJ) = JᵀJ − (Q₁ᵀJ)ᵀ(Q₁ᵀJ) because QQᵀ = I: JᵀJ is block-sparse (each observation
  // touches two poses), so this costs a third of multiplying out the dense Q₂ᵀ rows.
  MatX H_pose_;
  VecX b_pose_;
  // The top three rows again, [Q₁ᵀJ | R | Q₁ᵀr], contiguous: back-substitution reads only them,
  // and in storage_ (column-major, one column per cache line) they were ~40 lines from another
  // core's cache per landmark and LM step.
  MatX top_;
};

}  // namespace vkvio::backend
