// SPDX-License-Identifier: BSD-3-Clause
// Every frontend parameter, with Basalt's EuRoC defaults. The JSON reader
// accepts Basalt's `config.optical_flow_*` names.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "vkvio/camera/calibration.hpp"
#include "vkvio/core/input_findings.hpp"

namespace vkvio::frontend {

/// Axis-aligned rectangle in level-0 pixels where nothing is detected or tracked: x ≤ px < x+w.
struct MaskRect {
  float x = 0, y = 0, w = 0, h = 0;
  [[nodiscard]] bool contains(float px, float py) const { return px >= x && px < x + w && py >= y && py < y + h; }
};

enum class MatchingGuess { SamePixel, ReprojectFixedDepth, ReprojectAverageDepth };
enum class VulkanVariant { Auto, Subgroup, Shared };

struct FrontendConfig {
  // Pyramid
  int pyramid_levels = 3;  ///< reduced levels (optical_flow_levels); 4 images in all
  // Detection
  int detection_grid_size_px = 50;    ///< optical_flow_detection_grid_size
  int detection_num_points_cell = 1;  ///< k, the points kept per empty cell
  int detection_max_threshold = 40;   ///< first FAST threshold (8-bit grey levels)
  int detection_min_threshold = 5;    ///< thresholds halve until below this
  int detection_border_px = 19;       ///< Basalt's EDGE_THRESHOLD
  float image_safe_radius_px = 0;     ///< 0 = off; else reject points this far from the centre
  bool detection_nonoverlap = true;   ///< detect in other cameras' cells cam0 does not see
  // Tracking
  int patch_pattern = 51;                 ///< 24, 50, 51 or 52
  int max_iterations = 5;                 ///< Gauss-Newton iterations per level
  float max_recovered_dist2_px2 = 0.04f;  ///< forward-backward check, level-0 px²
  // Matching
  float epipolar_error = 0.005f;  ///< |f0ᵀ E f1| threshold
  /// Cameras ≥ 1: a track this close to a stronger one is dropped (duplicate_tracks.hpp); 0 = keep
  /// every one, as Basalt. Not a Basalt key: VkVIO's own (config.optical_flow_duplicate_track_radius),
  /// so that a still camera stays bounded.
  float duplicate_track_radius_px = 1.0f;
  MatchingGuess matching_guess = MatchingGuess::SamePixel;
  double matching_default_depth_m = 2.0;
  int skip_frames = 1;           ///< output every n-th frame (the odometry applies it)
  bool predict_with_imu = true;  ///< optical_flow_predict_with_imu, for the odometry
  // Per-camera masks (index = camera).
  std::vector<std::vector<MaskRect>> masks;
  // Execution
  int num_threads = 0;  ///< 0 = all cores (TBB), 1 = single thread
  VulkanVariant vulkan_variant = VulkanVariant::Auto;
  std::string vulkan_device;  ///< Vulkan frontend: device index or name substring, "" = best
  /// Vulkan frontend: a tiny dispatch every few ms between frames, so that a GPU that lowers its
  /// clock when idle runs frames at its working clock (vulkan/keep_warm.hpp; costs power; off).
  bool vulkan_keep_warm = false;

  /// Throws vkvio::Error naming the bad field.
  void validate() const;
};

/// Reads Basalt's config JSON (top-level "value0" with "config.optical_flow_*" keys; the
/// Monado-fork keys too, docs/rigs.md). Keys it does not set keep their defaults; "config.vio_*",
/// "config.mapper_*" and other sections are ignored. Unknown or unsupported optical_flow keys are
/// appended to `warnings_out` as one line each, or printed to stderr when it is null. Throws
/// vkvio::Error naming the file and key for unreadable JSON, wrong types or invalid values.
FrontendConfig load_frontend_config(const std::filesystem::path& path,
                                    std::vector<std::string>* warnings_out = nullptr);

/// Checks `config` against the rig it runs on (what validate() cannot know): a detection cell
/// larger than an image (no cell, nothing detected), a border or a mask that leaves nothing, a
/// pyramid deeper than the image. Appends one finding per problem naming `source` (the config file,
/// or "" for the defaults) and the key.
void check_frontend_config(const FrontendConfig& config, const camera::Calibration& calibration,
                           std::string_view source, InputFindings& out);

/// The `lite` preset: fewer, stronger points for small devices (FAST min threshold 20, 82 px cells,
/// 3 Gauss–Newton iterations per level), the paper's VkVIO-lite. What it costs in ATE and RTE, and
/// why no other cell size replaces it: BENCHMARKS.md, "The lite preset's trade-off curve".
void apply_lite_preset(FrontendConfig& config);

std::string_view matching_guess_name(MatchingGuess guess);  ///< Basalt's names, e.g. "SAME_PIXEL"

}  // namespace vkvio::frontend
