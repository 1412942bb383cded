// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/frontend/cpu/image_pyramid.hpp"

#include <algorithm>
#include <array>
#include <cstdint>

namespace vkvio::frontend::cpu {

void downsample_level(ImageView<const uint16_t> src, Image16& dst_out) {
  const int src_w = src.width;
  const int src_h = src.height;
  const int dst_w = src_w >> 1;
  const int dst_h = src_h >> 1;
  if (dst_out.width() != dst_w || dst_out.height() != dst_h) dst_out = Image16(dst_w, dst_h);
  if (dst_w == 0 || dst_h == 0) return;

  // Vertical pass over the 5 source rows of one destination row into int32 (max 16·65535), then
  // the horizontal pass on even columns. Integer sums are exact, so the pass order is free.
  std::vector<int32_t> vsum(static_cast<std::size_t>(src_w));
  for (int r = 0; r < dst_h; ++r) {
    std::array<const uint16_t*, 5> rows{};
    for (int j = 0; j < 5; ++j) rows[static_cast<std::size_t>(j)] = src.row(reflect101(2 * r + j - 2, src_h));
    for (int x = 0; x < src_w; ++x) {
      vsum[static_cast<std::size_t>(x)] = int32_t{rows[0][x]} + int32_t{rows[4][x]} +
                                          4 * (int32_t{rows[1][x]} + int32_t{rows[3][x]}) + 6 * int32_t{rows[2][x]};
    }
    uint16_t* out = dst_out.data() + static_cast<std::ptrdiff_t>(r) * dst_w;
    const int32_t* v = vsum.data();
    auto horizontal = [&](int c, int xm2, int xm1, int x0, int xp1, int xp2) {
      const int32_t acc = v[xm2] + v[xp2] + 4 * (v[xm1] + v[xp1]) + 6 * v[x0];
      out[c] = static_cast<uint16_t>((acc + 128) >> 8);
    };
    // Columns whose 5 taps lie inside the row need no reflection (2c − 2 ≥ 0 and 2c + 2 < w).
    const int c_begin = std::min(dst_w, 1);
    const int c_end = std::max(c_begin, std::min(dst_w, (src_w - 3) / 2 + 1));
    for (int c = 0; c < c_begin; ++c) {
      horizontal(c, reflect101(2 * c - 2, src_w), reflect101(2 * c - 1, src_w), 2 * c, reflect101(2 * c + 1, src_w),
                 reflect101(2 * c + 2, src_w));
    }
    for (int c = c_begin; c < c_end; ++c) horizontal(c, 2 * c - 2, 2 * c - 1, 2 * c, 2 * c + 1, 2 * c + 2);
    for (int c = c_end; c < dst_w; ++c) {
      horizontal(c, reflect101(2 * c - 2, src_w), reflect101(2 * c - 1, src_w), 2 * c, reflect101(2 * c + 1, src_w),
                 reflect101(2 * c + 2, src_w));
    }
  }
}

void build_pyramid(ImageView<const uint16_t> image, int num_reduced_levels, ImagePyramid& pyramid_out) {
  VKVIO_ENSURE(num_reduced_levels >= 0, "num_reduced_levels {} must be >= 0", num_reduced_levels);
  auto& levels = pyramid_out.levels();
  levels.resize(static_cast<std::size_t>(num_reduced_levels) + 1);
  Image16& level0 = levels[0];
  if (level0.width() != image.width || level0.height() != image.height) level0 = Image16(image.width, image.height);
  for (int y = 0; y < image.height; ++y) {
    std::copy(image.row(y), image.row(y) + image.width, level0.data() + static_cast<std::ptrdiff_t>(y) * image.width);
  }
  for (int l = 1; l <= num_reduced_levels; ++l) {
    downsample_level(levels[static_cast<std::size_t>(l - 1)].view(), levels[static_cast<std::size_t>(l)]);
  }
}

ImagePyramid build_pyramid(const Image16& image, int num_reduced_levels) {
  ImagePyramid pyramid;
  build_pyramid(image.view(), num_reduced_levels, pyramid);
  return pyramid;
}

}  // namespace vkvio::frontend::cpu
