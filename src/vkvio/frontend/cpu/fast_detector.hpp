// SPDX-License-Identifier: BSD-3-Clause
// FAST-9 on the 16-pixel Bresenham circle of radius 3, with the semantics of OpenCV's
// cv::FAST(TYPE_9_16) that Basalt calls per grid cell:
// * (x, y) is a corner at threshold t if 9 contiguous circle pixels are all > I + t or all < I − t;
// * its score is the largest t for which it is a corner;
// * only pixels at least 3 px inside the (sub-)image are candidates;
// * non-maximum suppression keeps corners whose score is strictly greater than the score of each
//   of the 8 neighbours (0 for neighbours that are not corners or not candidates).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "vkvio/core/image.hpp"

namespace vkvio::frontend::cpu {

/// Circle offsets (dx, dy), index 0 straight below the centre, then clockwise on screen (OpenCV's
/// order). Opposite points are k and k + 8; the early rejection uses pairs (0, 8) and (4, 12).
inline constexpr std::array<std::array<int, 2>, 16> kFastCircle = {{{0, 3},
                                                                    {1, 3},
                                                                    {2, 2},
                                                                    {3, 1},
                                                                    {3, 0},
                                                                    {3, -1},
                                                                    {2, -2},
                                                                    {1, -3},
                                                                    {0, -3},
                                                                    {-1, -3},
                                                                    {-2, -2},
                                                                    {-3, -1},
                                                                    {-3, 0},
                                                                    {-3, 1},
                                                                    {-2, 2},
                                                                    {-1, 3}}};

/// Pixels of the circle's border margin: corners are never reported closer than this to an edge.
inline constexpr int kFastMarginPx = 3;

struct FastCorner {
  int x = 0;  ///< column in the image the detector ran on
  int y = 0;  ///< row
  int score = 0;
};

/// FAST score of pixel (x, y), which must be at least 3 px inside `image`: the largest threshold
/// t ≥ 0 at which it is a corner, or −1 if it is not a corner even at t = 0.
/// (= max over the 16 arcs of 9 pixels of the smallest |I_circle − I| on that arc, minus 1.)
int fast_score(ImageView<const uint8_t> image, int x, int y);

/// Reference full-image detector with cv::FAST's output set: every corner at `threshold` (≥ 1),
/// with score (0 when `nonmax` is false, as OpenCV reports), in row-major order.
std::vector<FastCorner> fast_detect(ImageView<const uint8_t> image, int threshold, bool nonmax);

/// The FAST score map of `image` for thresholds ≥ `min_threshold`: score where the pixel is a
/// candidate corner with score ≥ min_threshold, else 0. Written to `scores_out` (resized to the
/// image). Early rejection on the opposite pairs (0, 8), (4, 12) at min_threshold.
void fast_score_map(ImageView<const uint8_t> image, int min_threshold, Image<int16_t>& scores_out);

/// The 3×3 non-maximum survivors of a score map from fast_score_map: corners whose score is strictly
/// greater than all 8 neighbours'. At any threshold t ≥ min_threshold, cv::FAST with NMS on this
/// image returns exactly the survivors with score ≥ t (a neighbour that is no corner at t has a
/// score below t, so it never changes the strict comparison). Row-major order.
std::vector<FastCorner> nonmax_survivors(const Image<int16_t>& scores);

}  // namespace vkvio::frontend::cpu
