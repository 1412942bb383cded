// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/frontend/cpu/fast_detector.hpp"

#include <algorithm>
#include <climits>

#include "vkvio/core/error.hpp"

namespace vkvio::frontend::cpu {
namespace {

struct CircleOffsets {
  std::array<std::ptrdiff_t, 16> offset{};
  explicit CircleOffsets(std::ptrdiff_t stride) {
    for (std::size_t k = 0; k < 16; ++k) offset[k] = kFastCircle[k][0] + kFastCircle[k][1] * stride;
  }
};

/// max(A, B) − 1 where A (B) is the best arc of 9 pixels for "darker" ("brighter"): the score of
/// Basalt / OpenCV, from d_k = I − I_circle[k]. Sliding minima by doubling: m2 covers 2 pixels,
/// m4 covers 4, m8 covers 8, plus the ninth.
inline int score_from_differences(const std::array<int, 16>& d) {
  std::array<int, 25> dd{};
  for (std::size_t k = 0; k < 25; ++k) dd[k] = d[k & 15];
  std::array<int, 24> mn2{}, mx2{};
  for (std::size_t k = 0; k < 24; ++k) {
    mn2[k] = std::min(dd[k], dd[k + 1]);
    mx2[k] = std::max(dd[k], dd[k + 1]);
  }
  std::array<int, 22> mn4{}, mx4{};
  for (std::size_t k = 0; k < 22; ++k) {
    mn4[k] = std::min(mn2[k], mn2[k + 2]);
    mx4[k] = std::max(mx2[k], mx2[k + 2]);
  }
  int darker = INT_MIN;    // A: max over arcs of min(I − I_k)
  int brighter = INT_MAX;  // −B: min over arcs of max(I − I_k)
  for (std::size_t k = 0; k < 16; ++k) {
    const int mn9 = std::min(std::min(mn4[k], mn4[k + 4]), dd[k + 8]);
    const int mx9 = std::max(std::max(mx4[k], mx4[k + 4]), dd[k + 8]);
    darker = std::max(darker, mn9);
    brighter = std::min(brighter, mx9);
  }
  return std::max(std::max(darker, -brighter) - 1, -1);
}

inline int score_at(const uint8_t* center, const CircleOffsets& circle) {
  const int v = center[0];
  std::array<int, 16> d{};
  for (std::size_t k = 0; k < 16; ++k) d[k] = v - int{center[circle.offset[k]]};
  return score_from_differences(d);
}

/// The segment test itself (9 contiguous strictly darker or brighter pixels), written from the
/// definition and independent of the score, so fast_detect can serve as a cross-check.
bool is_corner(const uint8_t* center, const CircleOffsets& circle, int threshold) {
  const int v = center[0];
  for (int sign : {-1, 1}) {
    int run = 0;
    for (int k = 0; k < 16 + 8; ++k) {
      const int diff = int{center[circle.offset[static_cast<std::size_t>(k & 15)]]} - v;
      if (sign * diff > threshold) {
        if (++run >= 9) return true;
      } else {
        run = 0;
      }
    }
  }
  return false;
}

}  // namespace

int fast_score(ImageView<const uint8_t> image, int x, int y) {
  VKVIO_ENSURE(
      x >= kFastMarginPx && y >= kFastMarginPx && x < image.width - kFastMarginPx && y < image.height - kFastMarginPx,
      "pixel ({}, {}) is closer than 3 px to the border of a {}x{} image", x, y, image.width, image.height);
  return score_at(&image(x, y), CircleOffsets(image.stride_px));
}

std::vector<FastCorner> fast_detect(ImageView<const uint8_t> image, int threshold, bool nonmax) {
  VKVIO_ENSURE(threshold >= 1 && threshold <= 255, "threshold {} outside [1, 255]", threshold);
  std::vector<FastCorner> corners;
  if (image.width <= 2 * kFastMarginPx || image.height <= 2 * kFastMarginPx) return corners;
  const CircleOffsets circle(image.stride_px);
  Image<int16_t> scores(image.width, image.height, 0);
  for (int y = kFastMarginPx; y < image.height - kFastMarginPx; ++y) {
    for (int x = kFastMarginPx; x < image.width - kFastMarginPx; ++x) {
      if (!is_corner(&image(x, y), circle, threshold)) continue;
      const int score = score_at(&image(x, y), circle);
      VKVIO_ENSURE(score >= threshold, "corner ({}, {}) at threshold {} has score {}", x, y, threshold, score);
      scores(x, y) = static_cast<int16_t>(score);
      if (!nonmax) corners.push_back({x, y, 0});
    }
  }
  return nonmax ? nonmax_survivors(scores) : corners;
}

void fast_score_map(ImageView<const uint8_t> image, int min_threshold, Image<int16_t>& scores_out) {
  VKVIO_ENSURE(min_threshold >= 1 && min_threshold <= 255, "min_threshold {} outside [1, 255]", min_threshold);
  if (scores_out.width() != image.width || scores_out.height() != image.height) {
    scores_out = Image<int16_t>(image.width, image.height, 0);
  } else {
    std::fill(scores_out.pixels().begin(), scores_out.pixels().end(), int16_t{0});
  }
  if (image.width <= 2 * kFastMarginPx || image.height <= 2 * kFastMarginPx) return;
  const CircleOffsets circle(image.stride_px);
  const std::ptrdiff_t o0 = circle.offset[0], o4 = circle.offset[4], o8 = circle.offset[8], o12 = circle.offset[12];
  for (int y = kFastMarginPx; y < image.height - kFastMarginPx; ++y) {
    const uint8_t* row = image.row(y);
    int16_t* out = scores_out.data() + static_cast<std::ptrdiff_t>(y) * image.width;
    for (int x = kFastMarginPx; x < image.width - kFastMarginPx; ++x) {
      const uint8_t* p = row + x;
      const int v = p[0];
      const int lo = v - min_threshold;
      const int hi = v + min_threshold;
      // Any arc of 9 contains one point of each opposite pair, all of one kind: a pixel that has no
      // darker (brighter) point in both pairs cannot be a darker (brighter) corner.
      const int a = p[o0], b = p[o8], c = p[o4], e = p[o12];
      const bool dark = (a < lo || b < lo) && (c < lo || e < lo);
      const bool bright = (a > hi || b > hi) && (c > hi || e > hi);
      if (!dark && !bright) continue;
      const int score = score_at(p, circle);
      if (score >= min_threshold) out[x] = static_cast<int16_t>(score);
    }
  }
}

std::vector<FastCorner> nonmax_survivors(const Image<int16_t>& scores) {
  std::vector<FastCorner> corners;
  const int w = scores.width();
  const int h = scores.height();
  for (int y = kFastMarginPx; y < h - kFastMarginPx; ++y) {
    const int16_t* above = scores.data() + static_cast<std::ptrdiff_t>(y - 1) * w;
    const int16_t* row = above + w;
    const int16_t* below = row + w;
    for (int x = kFastMarginPx; x < w - kFastMarginPx; ++x) {
      const int s = row[x];
      if (s <= 0) continue;
      if (s > row[x - 1] && s > row[x + 1] && s > above[x - 1] && s > above[x] && s > above[x + 1] &&
          s > below[x - 1] && s > below[x] && s > below[x + 1]) {
        corners.push_back({x, y, s});
      }
    }
  }
  return corners;
}

}  // namespace vkvio::frontend::cpu
