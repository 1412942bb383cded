// SPDX-License-Identifier: BSD-3-Clause
// Basalt's image pyramid on uint16: each level is the previous one blurred with the
// separable 5-tap binomial [1 4 6 4 1] and sampled at even positions, in integer arithmetic with
// round-half-up, reflect-101 borders, level l of size (w0 >> l) × (h0 >> l).
#pragma once

#include <vector>

#include "vkvio/core/error.hpp"
#include "vkvio/core/image.hpp"

namespace vkvio::frontend::cpu {

/// Level 0 (the input) and the reduced levels, each an independent image.
class ImagePyramid {
 public:
  [[nodiscard]] int num_levels() const { return static_cast<int>(levels_.size()); }
  [[nodiscard]] const Image16& level(int l) const {
    VKVIO_ENSURE(l >= 0 && l < num_levels(), "level {} out of range (num_levels {})", l, num_levels());
    return levels_[static_cast<std::size_t>(l)];
  }
  [[nodiscard]] bool empty() const { return levels_.empty() || levels_[0].empty(); }
  std::vector<Image16>& levels() { return levels_; }
  [[nodiscard]] const std::vector<Image16>& levels() const { return levels_; }

 private:
  std::vector<Image16> levels_;
};

/// Reflect-101 index into [0, n): −1 → 1, n → n − 2. Handles n = 1 (always 0) and indices
/// further out than one period, so tiny images are safe.
inline int reflect101(int i, int n) {
  if (n <= 1) return 0;
  while (i < 0 || i >= n) i = i < 0 ? -i : 2 * (n - 1) - i;
  return i;
}

/// One reduction step: dst is (src.width >> 1) × (src.height >> 1); dst(c, r) =
/// (Σ_{i,j} w_i w_j src(refl(2c+i), refl(2r+j)) + 128) >> 8 with w = [1 4 6 4 1].
void downsample_level(ImageView<const uint16_t> src, Image16& dst_out);

/// Builds the pyramid of `image` with `num_reduced_levels` levels below level 0 (Basalt's
/// optical_flow_levels; 3 gives 4 images), reusing the buffers of `pyramid_out`.
void build_pyramid(ImageView<const uint16_t> image, int num_reduced_levels, ImagePyramid& pyramid_out);

/// By-value convenience for tests and one-off use.
ImagePyramid build_pyramid(const Image16& image, int num_reduced_levels);

}  // namespace vkvio::frontend::cpu
