// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/sim/renderer.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "vkvio/core/error.hpp"
#include "vkvio/sim/random.hpp"

namespace vkvio::sim {
namespace {

/// Sub-sample offsets of an N×N grid inside a pixel (centred on the pixel centre).
float sub_offset(int i, int n) { return (static_cast<float>(i) + 0.5f) / static_cast<float>(n) - 0.5f; }

bool unproject_f(const camera::CameraModel<double>& model, double x, double y, Eigen::Vector3f& out) {
  Eigen::Vector3d b;
  if (!model.unproject(Eigen::Vector2d(x, y), b) || !b.allFinite()) return false;
  out = b.normalized().cast<float>();
  return true;
}

/// log2 for the mip level only: exponent bits plus a quadratic in the mantissa (error < 0.005).
inline float fast_log2(float x) {
  uint32_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  const float exponent = static_cast<float>(static_cast<int>((bits >> 23) & 255u) - 127);
  bits = (bits & 0x007FFFFFu) | 0x3F800000u;
  float m;
  std::memcpy(&m, &bits, sizeof m);
  return exponent + (-0.34484843f * m + 2.02466578f) * m - 1.67487759f;
}

/// The boxes and planes that can be in view: those with a corner in front of the camera, when the
/// camera sees only forward (every ray with z > 0). Fewer tests per ray, same image.
Scene cull_scene(const Scene& scene, const SE3d& T_world_cam, bool forward_only) {
  Scene visible = scene;
  if (!forward_only) return visible;
  const SE3d T_cam_world = T_world_cam.inverse();
  auto in_front = [&](const Eigen::Vector3f& p) { return (T_cam_world * p.cast<double>()).z() > 0.0; };
  visible.boxes.clear();
  for (const Box& b : scene.boxes) {
    bool front = false;
    for (int corner = 0; corner < 8 && !front; ++corner) {
      front = in_front(Eigen::Vector3f(corner & 1 ? b.max.x() : b.min.x(), corner & 2 ? b.max.y() : b.min.y(),
                                       corner & 4 ? b.max.z() : b.min.z()));
    }
    if (front) visible.boxes.push_back(b);
  }
  visible.planes.clear();
  for (const Plane& p : scene.planes) {
    if (in_front(p.origin) || in_front(p.origin + p.u_axis) || in_front(p.origin + p.v_axis) ||
        in_front(p.origin + p.u_axis + p.v_axis)) {
      visible.planes.push_back(p);
    }
  }
  return visible;
}

struct RayCaster {
  const Scene& scene;
  Eigen::Matrix3f R;
  Eigen::Vector3f origin;

