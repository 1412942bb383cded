// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/frontend/cpu/grid_detector.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "vkvio/core/error.hpp"

namespace vkvio::frontend::cpu {

bool DetectionFilter::accepts(float x, float y) const {
  const auto b = static_cast<float>(border_px);
  if (!(x >= b && y >= b && x < static_cast<float>(width) - b - 1.0f && y < static_cast<float>(height) - b - 1.0f)) {
    return false;
  }
  if (safe_radius_px > 0) {
    const float dx = x - static_cast<float>(width) / 2.0f;
    const float dy = y - static_cast<float>(height) / 2.0f;
    if (std::sqrt(dx * dx + dy * dy) >= safe_radius_px) return false;
  }
  return std::none_of(masks.begin(), masks.end(), [&](const MaskRect& m) { return m.contains(x, y); });
}

std::vector<FastCorner> cell_candidates(ImageView<const uint8_t> level0_u8, int cell_x, int cell_y, int cell_px,
                                        int min_threshold, Image<int16_t>& scratch) {
  VKVIO_ENSURE(
      cell_x >= 0 && cell_y >= 0 && cell_x + cell_px <= level0_u8.width && cell_y + cell_px <= level0_u8.height,
      "cell ({}, {}) of {} px outside a {}x{} image", cell_x, cell_y, cell_px, level0_u8.width, level0_u8.height);
  fast_score_map(level0_u8.sub(cell_x, cell_y, cell_px, cell_px), min_threshold, scratch);
  std::vector<FastCorner> corners = nonmax_survivors(scratch);
  for (FastCorner& c : corners) {
    c.x += cell_x;
    c.y += cell_y;
  }
  std::sort(corners.begin(), corners.end(), [](const FastCorner& a, const FastCorner& b) {
    if (a.score != b.score) return a.score > b.score;
    if (a.y != b.y) return a.y < b.y;
    return a.x < b.x;
  });
  return corners;
}

std::vector<FastCorner> detect_cell_keypoints(ImageView<const uint8_t> level0_u8, int cell_x, int cell_y,
                                              const FrontendConfig& config, const DetectionFilter& filter,
                                              Image<int16_t>& scratch) {
  std::vector<FastCorner> selected;
  const std::vector<int> thresholds =
      fast_threshold_sequence(config.detection_max_threshold, config.detection_min_threshold);
  if (thresholds.empty() || config.detection_num_points_cell <= 0) return selected;
  // Basalt's threshold loop. The survivors at threshold t are the survivors of the lowest threshold
  // with score ≥ t (see nonmax_survivors), so every pass is a superset of the one before and the
  // k best accepted of the pass that first reaches k are the k best overall: no duplicates.
  // Running the passes from the highest threshold keeps the cost down, as the early rejection at
  // 40 discards nearly every pixel of a textured cell.
  for (int threshold : thresholds) {
    selected.clear();
    for (const FastCorner& c :
         cell_candidates(level0_u8, cell_x, cell_y, config.detection_grid_size_px, threshold, scratch)) {
      if (static_cast<int>(selected.size()) >= config.detection_num_points_cell) break;
      if (filter.accepts(static_cast<float>(c.x), static_cast<float>(c.y))) selected.push_back(c);
    }
    if (static_cast<int>(selected.size()) >= config.detection_num_points_cell) break;
  }
  return selected;
}

void shift_to_u8(ImageView<const uint16_t> image, Image8& out) {
  if (out.width() != image.width || out.height() != image.height) out = Image8(image.width, image.height);
  for (int y = 0; y < image.height; ++y) {
    const uint16_t* src = image.row(y);
    uint8_t* dst = out.data() + static_cast<std::ptrdiff_t>(y) * image.width;
    for (int x = 0; x < image.width; ++x) dst[x] = static_cast<uint8_t>(src[x] >> 8);
  }
}

std::vector<NewKeypoint> detect_grid(const Image16& level0, const std::vector<Eigen::Vector2f>& existing_px,
                                     const FrontendConfig& config, std::span<const MaskRect> masks,
                                     const std::vector<uint8_t>& skip_cell) {
  const CellGrid grid = make_cell_grid(level0.width(), level0.height(), config.detection_grid_size_px);
  const int num_cells = grid.num_cells();
  VKVIO_ENSURE(skip_cell.empty() || static_cast<int>(skip_cell.size()) == num_cells,
               "skip_cell has {} entries for a grid of {} cells", skip_cell.size(), num_cells);
  std::vector<uint8_t> occupied(static_cast<std::size_t>(num_cells), 0);
  for (const Eigen::Vector2f& p : existing_px) {
    const int cell = grid.cell_of(p);
    if (cell >= 0) occupied[static_cast<std::size_t>(cell)] = 1;
  }
  std::vector<int> todo;
  for (int cell = 0; cell < num_cells; ++cell) {
    if (!occupied[static_cast<std::size_t>(cell)] &&
        (skip_cell.empty() || !skip_cell[static_cast<std::size_t>(cell)])) {
      todo.push_back(cell);
    }
  }
  DetectionFilter filter{level0.width(), level0.height(), config.detection_border_px, config.image_safe_radius_px,
                         masks};
  // Each cell shifts its own pixels into the shared 8-bit image (disjoint writes), then detects.
  Image8 level0_u8(level0.width(), level0.height());
  std::vector<std::vector<FastCorner>> per_cell(todo.size());
  const int cell_px = grid.cell_px;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, todo.size()), [&](const tbb::blocked_range<std::size_t>& r) {
    Image<int16_t> scratch;
    for (std::size_t i = r.begin(); i != r.end(); ++i) {
      const int cx = grid.cell_x(todo[i]);
      const int cy = grid.cell_y(todo[i]);
      for (int y = cy; y < cy + cell_px; ++y) {
        const uint16_t* src = &level0(cx, y);
        uint8_t* dst = &level0_u8(cx, y);
        for (int x = 0; x < cell_px; ++x) dst[x] = static_cast<uint8_t>(src[x] >> 8);
      }
      per_cell[i] = detect_cell_keypoints(level0_u8.view(), cx, cy, config, filter, scratch);
    }
  });
  std::vector<NewKeypoint> keypoints;
  for (std::size_t i = 0; i < todo.size(); ++i) {
    for (const FastCorner& c : per_cell[i]) keypoints.push_back({todo[i], c.x, c.y, c.score});
  }
  return keypoints;
}

}  // namespace vkvio::frontend::cpu
