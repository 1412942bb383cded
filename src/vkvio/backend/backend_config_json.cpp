// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/backend/backend_config_json.hpp"

#include <fmt/core.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <string_view>

#include "vkvio/core/error.hpp"

namespace vkvio::backend {

BackendConfig load_backend_config(const std::filesystem::path& path, std::vector<std::string>* warnings_out) {
  const std::string file = path.string();
  std::ifstream in(path);
  if (!in) throw Error(fmt::format("{}: cannot open backend config", file));
  nlohmann::json root;
  try {
    root = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw Error(fmt::format("{}: not valid JSON ({})", file, e.what()));
  }
  if (!root.is_object() || !root.contains("value0") || !root["value0"].is_object()) {
    throw Error(fmt::format("{}: expected a top-level object \"value0\" holding the \"config.*\" keys (Basalt's layout)",
                            file));
  }
  std::vector<std::string> warnings;
  BackendConfig config;
  constexpr std::string_view kPrefix = "config.vio_";
  for (const auto& [key, value] : root["value0"].items()) {
    if (key.rfind(kPrefix, 0) != 0) continue;
    const std::string name = key.substr(std::string_view("config.").size());
    const std::string where = fmt::format("{}: value0.\"{}\"", file, key);
    const auto as_int = [&]() -> int {
      if (!value.is_number_integer()) throw Error(fmt::format("{} = {} must be an integer", where, value.dump()));
      return value.get<int>();
    };
    const auto as_double = [&]() -> double {
      if (!value.is_number()) throw Error(fmt::format("{} = {} must be a number", where, value.dump()));
      return value.get<double>();
    };
    const auto as_bool = [&]() -> bool {
      if (!value.is_boolean()) throw Error(fmt::format("{} = {} must be true or false", where, value.dump()));
      return value.get<bool>();
    };
    const auto as_string = [&]() -> std::string {
      if (!value.is_string()) throw Error(fmt::format("{} = {} must be a string", where, value.dump()));
      return value.get<std::string>();
    };
    if (name == "vio_linearization_type") {
      const std::string type = as_string();
      if (type != "ABS_QR") {
        throw Error(fmt::format("{} = \"{}\" is not supported (only \"ABS_QR\", spec B.8)", where, type));
      }
    } else if (name == "vio_sqrt_marg") {
      if (!as_bool()) warnings.push_back(fmt::format("{} = false: only the square-root prior is implemented, ignored", where));
    } else if (name == "vio_max_states") {
      config.max_states = as_int();
    } else if (name == "vio_max_kfs") {
      config.max_kfs = as_int();
    } else if (name == "vio_min_frames_after_kf") {
      config.min_frames_after_kf = as_int();
    } else if (name == "vio_new_kf_keypoints_thresh") {
      config.new_kf_keypoints_thresh = as_double();
    } else if (name == "vio_max_iterations") {
      config.max_iterations = as_int();
    } else if (name == "vio_obs_std_dev") {
      config.obs_std_dev_px = as_double();
    } else if (name == "vio_obs_huber_thresh") {
      config.obs_huber_thresh_px = as_double();
    } else if (name == "vio_min_triangulation_dist") {
      config.min_triangulation_dist_m = as_double();
    } else if (name == "vio_enforce_realtime") {
      config.enforce_realtime = as_bool();
    } else if (name == "vio_lm_lambda_initial") {
      config.lm_lambda_initial = as_double();
    } else if (name == "vio_lm_lambda_min") {
      config.lm_lambda_min = as_double();
    } else if (name == "vio_lm_lambda_max") {
      config.lm_lambda_max = as_double();
    } else if (name == "vio_init_pose_weight") {
      config.init_pose_weight = as_double();
    } else if (name == "vio_init_ba_weight") {
      config.init_ba_weight = as_double();
    } else if (name == "vio_init_bg_weight") {
      config.init_bg_weight = as_double();
    } else if (name == "vio_marg_lost_landmarks") {
      config.marg_lost_landmarks = as_bool();
    } else if (name == "vio_kf_marg_feature_ratio") {
      config.kf_marg_feature_ratio = as_double();
    } else if (name == "vio_triangulate_with_all_cams") {
      config.triangulate_with_all_cams = as_bool();
    } else if (name == "vio_kf_marg_criteria") {
      const std::string criteria = as_string();
      if (criteria != "KF_MARG_DEFAULT") {
        warnings.push_back(fmt::format("{} = \"{}\" is not implemented, KF_MARG_DEFAULT is used", where, criteria));
      }
    } else if (name == "vio_use_lm" || name == "vio_scale_jacobian" || name == "vio_debug" ||
               name == "vio_extended_logging") {
      as_bool();  // read but unused by Basalt's square-root VIO too (spec B.8, B.10)
    } else if (name == "vio_outlier_threshold" || name == "vio_filter_iteration" ||
               name == "vio_lm_landmark_damping_variant" || name == "vio_lm_pose_damping_variant" ||
               name == "vio_covisibility_query_frequency") {
      as_double();  // in Basalt's files but not read by its VIO (spec B.10, E.2)
    } else {
      warnings.push_back(fmt::format("{}: unknown vio key, ignored", where));
    }
  }
  try {
    config.validate();
  } catch (const Error& e) {
    throw Error(fmt::format("{}: {}", file, e.what()));
  }
  if (warnings_out != nullptr) {
    warnings_out->insert(warnings_out->end(), warnings.begin(), warnings.end());
  } else {
    for (const std::string& w : warnings) fmt::print(stderr, "warning: {}\n", w);
  }
  return config;
}

void apply_lite_preset(BackendConfig& config) { config.max_kfs = 6; }

}  // namespace vkvio::backend