  /// Radiance along the camera-frame bearing `b` whose sample covers `footprint_rad`.
  float shade(const Eigen::Vector3f& b, float footprint_rad, int* surface_out = nullptr) const {
    const Eigen::Vector3f d = R * b;
    const RayHit hit = scene.intersect(origin, d);
    if (surface_out != nullptr) *surface_out = hit.surface;
    const Surface& s = scene.surfaces[static_cast<std::size_t>(hit.surface)];
    // Footprint in texels: distance·angle, stretched at grazing incidence (√cos: between the
    // isotropic and the fully stretched footprint, so grazing floors blur a little, not a lot).
    const float texels = hit.t_m * footprint_rad * s.texels_per_m / std::sqrt(std::max(hit.cos_incidence, 0.02f));
    const float lod = texels > 1.0f ? fast_log2(texels) : 0.0f;
    return s.brightness * scene.textures[static_cast<std::size_t>(s.texture)]->sample(hit.u, hit.v, lod);
  }
};

}  // namespace

CameraRays::CameraRays(const camera::CameraModel<double>& model, int width, int height, const RenderQuality& quality)
    : model_(model), width_(width), height_(height), quality_(quality) {
  if (width <= 0 || height <= 0) throw make_error("camera resolution {}x{} is not positive", width, height);
  if (quality.supersample < 1 || quality.supersample > 8) {
    throw make_error("supersampling {} is outside 1..8", quality.supersample);
  }
  if (quality.edge_samples < 1 || quality.edge_samples > 8) {
    throw make_error("edge samples {} are outside 1..8", quality.edge_samples);
  }
  const int n = quality.supersample;
  samples_per_pixel_ = n * n;
  bearings_.assign(static_cast<std::size_t>(width) * height * samples_per_pixel_, Eigen::Vector3f::Zero());
  footprint_rad_.assign(static_cast<std::size_t>(width) * height, 0.0f);
  valid_.assign(static_cast<std::size_t>(width) * height, 0);
  tbb::parallel_for(0, height, [&](int y) {
    for (int x = 0; x < width; ++x) {
      const std::size_t pixel = static_cast<std::size_t>(y) * width + x;
      for (int sy = 0; sy < n; ++sy) {
        for (int sx = 0; sx < n; ++sx) {
          Eigen::Vector3f b;
          if (unproject_f(model_, x + sub_offset(sx, n), y + sub_offset(sy, n), b)) {
            bearings_[pixel * samples_per_pixel_ + static_cast<std::size_t>(sy * n + sx)] = b;
            valid_[pixel] = 1;
          }
        }
      }
      // The angle a pixel subtends, from the rays one pixel right and down (the larger).
      Eigen::Vector3f c, r, d;
      if (unproject_f(model_, x, y, c)) {
        float angle = 0.0f;
        if (unproject_f(model_, x + 1.0, y, r)) angle = std::max(angle, std::acos(std::min(1.0f, c.dot(r))));
        if (unproject_f(model_, x, y + 1.0, d)) angle = std::max(angle, std::acos(std::min(1.0f, c.dot(d))));
        footprint_rad_[pixel] = angle / static_cast<float>(n);
      }
    }
  });
  forward_only_ = true;
  for (const Eigen::Vector3f& b : bearings_) {
    if (b.squaredNorm() > 0.0f && b.z() <= 0.0f) forward_only_ = false;
  }
}

bool CameraRays::interpolated_ray(int x, int y, float ox, float oy, Eigen::Vector3f& out) const {
  // Bilinear between the exact rays of the four pixel centres around (x + ox, y + oy): the
  // bearing field is smooth, so inside one pixel this is exact to second order (≪ 0.01 px).
  const int x0 = ox < 0.0f ? x - 1 : x, y0 = oy < 0.0f ? y - 1 : y;
  if (x0 < 0 || y0 < 0 || x0 + 1 >= width_ || y0 + 1 >= height_) return false;
  const float fx = ox < 0.0f ? 1.0f + ox : ox, fy = oy < 0.0f ? 1.0f + oy : oy;
  const std::size_t i = static_cast<std::size_t>(y0) * width_ + x0;
  const Eigen::Vector3f& a = bearings_[i];
  const Eigen::Vector3f& b = bearings_[i + 1];
  const Eigen::Vector3f& c = bearings_[i + static_cast<std::size_t>(width_)];
  const Eigen::Vector3f& d = bearings_[i + static_cast<std::size_t>(width_) + 1];
  if (a.squaredNorm() == 0.0f || b.squaredNorm() == 0.0f || c.squaredNorm() == 0.0f || d.squaredNorm() == 0.0f) {
    return false;
  }
  out = ((1 - fy) * ((1 - fx) * a + fx * b) + fy * ((1 - fx) * c + fx * d)).normalized();
  return true;
}

double CameraRays::valid_fraction() const {
  std::size_t valid = 0;
  for (uint8_t v : valid_) valid += v;
  return static_cast<double>(valid) / static_cast<double>(valid_.size());
}

std::vector<float> CameraRays::render(const Scene& scene, const SE3d& T_world_cam) const {
  const Scene visible = cull_scene(scene, T_world_cam, forward_only_);
  const RayCaster caster{visible, T_world_cam.rotation_matrix().cast<float>(), T_world_cam.translation().cast<float>()};
  const std::size_t num_pixels = static_cast<std::size_t>(width_) * height_;
  std::vector<float> radiance(num_pixels, 0.0f);
  const bool edge_pass = samples_per_pixel_ == 1 && quality_.edge_samples > 1;
  std::vector<int> surface(edge_pass ? num_pixels : 0, -1);  // −1: no ray (outside the lens domain)
  const float inv_samples = 1.0f / static_cast<float>(samples_per_pixel_);
  tbb::parallel_for(tbb::blocked_range<int>(0, height_, 8), [&](const tbb::blocked_range<int>& rows) {
    for (int y = rows.begin(); y < rows.end(); ++y) {
      for (int x = 0; x < width_; ++x) {
        const std::size_t pixel = static_cast<std::size_t>(y) * width_ + x;
        const float footprint = footprint_rad_[pixel];
        float sum = 0.0f;
        for (int s = 0; s < samples_per_pixel_; ++s) {
          const Eigen::Vector3f& b = bearings_[pixel * samples_per_pixel_ + static_cast<std::size_t>(s)];
          if (b.squaredNorm() == 0.0f) continue;
          sum += caster.shade(b, footprint, edge_pass ? &surface[pixel] : nullptr);
        }
        radiance[pixel] = sum * inv_samples;
      }
    }
  });
  if (!edge_pass) return radiance;
  // Edge pixels: where the surface differs from a 4-neighbour's. Their value is replaced by the
  // mean of N×N exact sub-rays (rays outside the lens domain count as black, as the sensor would
  // see no light there).
  const int n = quality_.edge_samples;
  tbb::parallel_for(tbb::blocked_range<int>(0, height_, 8), [&](const tbb::blocked_range<int>& rows) {
    for (int y = rows.begin(); y < rows.end(); ++y) {
      for (int x = 0; x < width_; ++x) {
        const std::size_t pixel = static_cast<std::size_t>(y) * width_ + x;
        const int id = surface[pixel];
        const bool edge = (x > 0 && surface[pixel - 1] != id) || (x + 1 < width_ && surface[pixel + 1] != id) ||
                          (y > 0 && surface[pixel - static_cast<std::size_t>(width_)] != id) ||
                          (y + 1 < height_ && surface[pixel + static_cast<std::size_t>(width_)] != id);
        if (!edge) continue;
        const float footprint = footprint_rad_[pixel] > 0.0f ? footprint_rad_[pixel] / static_cast<float>(n) : 0.0f;
        float sum = 0.0f;
        for (int sy = 0; sy < n; ++sy) {
          for (int sx = 0; sx < n; ++sx) {
            Eigen::Vector3f b;
            const float ox = sub_offset(sx, n), oy = sub_offset(sy, n);
            if (interpolated_ray(x, y, ox, oy, b) || unproject_f(model_, x + ox, y + oy, b)) {
              sum += caster.shade(b, footprint);
            }
          }
        }
        radiance[pixel] = sum / static_cast<float>(n * n);
      }
    }
  });
  return radiance;
}

Image8 expose(const std::vector<float>& radiance, const std::vector<uint8_t>& valid_mask, int width, int height,
              float gain, float noise_sigma, uint64_t noise_key) {
  Image8 image(width, height, 0);
  tbb::parallel_for(0, height, [&](int y) {
    for (int x = 0; x < width; ++x) {
      const std::size_t pixel = static_cast<std::size_t>(y) * width + x;
      if (valid_mask[pixel] == 0) continue;
      const float r = radiance[pixel];
      const float noise = noise_sigma > 0.0f ? noise_sigma * fast_normal(hash_combine(noise_key, pixel)) : 0.0f;
      image(x, y) = static_cast<uint8_t>(std::clamp(std::lround(r * gain + noise), 0L, 255L));
    }
  });
  return image;
}

}  // namespace vkvio::sim
