// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/frontend/cpu/patch_tracker.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>

#include "vkvio/core/error.hpp"
#include "vkvio/core/se2.hpp"

namespace vkvio::frontend::cpu {
namespace {

constexpr float kEpsilon = std::numeric_limits<float>::epsilon();
/// Steps at least this large (any component) mean the solve blew up.
constexpr float kMaxIncrement = 1e6f;

const PatchPattern& pattern_of(const FrontendConfig& config) {
  const PatchPattern* pattern = find_patch_pattern(config.patch_pattern);
  VKVIO_ENSURE(pattern != nullptr, "unknown patch pattern {}", config.patch_pattern);
  return *pattern;
}

inline float pixel(const Image16& image, int x, int y) { return static_cast<float>(image(x, y)); }

}  // namespace

// Operation order (kept identical in the Vulkan shader): ix = int(x), dx = x − ix, ddx = 1 − dx,
// v = ddx·ddy·I(ix,iy) + ddx·dy·I(ix,iy+1) + dx·ddy·I(ix+1,iy) + dx·dy·I(ix+1,iy+1), left to right.
float interpolate(const Image16& image, float x, float y) {
  const int ix = static_cast<int>(x);
  const int iy = static_cast<int>(y);
  const float dx = x - static_cast<float>(ix);
  const float dy = y - static_cast<float>(iy);
  const float ddx = 1.0f - dx;
  const float ddy = 1.0f - dy;
  return ddx * ddy * pixel(image, ix, iy) + ddx * dy * pixel(image, ix, iy + 1) + dx * ddy * pixel(image, ix + 1, iy) +
         dx * dy * pixel(image, ix + 1, iy + 1);
}

// The gradient is the central difference of the bilinear interpolant, all four interpolants
// sharing the fractional weights of (x, y): gx = 0.5·(v(x+1, y) − v(x−1, y)), same for y.
Eigen::Vector3f interpolate_with_gradient(const Image16& image, float x, float y) {
  const int ix = static_cast<int>(x);
  const int iy = static_cast<int>(y);
  const float dx = x - static_cast<float>(ix);
  const float dy = y - static_cast<float>(iy);
  const float ddx = 1.0f - dx;
  const float ddy = 1.0f - dy;
  const float w00 = ddx * ddy, w01 = ddx * dy, w10 = dx * ddy, w11 = dx * dy;
  auto at = [&](int ox, int oy) {
    return w00 * pixel(image, ix + ox, iy + oy) + w01 * pixel(image, ix + ox, iy + oy + 1) +
           w10 * pixel(image, ix + ox + 1, iy + oy) + w11 * pixel(image, ix + ox + 1, iy + oy + 1);
  };
  const float value = at(0, 0);
  const float gx = 0.5f * (at(1, 0) - at(-1, 0));
  const float gy = 0.5f * (at(0, 1) - at(0, -1));
  return {value, gx, gy};
}

bool build_patch_template(const Image16& level, const Eigen::Vector2f& center_px, const PatchPattern& pattern,
                          PatchTemplate& out) {
  out.valid = false;
  const int n_points = pattern.num_points;
  std::array<float, kMaxPatternPoints> values{};
  Eigen::Matrix<float, 3, static_cast<int>(kMaxPatternPoints)> j_raw;
  j_raw.setZero();
  float sum = 0;
  int num_valid = 0;
  Eigen::Vector3f sum_j_raw = Eigen::Vector3f::Zero();
  for (int i = 0; i < n_points; ++i) {
    const PatternPoint& o = pattern.offsets_px[static_cast<std::size_t>(i)];
    const float px = center_px.x() + o.x;
    const float py = center_px.y() + o.y;
    if (!in_bounds(level, px, py, kPatchBorderPx)) {
      values[static_cast<std::size_t>(i)] = -1.0f;
      continue;
    }
    const Eigen::Vector3f vg = interpolate_with_gradient(level, px, py);
    values[static_cast<std::size_t>(i)] = vg[0];
    // d(sample)/d(tx, ty, θ) at the identity: gradient · [[1, 0, −o_y], [0, 1, o_x]].
    j_raw.col(i) = Eigen::Vector3f(vg[1], vg[2], -o.y * vg[1] + o.x * vg[2]);
    sum += vg[0];
    sum_j_raw += j_raw.col(i);
    ++num_valid;
  }
  if (num_valid == 0) return false;
  const float mean = sum / static_cast<float>(num_valid);
  if (!(mean > kEpsilon)) return false;

  // Jacobian of the mean-normalised value n·v_i / S, which also moves with every other sample.
  const float scale = static_cast<float>(num_valid) / sum;
  Eigen::Matrix<float, 3, static_cast<int>(kMaxPatternPoints)> jac;
  jac.setZero();
  Eigen::Matrix3f hessian = Eigen::Matrix3f::Zero();
  for (int i = 0; i < n_points; ++i) {
    const float v = values[static_cast<std::size_t>(i)];
    if (v < 0) {
      out.normalized[static_cast<std::size_t>(i)] = -1.0f;
      continue;
    }
    out.normalized[static_cast<std::size_t>(i)] = v / mean;
    jac.col(i) = scale * (j_raw.col(i) - (v / sum) * sum_j_raw);
    hessian += jac.col(i) * jac.col(i).transpose();
  }
  // Basalt solves H X = I with Eigen's LDLT (diagonal pivoting; zero pivots give zero rows), so a
  // degenerate direction (an edge) stays put instead of exploding: kept for behavioural parity.
  const Eigen::Matrix3f hessian_inv = hessian.ldlt().solve(Eigen::Matrix3f::Identity());
  out.solver = hessian_inv * jac;
  for (int i = n_points; i < static_cast<int>(kMaxPatternPoints); ++i)
    out.normalized[static_cast<std::size_t>(i)] = -1.0f;
  out.mean = mean;
  out.num_valid = num_valid;
  if (!out.solver.allFinite()) return false;
  for (int i = 0; i < n_points; ++i) {
    if (!std::isfinite(out.normalized[static_cast<std::size_t>(i)])) return false;
  }
  out.valid = true;
  return true;
}

bool refine_on_level(const Image16& target_level, const PatchTemplate& patch, const PatchPattern& pattern,
                     int max_iterations, SE2f& warp) {
  const int n_points = pattern.num_points;
  for (int iteration = 0; iteration < max_iterations; ++iteration) {
    const Eigen::Matrix2f rotation = warp.rotation_matrix();
    const Eigen::Vector2f& t = warp.translation();
    std::array<float, kMaxPatternPoints> samples{};
    float sum = 0;
    int num_in = 0;
    for (int i = 0; i < n_points; ++i) {
      const PatternPoint& o = pattern.offsets_px[static_cast<std::size_t>(i)];
      const float qx = rotation(0, 0) * o.x + rotation(0, 1) * o.y + t.x();
      const float qy = rotation(1, 0) * o.x + rotation(1, 1) * o.y + t.y();
      if (!in_bounds(target_level, qx, qy, kPatchBorderPx)) {
        samples[static_cast<std::size_t>(i)] = -1.0f;
        continue;
      }
      const float w = interpolate(target_level, qx, qy);
      samples[static_cast<std::size_t>(i)] = w;
      sum += w;
      ++num_in;
    }
    if (!(sum >= kEpsilon)) return false;
    // Residuals only where both template and target sample exist, normalised by the target mean.
    const float scale = static_cast<float>(num_in) / sum;
    Eigen::Matrix<float, static_cast<int>(kMaxPatternPoints), 1> residual;
    residual.setZero();
    int num_residuals = 0;
    for (int i = 0; i < n_points; ++i) {
      const float w = samples[static_cast<std::size_t>(i)];
      const float d = patch.normalized[static_cast<std::size_t>(i)];
      if (w >= 0 && d >= 0) {
        residual[i] = w * scale - d;
        ++num_residuals;
      }
    }
    if (num_residuals <= n_points / 2) return false;
    const Eigen::Vector3f increment = -(patch.solver * residual);
    if (!increment.allFinite() || increment.cwiseAbs().maxCoeff() >= kMaxIncrement) return false;
    warp = warp * SE2f::exp(increment);
    if (!in_bounds(target_level, warp.translation().x(), warp.translation().y(), kPatchBorderPx)) return false;
  }
  return true;
}

std::optional<Eigen::Vector2f> track_point_one_way(const ImagePyramid& ref, const ImagePyramid& target,
                                                   const Eigen::Vector2f& ref_px, const Eigen::Vector2f& guess_px,
                                                   const FrontendConfig& config, const PointTemplates* ref_templates,
                                                   PointTemplates* templates_out) {
  const PatchPattern& pattern = pattern_of(config);
  const int top = std::min({config.pyramid_levels, ref.num_levels() - 1, target.num_levels() - 1});
  if (top < 0) return std::nullopt;
  // The guess keeps only its translation; the rotation found on a coarse level
  // carries on to the finer ones. Between levels the translation is in level-0 pixels.
  SE2f warp(0.0f, guess_px);
  const bool use_cache = ref_templates != nullptr && ref_templates->center_px == ref_px &&
                         static_cast<int>(ref_templates->levels.size()) == top + 1;
  PatchTemplate local;
  if (templates_out != nullptr) {
    templates_out->center_px = ref_px;
    templates_out->levels.resize(static_cast<std::size_t>(top) + 1);
  }
  for (int level = top; level >= 0; --level) {
    const float scale = static_cast<float>(1 << level);
    warp.translation() /= scale;
    const PatchTemplate* patch = nullptr;
    if (use_cache) {
      patch = &ref_templates->levels[static_cast<std::size_t>(level)];
      if (!patch->valid) return std::nullopt;
      if (templates_out != nullptr) templates_out->levels[static_cast<std::size_t>(level)] = *patch;
    } else {
      PatchTemplate& built = templates_out != nullptr ? templates_out->levels[static_cast<std::size_t>(level)] : local;
      if (!build_patch_template(ref.level(level), ref_px / scale, pattern, built)) return std::nullopt;
      patch = &built;
    }
    if (!refine_on_level(target.level(level), *patch, pattern, config.max_iterations, warp)) return std::nullopt;
    warp.translation() *= scale;
  }
  return warp.translation();
}

std::optional<Eigen::Vector2f> track_point(const ImagePyramid& ref, const ImagePyramid& target,
                                           const Eigen::Vector2f& ref_px, const Eigen::Vector2f& guess_px,
                                           const FrontendConfig& config, const PointTemplates* ref_templates,
                                           PointTemplates* target_templates_out) {
  if (target.empty()) return std::nullopt;
  const Image16& target0 = target.level(0);
  if (!(guess_px.x() >= 0 && guess_px.y() >= 0 && guess_px.x() < static_cast<float>(target0.width()) &&
        guess_px.y() < static_cast<float>(target0.height()))) {
    return std::nullopt;
  }
  const std::optional<Eigen::Vector2f> forward =
      track_point_one_way(ref, target, ref_px, guess_px, config, ref_templates);
  if (!forward) return std::nullopt;
  const Eigen::Vector2f offset = guess_px - ref_px;
  const std::optional<Eigen::Vector2f> backward =
      track_point_one_way(target, ref, *forward, *forward - offset, config, nullptr, target_templates_out);
  if (!backward) return std::nullopt;
  if (!((ref_px - *backward).squaredNorm() < config.max_recovered_dist2_px2)) return std::nullopt;
  return forward;
}

}  // namespace vkvio::frontend::cpu
