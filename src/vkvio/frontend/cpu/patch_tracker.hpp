// SPDX-License-Identifier: BSD-3-Clause
// Patch-based inverse-compositional SE(2) KLT with forward-backward check.
// Every step is float32 and iterates the pattern points in storage order; the Vulkan frontend
// follows the same operation order (documented at each step in the .cpp) so that tracks agree
// to float rounding.
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <vector>

#include "vkvio/core/image.hpp"
#include "vkvio/core/se2.hpp"
#include "vkvio/frontend/cpu/image_pyramid.hpp"
#include "vkvio/frontend/frontend_config.hpp"
#include "vkvio/frontend/patch_pattern.hpp"

namespace vkvio::frontend::cpu {

/// Border of the bounds test used by every patch sample and by the tracked centre: a point is
/// inside when b ≤ x < W − b − 1 and b ≤ y < H − b − 1 (so the 4×4 gradient footprint fits).
inline constexpr float kPatchBorderPx = 2.0f;

inline bool in_bounds(const Image16& image, float x, float y, float border) {
  return x >= border && y >= border && x < static_cast<float>(image.width()) - border - 1.0f &&
         y < static_cast<float>(image.height()) - border - 1.0f;
}

/// Bilinear value at (x, y) (ix = trunc(x), weights from the fraction); the caller checks bounds.
float interpolate(const Image16& image, float x, float y);

/// Value and central-difference gradient of the bilinear interpolant at (x, y): {v, ∂v/∂x, ∂v/∂y}.
Eigen::Vector3f interpolate_with_gradient(const Image16& image, float x, float y);

/// A template patch on one pyramid level: mean-normalised values (−1 = sample out of
/// bounds) and the precomputed Gauss–Newton solver K = H⁻¹ Jᵀ of the normalised residual.
struct PatchTemplate {
  std::array<float, kMaxPatternPoints> normalized{};
  Eigen::Matrix<float, 3, static_cast<int>(kMaxPatternPoints)> solver = decltype(solver)::Zero();
  float mean = 0;
  int num_valid = 0;
  bool valid = false;
};

/// The templates of one point on levels 0 … levels.size() − 1, built at level-0 position
/// `center_px`. A successful track's backward pass builds exactly the templates the next frame's
/// forward pass needs (same image, same position), so the frontend keeps them with the point and
/// builds each template once instead of twice; results are bit-identical either way.
struct PointTemplates {
  Eigen::Vector2f center_px = Eigen::Vector2f::Zero();
  std::vector<PatchTemplate> levels;
};

/// Builds the template at `center_px` (level pixels). Returns false (and leaves `out.valid` false)
/// when the mean is ≤ float epsilon or anything is not finite.
bool build_patch_template(const Image16& level, const Eigen::Vector2f& center_px, const PatchPattern& pattern,
                          PatchTemplate& out);

/// Gauss–Newton on one level: exactly `max_iterations` inverse-compositional steps (no early
/// exit, as Basalt) refining `warp_inout` (patch frame → target level pixels). Returns false when
/// a step is invalid.
bool refine_on_level(const Image16& target_level, const PatchTemplate& patch, const PatchPattern& pattern,
                     int max_iterations, SE2f& warp_inout);

/// Coarse-to-fine tracking of `ref_px` (level 0) from `ref` into `target`, starting at `guess_px`,
/// over levels min(config.pyramid_levels, num_levels − 1) … 0, without the backward check.
/// `ref_templates`, when given and built at `ref_px` on `ref` for every level used, replaces
/// building them; `templates_out`, when given, receives the templates used.
std::optional<Eigen::Vector2f> track_point_one_way(const ImagePyramid& ref, const ImagePyramid& target,
                                                   const Eigen::Vector2f& ref_px, const Eigen::Vector2f& guess_px,
                                                   const FrontendConfig& config,
                                                   const PointTemplates* ref_templates = nullptr,
                                                   PointTemplates* templates_out = nullptr);

/// Forward–backward tracking: forward from `guess_px`; backward from the
/// forward result shifted back by (guess − ref); accepted if the recovered position is within
/// max_recovered_dist2_px2 (strict) of `ref_px`. The guess must lie in [0, w) × [0, h).
/// `ref_templates`: the point's templates on `ref` from the previous call (optional);
/// `target_templates_out`: receives the backward pass's templates on `target` at the result.
std::optional<Eigen::Vector2f> track_point(const ImagePyramid& ref, const ImagePyramid& target,
                                           const Eigen::Vector2f& ref_px, const Eigen::Vector2f& guess_px,
                                           const FrontendConfig& config, const PointTemplates* ref_templates = nullptr,
                                           PointTemplates* target_templates_out = nullptr);

}  // namespace vkvio::frontend::cpu
