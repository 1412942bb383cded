// SPDX-License-Identifier: BSD-3-Clause
// Procedural, seamlessly tiling grey textures with a mip pyramid, so scenes need no photos: a
// mix of multi-octave value noise (gradients for KLT) and hard-edged rectangles and discs
// (corners for FAST), a checkerboard (for geometry checks) or a constant grey.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace vkvio::sim {

enum class TextureKind { Mix, Checker, Constant };

struct TextureSpec {
  TextureKind kind = TextureKind::Mix;
  int size_texels = 1024;  ///< power of two; the texture repeats with this period
  uint64_t seed = 1;       ///< Mix: which pattern
  int square_texels = 32;  ///< Checker: the side of one square
  int shapes = 2500;       ///< Mix: number of rectangles and discs
  float value = 128.0f;    ///< Constant: the grey level
};

/// A tiling texture and its mip levels (level k is size/2^k square, box-filtered from level k-1).
class Texture {
 public:
  explicit Texture(const TextureSpec& spec);

  /// Trilinear sample at texel coordinates (u, v) of level 0 (wrapping), `lod` = log2 of the
  /// footprint in level-0 texels (≤ 0: bilinear on level 0).
  [[nodiscard]] float sample(float u, float v, float lod) const;
  [[nodiscard]] int size() const { return size_; }
  [[nodiscard]] const std::vector<uint8_t>& level(int k) const { return levels_[static_cast<std::size_t>(k)]; }
  [[nodiscard]] int num_levels() const { return static_cast<int>(levels_.size()); }

 private:
  [[nodiscard]] float bilinear(int level, float u, float v) const;
  int size_ = 0;
  std::vector<std::vector<uint8_t>> levels_;
};

}  // namespace vkvio::sim
