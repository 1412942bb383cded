// SPDX-License-Identifier: BSD-3-Clause
// Everything the optimiser and the marginaliser share: the window's variables, the IMU
// factors between consecutive states, the landmarks and the square-root prior, plus the column
// order of the linear system (keyframe poses ascending, then frame states ascending).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <set>
#include <vector>

#include "vkvio/backend/imu_block.hpp"
#include "vkvio/backend/imu_preintegration.hpp"
#include "vkvio/backend/landmark_database.hpp"
#include "vkvio/backend/marginalization.hpp"
#include "vkvio/backend/window_state.hpp"
#include "vkvio/camera/camera_model.hpp"
#include "vkvio/core/se3.hpp"

namespace vkvio::backend {

struct ImuFactor {
  ImuPreintegration preint;
  Eigen::Matrix<double, 9, 9> sqrt_info;  ///< cached: the preintegration never changes
};

template <typename Scalar>
struct SlidingWindow {
  std::vector<camera::CameraModel<Scalar>> cameras;
  std::vector<SE3<Scalar>> T_i_c;
  Eigen::Vector3d gravity_world = Eigen::Vector3d(0, 0, -9.81);
  BiasRandomWalk bias_walk;
  Scalar obs_std_dev_px = Scalar(0.5);
  Scalar obs_huber_thresh_px = Scalar(1);

  std::map<int64_t, PoseVar<Scalar>> frame_poses;    ///< older keyframes, 6-DoF
  std::map<int64_t, StateVar<Scalar>> frame_states;  ///< newest frames, 15-DoF
  std::map<int64_t, ImuFactor> imu_factors;          ///< keyed by the start state's t_ns
  std::set<int64_t> kf_ids;
  LandmarkDatabase<Scalar> landmarks;
  /// Columns: every frame pose (6, ascending), then the first frame state (15).
  SqrtPrior<Scalar> prior;

  [[nodiscard]] bool has_frame(int64_t t_ns) const {
    return frame_poses.count(t_ns) != 0 || frame_states.count(t_ns) != 0;
  }
  /// Pose at the linearisation point (for Jacobians) and current pose; false if not in the window.
  bool pose_of(int64_t t_ns, SE3<Scalar>* lin, SE3<Scalar>* current, bool* linearized = nullptr) const;
  [[nodiscard]] int prior_dim() const { return 6 * static_cast<int>(frame_poses.size()) + 15; }
};

/// Where each variable of a linear system sits.
struct VariableOrder {
  struct Slot {
    int offset = 0;
    int size = 0;  ///< 6 for keyframe poses, 15 for states
  };
  std::map<int64_t, Slot> slots;
  int total = 0;

  [[nodiscard]] const Slot* find(int64_t t_ns) const {
    const auto it = slots.find(t_ns);
    return it == slots.end() ? nullptr : &it->second;
  }
};

/// All frame poses, then the frame states with t_ns ≤ max_state_t_ns.
template <typename Scalar>
VariableOrder make_variable_order(const SlidingWindow<Scalar>& window, int64_t max_state_t_ns = INT64_MAX);

}  // namespace vkvio::backend
