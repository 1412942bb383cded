// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/frontend/frontend_config.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string_view>

#include "vkvio/core/config_json.hpp"
#include "vkvio/core/error.hpp"
#include "vkvio/frontend/cell_grid.hpp"
#include "vkvio/frontend/patch_pattern.hpp"

namespace vkvio::frontend {
namespace {

void require(bool ok, std::string_view field, const std::string& message) {
  if (!ok) throw Error(fmt::format("frontend config: {} {}", field, message));
}

MatchingGuess matching_guess_from_name(const std::string& name, const std::string& where) {
  if (name == "SAME_PIXEL") return MatchingGuess::SamePixel;
  if (name == "REPROJ_FIX_DEPTH") return MatchingGuess::ReprojectFixedDepth;
  if (name == "REPROJ_AVG_DEPTH") return MatchingGuess::ReprojectAverageDepth;
  throw Error(fmt::format("{} = \"{}\" is not supported (expected SAME_PIXEL, REPROJ_FIX_DEPTH or REPROJ_AVG_DEPTH)",
                          where, name));
}

}  // namespace

std::string_view matching_guess_name(MatchingGuess guess) {
  switch (guess) {
    case MatchingGuess::SamePixel: return "SAME_PIXEL";
    case MatchingGuess::ReprojectFixedDepth: return "REPROJ_FIX_DEPTH";
    case MatchingGuess::ReprojectAverageDepth: return "REPROJ_AVG_DEPTH";
  }
  return "?";
}

void FrontendConfig::validate() const {
  // 0 levels leaves KLT the full-resolution image only: its few-pixel basin loses every track
  // between frames (measured on EuRoC: 0 landmarks in every frame).
  require(pyramid_levels >= 1 && pyramid_levels <= 8, "optical_flow_levels",
          fmt::format("= {} is outside [1, 8]", pyramid_levels));
  require(
      detection_grid_size_px >= 8, "optical_flow_detection_grid_size",
      fmt::format("= {} must be at least 8 px (FAST needs a 3 px margin inside each cell)", detection_grid_size_px));
  require(detection_num_points_cell >= 1 && detection_num_points_cell <= 1024, "optical_flow_detection_num_points_cell",
          fmt::format("= {} is outside [1, 1024]", detection_num_points_cell));
  require(detection_min_threshold >= 1 && detection_min_threshold <= 255, "optical_flow_detection_min_threshold",
          fmt::format("= {} is outside [1, 255]", detection_min_threshold));
  require(detection_max_threshold >= detection_min_threshold && detection_max_threshold <= 255,
          "optical_flow_detection_max_threshold",
          fmt::format("= {} must be in [min_threshold = {}, 255]", detection_max_threshold, detection_min_threshold));
  require(detection_border_px >= 0, "detection_border_px", fmt::format("= {} must be >= 0", detection_border_px));
  require(std::isfinite(image_safe_radius_px) && image_safe_radius_px >= 0, "optical_flow_image_safe_radius",
          fmt::format("= {} must be >= 0 (0 = off)", image_safe_radius_px));
  require(find_patch_pattern(patch_pattern) != nullptr, "optical_flow_pattern",
          fmt::format("= {} is not supported (expected 24, 50, 51 or 52)", patch_pattern));
  require(max_iterations >= 1 && max_iterations <= 100, "optical_flow_max_iterations",
          fmt::format("= {} is outside [1, 100]", max_iterations));
  require(std::isfinite(max_recovered_dist2_px2) && max_recovered_dist2_px2 > 0, "optical_flow_max_recovered_dist2",
          fmt::format("= {} must be > 0", max_recovered_dist2_px2));
  require(std::isfinite(epipolar_error) && epipolar_error > 0, "optical_flow_epipolar_error",
          fmt::format("= {} must be > 0", epipolar_error));
  require(std::isfinite(duplicate_track_radius_px) && duplicate_track_radius_px >= 0,
          "optical_flow_duplicate_track_radius", fmt::format("= {} must be >= 0 (0 = off)", duplicate_track_radius_px));
  require(std::isfinite(matching_default_depth_m) && matching_default_depth_m > 0,
          "optical_flow_matching_default_depth", fmt::format("= {} m must be > 0", matching_default_depth_m));
  require(skip_frames >= 1, "optical_flow_skip_frames", fmt::format("= {} must be >= 1", skip_frames));
  require(num_threads >= 0, "num_threads", fmt::format("= {} must be >= 0 (0 = all cores)", num_threads));
  for (std::size_t cam = 0; cam < masks.size(); ++cam) {
    for (std::size_t i = 0; i < masks[cam].size(); ++i) {
      const MaskRect& m = masks[cam][i];
      require(
          std::isfinite(m.x) && std::isfinite(m.y) && std::isfinite(m.w) && std::isfinite(m.h) && m.w >= 0 && m.h >= 0,
          fmt::format("masks[{}][{}]", cam, i),
          fmt::format("= ({}, {}, {}, {}) needs finite x, y and w, h >= 0", m.x, m.y, m.w, m.h));
    }
  }
}

FrontendConfig load_frontend_config(const std::filesystem::path& path, std::vector<std::string>* warnings_out) {
  const std::string file = path.string();
  const nlohmann::json values = read_basalt_config_values(path, "frontend config");
  std::vector<std::string> warnings;
  FrontendConfig config;
  constexpr std::string_view kPrefix = "config.optical_flow_";
  for (const auto& [key, value] : values.items()) {
    if (key.rfind(kPrefix, 0) != 0) continue;  // vio_*, mapper_*, ...: not the frontend's
    const std::string name = key.substr(std::string_view("config.").size());
    const ConfigField field(file, key, value);
    const std::string& where = field.where();
    if (name == "optical_flow_type") {
      const std::string type = field.as_string();
      if (type != "frame_to_frame") {
        throw Error(fmt::format("{} = \"{}\" is not supported (only \"frame_to_frame\")", where, type));
      }
    } else if (name == "optical_flow_detection_grid_size") {
      config.detection_grid_size_px = field.as_int();
    } else if (name == "optical_flow_detection_num_points_cell") {
      config.detection_num_points_cell = field.as_int();
    } else if (name == "optical_flow_detection_min_threshold") {
      config.detection_min_threshold = field.as_int();
    } else if (name == "optical_flow_detection_max_threshold") {
      config.detection_max_threshold = field.as_int();
    } else if (name == "optical_flow_detection_nonoverlap") {
      config.detection_nonoverlap = field.as_bool();
    } else if (name == "optical_flow_image_safe_radius") {
      config.image_safe_radius_px = static_cast<float>(field.as_number());
    } else if (name == "optical_flow_max_recovered_dist2") {
      config.max_recovered_dist2_px2 = static_cast<float>(field.as_number());
    } else if (name == "optical_flow_pattern") {
      config.patch_pattern = field.as_int();
    } else if (name == "optical_flow_max_iterations") {
      config.max_iterations = field.as_int();
    } else if (name == "optical_flow_epipolar_error") {
      config.epipolar_error = static_cast<float>(field.as_number());
    } else if (name == "optical_flow_levels") {
      config.pyramid_levels = field.as_int();
    } else if (name == "optical_flow_skip_frames") {
      config.skip_frames = field.as_int();
    } else if (name == "optical_flow_matching_guess_type") {
      config.matching_guess = matching_guess_from_name(field.as_string(), where);
    } else if (name == "optical_flow_matching_default_depth") {
      config.matching_default_depth_m = field.as_number();
    } else if (name == "optical_flow_duplicate_track_radius") {  // VkVIO's own key (Basalt keeps duplicates)
      config.duplicate_track_radius_px = static_cast<float>(field.as_number());
    } else if (name == "optical_flow_predict_with_imu") {
      config.predict_with_imu = field.as_bool();
    } else if (name == "optical_flow_recall_enable") {
      if (field.as_bool())
        warnings.push_back(fmt::format("{} = true: landmark recall is not implemented, ignored", where));
    } else if (name.rfind("optical_flow_recall_", 0) == 0) {
      // Parameters of the (unimplemented) recall; meaningless while recall is off.
    } else {
      warnings.push_back(fmt::format("{}: unknown optical_flow key, ignored", where));
    }
  }
  validate_config_file(file, [&] { config.validate(); });
  report_config_warnings(warnings, warnings_out);
  return config;
}

void check_frontend_config(const FrontendConfig& config, const camera::Calibration& calibration,
                           std::string_view source, InputFindings& out) {
  const std::string file = source.empty() ? std::string("frontend config") : std::string(source);
  for (std::size_t cam = 0; cam < calibration.resolution.size(); ++cam) {
    const int w = calibration.resolution[cam].x(), h = calibration.resolution[cam].y();
    if (w <= 0 || h <= 0) continue;  // the calibration check reports it
    const CellGrid grid = make_cell_grid(w, h, config.detection_grid_size_px);
    if (grid.num_cells() == 0) {
      out.error(
          fmt::format("{}: value0.config.optical_flow_detection_grid_size = {} px is larger than camera {}'s {}x{} "
                      "image: no detection cell fits, nothing is ever detected",
                      file, config.detection_grid_size_px, cam, w, h));
    }
    if (2 * config.detection_border_px >= std::min(w, h)) {
      out.error(fmt::format("{}: detection border {} px leaves nothing of camera {}'s {}x{} image", file,
                            config.detection_border_px, cam, w, h));
    }
    // The top level must still hold a patch (radius 3) with room to move.
    constexpr int kMinTopLevelPx = 16;
    const int top_px = std::min(w, h) >> std::clamp(config.pyramid_levels, 0, 30);
    if (top_px < kMinTopLevelPx) {
      out.forcible_error(
          fmt::format("{}: value0.config.optical_flow_levels = {} shrinks camera {}'s {}x{} image to {} px "
                      "at the top level (< {} px: too small to track a patch)",
                      file, config.pyramid_levels, cam, w, h, top_px, kMinTopLevelPx));
    }
    if (cam < config.masks.size()) {
      for (const MaskRect& m : config.masks[cam]) {
        if (m.x <= 0 && m.y <= 0 && m.x + m.w >= static_cast<float>(w) && m.y + m.h >= static_cast<float>(h)) {
          out.forcible_error(
              fmt::format("{}: a mask ({}, {}, {}, {}) covers all of camera {}'s {}x{} image: it is blind", file, m.x,
                          m.y, m.w, m.h, cam, w, h));
        }
      }
    }
  }
  if (config.image_safe_radius_px > 0 &&
      config.image_safe_radius_px < 0.5f * static_cast<float>(config.detection_grid_size_px)) {
    out.forcible_error(
        fmt::format("{}: value0.config.optical_flow_image_safe_radius = {} px is less than half a {} px "
                    "detection cell: almost nothing of the image is kept",
                    file, config.image_safe_radius_px, config.detection_grid_size_px));
  }
}

void apply_lite_preset(FrontendConfig& config) {
  config.detection_min_threshold = 20;
  config.detection_grid_size_px = 82;
  config.max_iterations = 3;
}

}  // namespace vkvio::frontend
