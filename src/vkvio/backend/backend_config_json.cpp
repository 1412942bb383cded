// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/backend/backend_config_json.hpp"

#include <fmt/core.h>

#include <nlohmann/json.hpp>
#include <string_view>

#include "vkvio/core/config_json.hpp"
#include "vkvio/core/error.hpp"

namespace vkvio::backend {

BackendConfig load_backend_config(const std::filesystem::path& path, std::vector<std::string>* warnings_out) {
  const std::string file = path.string();
  const nlohmann::json values = read_basalt_config_values(path, "backend config");
  std::vector<std::string> warnings;
  BackendConfig config;
  constexpr std::string_view kPrefix = "config.vio_";
  for (const auto& [key, value] : values.items()) {
    if (key.rfind(kPrefix, 0) != 0) continue;
    const std::string name = key.substr(std::string_view("config.").size());
    const ConfigField field(file, key, value);
    const std::string& where = field.where();
    if (name == "vio_linearization_type") {
      const std::string type = field.as_string();
      if (type != "ABS_QR") {
        throw Error(fmt::format("{} = \"{}\" is not supported (only \"ABS_QR\")", where, type));
      }
    } else if (name == "vio_sqrt_marg") {
      if (!field.as_bool())
        warnings.push_back(fmt::format("{} = false: only the square-root prior is implemented, ignored", where));
    } else if (name == "vio_max_states") {
      config.max_states = field.as_int();
    } else if (name == "vio_max_kfs") {
      config.max_kfs = field.as_int();
    } else if (name == "vio_min_frames_after_kf") {
      config.min_frames_after_kf = field.as_int();
    } else if (name == "vio_new_kf_keypoints_thresh") {
      config.new_kf_keypoints_thresh = field.as_number();
    } else if (name == "vio_max_iterations") {
      config.max_iterations = field.as_int();
    } else if (name == "vio_obs_std_dev") {
      config.obs_std_dev_px = field.as_number();
    } else if (name == "vio_obs_huber_thresh") {
      config.obs_huber_thresh_px = field.as_number();
    } else if (name == "vio_min_triangulation_dist") {
      config.min_triangulation_dist_m = field.as_number();
    } else if (name == "vio_enforce_realtime") {
      config.enforce_realtime = field.as_bool();
    } else if (name == "vio_lm_lambda_initial") {
      config.lm_lambda_initial = field.as_number();
    } else if (name == "vio_lm_lambda_min") {
      config.lm_lambda_min = field.as_number();
    } else if (name == "vio_lm_lambda_max") {
      config.lm_lambda_max = field.as_number();
    } else if (name == "vio_init_pose_weight") {
      config.init_pose_weight = field.as_number();
    } else if (name == "vio_init_ba_weight") {
      config.init_ba_weight = field.as_number();
    } else if (name == "vio_init_bg_weight") {
      config.init_bg_weight = field.as_number();
    } else if (name == "vio_marg_lost_landmarks") {
      config.marg_lost_landmarks = field.as_bool();
    } else if (name == "vio_kf_marg_feature_ratio") {
      config.kf_marg_feature_ratio = field.as_number();
    } else if (name == "vio_triangulate_with_all_cams") {
      config.triangulate_with_all_cams = field.as_bool();
    } else if (name == "vio_imu_gap_ms") {  // VkVIO's own keys (Basalt has no IMU-gap model)
      const double gap_ms = field.as_number();
      if (!(gap_ms > 0 && gap_ms < 1e9)) throw Error(fmt::format("{} = {} is outside (0, 1e9) ms", where, gap_ms));
      config.imu_gap_ns = static_cast<int64_t>(gap_ms * 1e6 + 0.5);
    } else if (name == "vio_imu_gap_accel_std") {
      config.imu_gap_accel_std_m_s2 = field.as_number();
    } else if (name == "vio_imu_gap_gyro_std") {
      config.imu_gap_gyro_std_rad_s = field.as_number();
    } else if (name == "vio_imu_midpoint") {
      config.imu_midpoint = field.as_bool();
    } else if (name == "vio_exclude_prior_observations") {
      config.exclude_prior_observations = field.as_bool();
    } else if (name == "vio_kf_marg_criteria") {
      const std::string criteria = field.as_string();
      if (criteria != "KF_MARG_DEFAULT") {
        warnings.push_back(fmt::format("{} = \"{}\" is not implemented, KF_MARG_DEFAULT is used", where, criteria));
      }
    } else if (name == "vio_use_lm" || name == "vio_scale_jacobian" || name == "vio_debug" ||
               name == "vio_extended_logging") {
      (void)field.as_bool();  // type-checked; unused by Basalt's square-root VIO too
    } else if (name == "vio_outlier_threshold" || name == "vio_filter_iteration" ||
               name == "vio_lm_landmark_damping_variant" || name == "vio_lm_pose_damping_variant" ||
               name == "vio_covisibility_query_frequency") {
      (void)field.as_number();  // type-checked; in Basalt's files but not read by its VIO
    } else {
      warnings.push_back(fmt::format("{}: unknown vio key, ignored", where));
    }
  }
  validate_config_file(file, [&] { config.validate(); });
  report_config_warnings(warnings, warnings_out);
  return config;
}

void apply_lite_preset(BackendConfig& config) { config.max_kfs = 6; }

}  // namespace vkvio::backend
