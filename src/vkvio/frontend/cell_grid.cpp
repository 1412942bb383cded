// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/frontend/cell_grid.hpp"

#include <algorithm>

#include "vkvio/core/error.hpp"

namespace vkvio::frontend {

int CellGrid::cell_of(const Eigen::Vector2f& px) const {
  if (cell_px <= 0 || !(px.x() >= static_cast<float>(x_start)) || !(px.y() >= static_cast<float>(y_start))) return -1;
  const int col = static_cast<int>((px.x() - static_cast<float>(x_start)) / static_cast<float>(cell_px));
  const int row = static_cast<int>((px.y() - static_cast<float>(y_start)) / static_cast<float>(cell_px));
  if (col >= cols || row >= rows) return -1;
  return col * rows + row;
}

CellGrid make_cell_grid(int width, int height, int cell_px) {
  VKVIO_ENSURE(cell_px > 0, "cell size {} must be positive", cell_px);
  CellGrid grid;
  grid.cell_px = cell_px;
  grid.cols = std::max(width, 0) / cell_px;
  grid.rows = std::max(height, 0) / cell_px;
  if (grid.cols == 0 || grid.rows == 0) {
    grid.cols = grid.rows = 0;
    return grid;
  }
  grid.x_start = (width % cell_px) / 2;
  grid.y_start = (height % cell_px) / 2;
  return grid;
}

std::vector<int> fast_threshold_sequence(int max_threshold, int min_threshold) {
  std::vector<int> sequence;
  for (int t = max_threshold; t >= min_threshold && t > 0; t /= 2) sequence.push_back(t);
  return sequence;
}

}  // namespace vkvio::frontend
