// SPDX-License-Identifier: BSD-3-Clause
// Grid-cell FAST detection: the image is cut into C×C cells, cells that
// already hold a point are skipped, and each remaining cell gets its k best FAST corners.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

#include "vkvio/core/image.hpp"
#include "vkvio/frontend/cell_grid.hpp"
#include "vkvio/frontend/cpu/fast_detector.hpp"
#include "vkvio/frontend/frontend_config.hpp"
#include "vkvio/frontend/keypoint_ids.hpp"

namespace vkvio::frontend::cpu {

// Names this header had before the grid moved to frontend/ (kept for existing callers).
using frontend::CellGrid;
using frontend::fast_threshold_sequence;
using frontend::make_cell_grid;
using CellKeypoint = NewKeypoint;

/// Where a detection may land: inside the border (b ≤ x < w − b − 1), outside every mask, and,
/// when safe_radius_px > 0, closer than that to the image centre.
struct DetectionFilter {
  int width = 0;
  int height = 0;
  int border_px = 19;
  float safe_radius_px = 0;
  std::span<const MaskRect> masks;

  [[nodiscard]] bool accepts(float x, float y) const;
};

/// Candidates of one cell before selection: the cell's 3×3 non-maximum survivors with score ≥ the
/// last threshold of the sequence, in level-0 pixels, sorted by descending score, ties by y then x.
/// `level0_u8` is the level-0 image shifted to 8 bits; FAST sees only the cell, as cv::FAST on
/// Basalt's sub-image does (NMS does not look across cell borders).
std::vector<FastCorner> cell_candidates(ImageView<const uint8_t> level0_u8, int cell_x, int cell_y, int cell_px,
                                        int min_threshold, Image<int16_t>& scratch);

/// The k = detection_num_points_cell best accepted candidates of one cell. Equivalent to Basalt's
/// threshold loop (a survivor at threshold t is a survivor at every lower one), except that with
/// k > 1 a point found at a high threshold is not added again at a lower one (Basalt's duplicate
/// quirk is deliberately not reproduced).
std::vector<FastCorner> detect_cell_keypoints(ImageView<const uint8_t> level0_u8, int cell_x, int cell_y,
                                              const FrontendConfig& config, const DetectionFilter& filter,
                                              Image<int16_t>& scratch);

/// The 8-bit copy FAST runs on: uint16 >> 8 (truncation), as Basalt converts each cell.
void shift_to_u8(ImageView<const uint16_t> image, Image8& out);

/// Detection over the grid of `level0`: every cell without a point of `existing_px` and not
/// flagged in `skip_cell` (same size as the grid when non-empty; used for non-overlap masking)
/// gets up to k keypoints. Cells run in parallel (TBB, in the caller's arena); the output is in
/// cell order (column-major), then descending score, ties by y then x, so ids assigned in this
/// order are deterministic.
std::vector<NewKeypoint> detect_grid(const Image16& level0, const std::vector<Eigen::Vector2f>& existing_px,
                                     const FrontendConfig& config, std::span<const MaskRect> masks = {},
                                     const std::vector<uint8_t>& skip_cell = {});

}  // namespace vkvio::frontend::cpu
