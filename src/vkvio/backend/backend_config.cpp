// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/backend/backend_config.hpp"

#include <cmath>

#include "vkvio/core/error.hpp"

namespace vkvio::backend {

void BackendConfig::validate() const {
  const auto require = [](bool ok, const char* field, double value, const char* expected) {
    if (!ok) throw make_error("backend config: {} = {} is invalid (expected {})", field, value, expected);
  };
  require(max_states >= 2, "vio_max_states", max_states, ">= 2");
  require(max_kfs >= 2, "vio_max_kfs", max_kfs, ">= 2");
  require(min_frames_after_kf >= 0, "vio_min_frames_after_kf", min_frames_after_kf, ">= 0");
  require(new_kf_keypoints_thresh > 0 && new_kf_keypoints_thresh <= 1, "vio_new_kf_keypoints_thresh",
          new_kf_keypoints_thresh, "in (0, 1]");
  require(max_iterations >= 0, "vio_max_iterations", max_iterations, ">= 0");
  require(obs_std_dev_px > 0, "vio_obs_std_dev", obs_std_dev_px, "> 0");
  require(obs_huber_thresh_px > 0, "vio_obs_huber_thresh", obs_huber_thresh_px, "> 0");
  require(min_triangulation_dist_m >= 0, "vio_min_triangulation_dist", min_triangulation_dist_m, ">= 0");
  require(lm_lambda_initial >= 0, "vio_lm_lambda_initial", lm_lambda_initial, ">= 0");
  require(lm_lambda_min >= 0, "vio_lm_lambda_min", lm_lambda_min, ">= 0");
  require(lm_lambda_max > lm_lambda_min, "vio_lm_lambda_max", lm_lambda_max, "> vio_lm_lambda_min");
  require(init_pose_weight >= 0, "vio_init_pose_weight", init_pose_weight, ">= 0");
  require(init_ba_weight >= 0, "vio_init_ba_weight", init_ba_weight, ">= 0");
  require(init_bg_weight >= 0, "vio_init_bg_weight", init_bg_weight, ">= 0");
  require(kf_marg_feature_ratio >= 0 && kf_marg_feature_ratio <= 1, "vio_kf_marg_feature_ratio", kf_marg_feature_ratio,
          "in [0, 1]");
  require(gravity_m_s2 > 0, "gravity_m_s2", gravity_m_s2, "> 0");
  require(default_depth_m > 0, "optical_flow_matching_default_depth", default_depth_m, "> 0");
  require(imu_gap_ns > 0, "vio_imu_gap_ms", static_cast<double>(imu_gap_ns) * 1e-6, "> 0");
  require(imu_gap_accel_std_m_s2 > 0, "vio_imu_gap_accel_std", imu_gap_accel_std_m_s2, "> 0");
  require(imu_gap_gyro_std_rad_s > 0, "vio_imu_gap_gyro_std", imu_gap_gyro_std_rad_s, "> 0");
}

}  // namespace vkvio::backend
