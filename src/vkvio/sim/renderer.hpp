// SPDX-License-Identifier: BSD-3-Clause
// Ray casting of a scene through a camera model. Each camera's rays are unprojected once with the
// exact (double) model and kept as a table, so a frame costs only the ray-scene tests and texture
// lookups. Anti-aliasing: textures are mip-mapped by each ray's footprint, and pixels on a
// silhouette or a face boundary (or the lens domain's rim) are re-cast with N×N exact sub-rays;
// optionally every pixel is supersampled.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "vkvio/camera/camera_model.hpp"
#include "vkvio/core/image.hpp"
#include "vkvio/core/se3.hpp"
#include "vkvio/sim/scene.hpp"

namespace vkvio::sim {

struct RenderQuality {
  int supersample = 1;   ///< N×N rays in every pixel (1: one ray at the pixel centre)
  int edge_samples = 3;  ///< N×N rays in edge pixels when supersample is 1 (1: no edge pass)
};

/// The rays of one camera, made once (the costly part: the model's unprojection per sub-pixel).
class CameraRays {
 public:
  CameraRays(const camera::CameraModel<double>& model, int width, int height, const RenderQuality& quality);

  [[nodiscard]] int width() const { return width_; }
  [[nodiscard]] int height() const { return height_; }
  [[nodiscard]] const camera::CameraModel<double>& model() const { return model_; }
  [[nodiscard]] const RenderQuality& quality() const { return quality_; }
  /// Fraction of pixels with at least one ray inside the model's domain.
  [[nodiscard]] double valid_fraction() const;
  /// Per pixel: 1 where at least one of its rays is inside the model's domain.
  [[nodiscard]] const std::vector<uint8_t>& valid_mask() const { return valid_; }

  /// Renders radiance (grey levels before exposure and noise, 0 outside the lens domain) seen
  /// from `T_world_cam`.
  [[nodiscard]] std::vector<float> render(const Scene& scene, const SE3d& T_world_cam) const;

 private:
  /// A sub-pixel ray from the pixel-centre table (edge pass, --ss 1 only); false near the rim.
  bool interpolated_ray(int x, int y, float ox, float oy, Eigen::Vector3f& out) const;

  camera::CameraModel<double> model_;
  int width_, height_;
  RenderQuality quality_;
  int samples_per_pixel_;
  std::vector<Eigen::Vector3f> bearings_;  ///< samples_per_pixel_ per pixel, row-major; 0 = no ray
  std::vector<float> footprint_rad_;       ///< per pixel: angle one sample covers
  std::vector<uint8_t> valid_;
  bool forward_only_ = true;  ///< every ray has z > 0: boxes behind the camera are culled
};

/// Exposure: grey = clamp(round(radiance·gain + σ·n)), n approximately normal from a hash of
/// (noise_key, pixel); pixels outside the lens domain (`valid_mask` 0) stay black.
Image8 expose(const std::vector<float>& radiance, const std::vector<uint8_t>& valid_mask, int width, int height,
              float gain, float noise_sigma, uint64_t noise_key);

}  // namespace vkvio::sim
